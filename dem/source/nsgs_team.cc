#include <slump/dem/nsgs_team.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace slump::dem
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    inline void cpu_relax()
    {
#if defined(__SSE2__)
      _mm_pause();
#endif
    }

    // The claim word: the sweep's generation (32 bits; 0: no sweep open),
    // the phase (8), and its tasks not yet claimed, list[front, back)
    // (12 bits each).
    struct Claim
    {
      std::uint32_t generation;
      unsigned      phase, front, back;
    };
    std::uint64_t pack(const Claim &c)
    {
      return (std::uint64_t(c.generation) << 32)
             | (std::uint64_t(c.phase) << 24) | (std::uint64_t(c.front) << 12)
             | std::uint64_t(c.back);
    }
    Claim unpack(const std::uint64_t w)
    {
      return {std::uint32_t(w >> 32),
              unsigned(w >> 24) & 0xffu,
              unsigned(w >> 12) & 0xfffu,
              unsigned(w) & 0xfffu};
    }

    // What one thread publishes: the tasks it has done in a generation,
    // (generation << 32) | count, and the generation whose sweep it is in
    // (0: none), in a cache line of its own.
    struct alignas(64) Progress
    {
      std::atomic<std::uint64_t> done{0};
      std::atomic<std::uint32_t> inside{0};
    };
  } // namespace

  void sweep_task(const SweepPlan &p, const unsigned t)
  {
    PackedBlock *blocks = p.contacts->blocks();
    QuadSums    &q      = p.sums[t].sums;
    for (unsigned k = p.order_first[t]; k < p.order_first[t + 1]; ++k)
    {
      const ContactSegment &seg = p.contacts->segments[p.order[k]];
      p.sweep(blocks + seg.first_block,
              blocks + seg.end_block,
              p.slots,
              p.omega,
              p.contacts->shifted_cone,
              q);
    }
  }

  void sweep_alone(const SweepPlan &p)
  {
    for (unsigned i = 0; i < p.n_listed(); ++i)
      sweep_task(p, p.list[i]);
  }

  // The second thread. Between two sweeps it spins (the gap is a check, a
  // few microseconds), and it keeps spinning through the gap between the
  // solves of two dense steps (detection and assembly, 0.3-1.5 ms for
  // 4,200 disks): waking a sleeping thread costs 5-100 us, median 70 us,
  // measured on a 2-core virtual machine, several sweeps' worth. After
  // spin_budget without work it sleeps on a condition variable, so that it
  // does not burn a core once the packing has settled; while it spins it
  // yields every few microseconds to any other thread waiting for the core.
  //
  // The plan of a sweep is written by the caller before it opens the sweep
  // (the claim word), and read by the second thread only between its entry
  // into the sweep (inside = generation, then the claim word found open)
  // and its exit (inside = 0); the caller closes the claim word after the
  // last task and waits for the exit before it writes the next plan.
  struct SweepTeam::Worker
  {
    std::atomic<std::uint64_t> claim{0};
    Progress                   progress[2]; // 0: the caller, 1: this thread
    alignas(64) std::atomic<std::uint32_t> generation{0};
    std::atomic<bool> sleeping{false}, stop{false}, nudged{false};
    // Set when two threads were found not to pay: the thread then sleeps
    // at once instead of spinning, so that it leaves the core to whatever
    // took it.
    std::atomic<bool>          resting{false};
    std::atomic<std::uint64_t> swept{0}; // tasks swept by this thread
    SweepPlan                  plan;
    std::mutex                 mutex;
    std::condition_variable    wake;
    std::thread                thread;

    static constexpr std::chrono::microseconds spin_budget{2000};

    Worker()
    {
      thread = std::thread([this] { loop(); });
    }
    ~Worker()
    {
      {
        std::lock_guard<std::mutex> lock(mutex);
        stop = true;
        generation.fetch_add(1);
      }
      wake.notify_one();
      thread.join();
    }

    /// Tasks of generation g done by thread `other`.
    std::uint32_t done_by(const unsigned other, const std::uint32_t g) const
    {
      const std::uint64_t w
        = progress[other].done.load(std::memory_order_acquire);
      return std::uint32_t(w >> 32) == g ? std::uint32_t(w) : 0u;
    }

    /// Wait until both threads together have done `need` tasks of
    /// generation g (this one: mine); the time spent is added to waited.
    void wait_done(const unsigned      me,
                   const std::uint32_t g,
                   const std::uint32_t mine,
                   const std::uint32_t need,
                   double             &waited)
    {
      if (mine + done_by(1 - me, g) >= need)
        return;
      const auto t0 = Clock::now();
      for (unsigned spins = 0; mine + done_by(1 - me, g) < need; ++spins)
        if (spins < 4096)
          cpu_relax();
        else
          std::this_thread::yield(); // should the other share this core
      waited += std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /// Claim a task of generation g for thread me (0 from the front of the
    /// phase, 1 from the back), opening the next phase once the current
    /// one is done; false when no task is left.
    bool claim_task(const unsigned      me,
                    const std::uint32_t g,
                    const std::uint32_t mine,
                    unsigned           &task,
                    double             &waited)
    {
      std::uint64_t w = claim.load(std::memory_order_acquire);
      for (;;)
      {
        const Claim c = unpack(w);
        if (c.generation != g)
          return false;
        if (c.front < c.back)
        {
          Claim next = c;
          if (me == 0)
            ++next.front;
          else
            --next.back;
          if (claim.compare_exchange_weak(w, pack(next)))
          {
            task = plan.list[me == 0 ? c.front : c.back - 1];
            return true;
          }
          continue; // w reloaded
        }
        if (c.phase + 1 >= plan.n_phases)
          return false;
        wait_done(me, g, mine, plan.phase_first[c.phase + 1], waited);
        const Claim next{g,
                         c.phase + 1,
                         plan.phase_first[c.phase + 1],
                         plan.phase_first[c.phase + 2]};
        // Either thread opens the next phase; w is reloaded if the other did.
        if (claim.compare_exchange_strong(w, pack(next)))
          w = pack(next);
      }
    }

    /// Claim and sweep tasks of generation g until none is left; returns
    /// how many this thread swept.
    std::uint32_t
    take_part(const unsigned me, const std::uint32_t g, double &waited)
    {
      std::uint32_t mine = 0;
      unsigned      task = 0;
      while (claim_task(me, g, mine, task, waited))
      {
        sweep_task(plan, task);
        ++mine;
        progress[me].done.store((std::uint64_t(g) << 32) | mine,
                                std::memory_order_release);
      }
      return mine;
    }

    void loop()
    {
      std::uint32_t seen = 0;
      for (;;)
      {
        wait_for_work(seen);
        seen = generation.load();
        if (stop)
          return;
        // Enter the sweep (sequentially consistent with the caller's close
        // of the claim word and its load of inside: either this sees the
        // sweep closed or the caller waits for the exit).
        progress[1].inside.store(seen);
        if (unpack(claim.load()).generation == seen)
        {
          double waited = 0.;
          swept.fetch_add(take_part(1, seen, waited),
                          std::memory_order_relaxed);
        }
        progress[1].inside.store(0, std::memory_order_release);
      }
    }

    /// Spin until a generation after seen; after spin_budget without one
    /// (at once when resting), sleep until woken (by a sweep, or by
    /// wake_early, after which it spins again).
    void wait_for_work(const std::uint32_t seen)
    {
      auto spin_start = Clock::now();
      for (unsigned spins = 0;
           generation.load(std::memory_order_acquire) == seen;
           ++spins)
      {
        cpu_relax();
        if (spins % 256 != 255)
          continue;
        // Every few microseconds: let the scheduler run another thread
        // on this core if one waits (more threads than cores), and after
        // spin_budget without work, sleep.
        std::this_thread::yield();
        if (!resting.load(std::memory_order_relaxed)
            && Clock::now() - spin_start < spin_budget)
          continue;
        std::unique_lock<std::mutex> lock(mutex);
        sleeping = true;
        wake.wait(lock,
                  [&] {
                    return generation.load() != seen || nudged.exchange(false);
                  });
        sleeping   = false;
        spin_start = Clock::now();
      }
    }
  };

  SweepTeam::SweepTeam()
      : worker(std::make_unique<Worker>())
  {
  }

  SweepTeam::~SweepTeam() = default;

  std::uint64_t SweepTeam::worker_tasks() const
  {
    return worker->swept.load();
  }

  void SweepTeam::rest()
  {
    worker->resting = true;
  }

  void SweepTeam::wake_early()
  {
    Worker &w = *worker;
    w.resting.store(false, std::memory_order_relaxed);
    if (!w.sleeping.load())
      return;
    {
      std::lock_guard<std::mutex> lock(w.mutex);
      w.nudged = true;
    }
    w.wake.notify_one();
  }

  SweepTeam::Outcome SweepTeam::sweep(const SweepPlan &plan)
  {
    Worker &w = *worker;
    Outcome out;
    // The second thread is outside any sweep: the plan is free to write.
    w.plan          = plan;
    std::uint32_t g = w.generation.load(std::memory_order_relaxed) + 1;
    if (g == 0)
      g = 1; // 0 marks a closed claim word
    w.progress[0].done.store(std::uint64_t(g) << 32, std::memory_order_relaxed);
    w.claim.store(pack({g, 0, plan.phase_first[0], plan.phase_first[1]}));
    w.resting.store(false, std::memory_order_relaxed);
    // Sequentially consistent with the thread's store of sleeping and its
    // load of generation: either it sees the new generation or this sees it
    // sleeping (no lost wake-up).
    w.generation.store(g);
    if (w.sleeping.load())
    {
      {
        std::lock_guard<std::mutex> lock(w.mutex);
      }
      w.wake.notify_one();
      out.woke = true;
    }
    const std::uint32_t mine = w.take_part(0, g, out.waited);
    w.wait_done(0, g, mine, plan.n_listed(), out.waited);
    out.worker_tasks = w.done_by(1, g);
    // Close the sweep and wait for the second thread to leave it.
    w.claim.store(0);
    for (unsigned spins = 0; w.progress[1].inside.load() == g; ++spins)
      if (spins < 4096)
        cpu_relax();
      else
        std::this_thread::yield();
    return out;
  }
} // namespace slump::dem
