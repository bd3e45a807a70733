#pragma once

// Non-smooth Gauss-Seidel (NSGS) on the contacts of one time step.
//
// The unknowns are the contact impulses r. Rigid disks need no assembled
// Delassus matrix: each local update reads the current velocities of its two
// bodies, solves its local Signorini-Coulomb problem exactly
// (signorini_coulomb, contact_law.h) and adds the impulse change back to the
// two bodies, so that the velocities always equal v_free + M^-1 H r.
//
// The contacts come packed in the order of the contact graph (task, then
// colour; contact_set.h) and are swept by one of the kernels of
// nsgs_kernels.h (scalar, AVX2, AVX-512: the same bits). A sweep visits the
// tasks of sweep_tasks.h phase by phase (the interiors of the strips, the
// even interfaces, the odd ones, the remainder); inside each task the
// colours are visited in an order drawn at random (seeded) once per time
// step, not per sweep (a re-shuffle every sweep costs cache misses and
// brings nothing: the updates inside a colour commute).
//
// Two threads (nsgs_team.h): the caller and a second thread claim the tasks
// of a phase as they go, and the next phase opens once both are done with
// this one. The second thread joins a step after its first convergence
// check (a settled packing converges there and never wakes it); when the
// caller keeps waiting for it, or it sweeps nothing (more threads than free
// cores), the solver goes back to one thread for a while (solve()). Either
// way every task is swept once per sweep, in its phase: the result is the
// same bit for bit on 1 and 2 threads.
//
// Convergence: LMGC90's "Quad" criterion, evaluated in a check sweep after
// first_check sweeps and then every check_interval sweeps (a check sweep
// costs 1.2 plain ones, and a dense step needs hundreds). With dV = W (r - r')
// the change of local velocity over the check sweep and rbar = (r + r') / 2,
// over the N active contacts (rbar != 0):
//   QuadDV   = sqrt(<|dV|^2>) / sqrt(<|W rbar|^2>),
//   QuadDVR  = sqrt(<|dV|^2 |rbar|^2>) / <rbar.W rbar>,
//   MeanDVoR = |sum rbar.dV| / sum rbar.W rbar,
// and the step has converged when all three are below the tolerance. The
// residual reported is the largest of the three.

#include <slump/dem/contact_graph.h>
#include <slump/dem/contact_set.h>
#include <slump/dem/nsgs_kernels.h>
#include <slump/dem/nsgs_team.h>
#include <slump/dem/rng.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace slump::dem
{
  struct SolverParameters
  {
    double   tolerance  = 1.666e-4; // Quad tolerance
    unsigned max_sweeps = 1000;
    // The first convergence check after first_check sweeps (a settled
    // packing converges there), then one every check_interval sweeps.
    unsigned first_check    = 2;
    unsigned check_interval = 10;
    double   relaxation     = 1.;
    unsigned threads        = 2; // 1 or 2
    Kernel   kernel         = Kernel::automatic;
    // Go back to one thread for a while when the second one does not pay
    // (NsgsSolver::solve); false only to measure two threads regardless.
    bool thread_backoff = true;
    // How the disks are split into strips (contact_graph.h), and how many
    // (2 to 64; sweep_tasks.h).
    Partition partition = Partition::spatial;
    unsigned  strips    = 8;

    /// Throws std::invalid_argument naming the first bad entry (a kernel
    /// this processor or build lacks included).
    void check() const;
  };

  /// One line for a run's log: the kernel used, the one asked for, the
  /// kernels available here and the threads.
  std::string nsgs_description(const SolverParameters &parameters);

  struct SolveStatistics
  {
    unsigned      sweeps    = 0;
    double        residual  = 0.;
    bool          converged = true;
    std::uint64_t updates   = 0; // local solves performed
  };

  /// Counters of the two-thread sweeps (for benchmarks).
  struct ThreadStatistics
  {
    std::uint64_t shared_sweeps = 0;  // sweeps with the second thread asked
    std::uint64_t shared_tasks  = 0;  // the tasks of those sweeps
    std::uint64_t worker_tasks  = 0;  // tasks swept by the second thread
    double        wait_time     = 0.; // s the caller waited for it
    double        own_time      = 0.; // s the caller swept its own tasks
    std::uint64_t timed_sweeps  = 0;  // the shared sweeps of the two times
                                      // (the first of each start left out)
    std::uint64_t backoffs = 0;       // pauses on one thread
  };

  /// One line on how the second thread was used (for the run's log).
  std::string thread_report(const ThreadStatistics &t);

  class NsgsSolver
  {
  public:
    NsgsSolver();
    ~NsgsSolver();
    NsgsSolver(const NsgsSolver &)            = delete;
    NsgsSolver &operator=(const NsgsSolver &) = delete;

    /// Add the current impulses of the contacts to the slot velocities
    /// (the warm start: v = v_free + M^-1 H r0).
    static void apply_impulses(const ContactSet &contacts, SlotVelocities &v);

    /// Sweep until the Quad criterion holds or max_sweeps. The colour
    /// order of each task is drawn from rng.
    SolveStatistics solve(ContactSet             &contacts,
                          SlotVelocities         &v,
                          const SolverParameters &parameters,
                          Rng                    &rng);

    /// The two-thread counters since construction.
    ThreadStatistics thread_statistics() const;

  private:
    /// The step's colour orders (drawn from rng) and its plan of tasks.
    void plan_tasks(ContactSet &contacts, Rng &rng);

    std::unique_ptr<SweepTeam> team; // the second thread, once needed
    ThreadStatistics           counters;
    // The plan of the step's sweeps and what it points to.
    SweepPlan             plan;
    std::vector<unsigned> order, order_first, list;
    std::vector<TaskSums> sums;
    // Dense sweeps left on one thread after two were found not to pay, and
    // the length of the next such pause.
    unsigned skip = 0, backoff = 256;
    bool     last_step_dense = false; // the last solve needed a check
                                      // that failed
  };
} // namespace slump::dem
