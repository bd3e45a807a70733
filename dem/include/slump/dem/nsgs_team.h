#pragma once

// The tasks of one NSGS sweep (sweep_tasks.h) and their sweep by one thread
// or by two: the caller and a second thread that spins between the sweeps.
//
// Two threads claim the tasks of a phase from one atomic word (the sweep's
// generation, the phase, and the range of its tasks not yet claimed): the
// caller from the front of the phase, the second thread from the back, so
// that each keeps sweeping the same strips from one sweep to the next
// (their contacts stay in its cache) while the split follows the speeds of
// the two cores, which on a virtual machine differ by up to a factor 2 for
// minutes. When a phase has no task left to claim, a thread waits until
// both have finished their tasks of it (each publishes its count of tasks
// done in the sweep, in a cache line of its own) and opens the next phase.
// The tasks of one phase share no body and each adds its Quad sums to its
// own record, combined in task order by the caller: the result is the
// same bit for bit whichever thread sweeps which task, and on one thread.

#include <slump/dem/contact_set.h>
#include <slump/dem/nsgs_kernels.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace slump::dem
{
  /// The Quad sums of one task, in a cache line of its own.
  struct alignas(64) TaskSums
  {
    QuadSums sums;
  };

  /// One sweep: what its tasks need.
  struct SweepPlan
  {
    ContactSet   *contacts = nullptr;
    BodySlot     *slots    = nullptr;
    SweepFunction sweep    = nullptr;
    double        omega    = 1.;
    // The segments of task t, in the step's colour order:
    // order[order_first[t] .. order_first[t + 1]).
    const unsigned *order = nullptr, *order_first = nullptr;
    TaskSums       *sums = nullptr; // per task
    // The tasks with contacts, phase by phase: those of the i-th phase with
    // tasks are list[phase_first[i] .. phase_first[i + 1]).
    const unsigned *list                                  = nullptr;
    unsigned        phase_first[SweepTasks::n_phases + 1] = {};
    unsigned        n_phases                              = 0;

    unsigned n_listed() const
    {
      return phase_first[n_phases];
    }
  };

  /// Sweep task t of the plan (its colours in the step's order).
  void sweep_task(const SweepPlan &plan, unsigned t);

  /// Sweep every task of the plan on this thread, in list order.
  void sweep_alone(const SweepPlan &plan);

  /// The second thread and the sweeps shared with it.
  class SweepTeam
  {
  public:
    SweepTeam();
    ~SweepTeam();
    SweepTeam(const SweepTeam &)            = delete;
    SweepTeam &operator=(const SweepTeam &) = delete;

    struct Outcome
    {
      bool     woke         = false; // the second thread was asleep
      double   waited       = 0.;    // s the caller waited for it
      unsigned worker_tasks = 0;     // tasks it swept
    };

    /// Sweep the plan on the two threads; returns when every task is done.
    Outcome sweep(const SweepPlan &plan);

    /// Wake a sleeping second thread ahead of the work (waking takes tens
    /// of microseconds), so that it spins when the first shared sweep
    /// starts.
    void wake_early();

    /// Two threads were found not to pay: the second thread sleeps at once
    /// after its current sweep instead of spinning.
    void rest();

    /// Tasks swept by the second thread since construction.
    std::uint64_t worker_tasks() const;

  private:
    struct Worker;
    std::unique_ptr<Worker> worker;
  };
} // namespace slump::dem
