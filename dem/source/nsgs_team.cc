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

    // The claim word: the sweep's generation (32 bits), whether it is a
    // check sweep (1), the phase (7; `closed` once the solve ended), and
    // its tasks not yet claimed, list[front, back) (12 bits each).
    constexpr unsigned closed = 0x7f;
    struct Claim
    {
      std::uint32_t generation;
      bool          check;
      unsigned      phase, front, back;
    };
    std::uint64_t pack(const Claim &c)
    {
      return (std::uint64_t(c.generation) << 32)
             | (std::uint64_t(c.check) << 31) | (std::uint64_t(c.phase) << 24)
             | (std::uint64_t(c.front) << 12) | std::uint64_t(c.back);
    }
    Claim unpack(const std::uint64_t w)
    {
      return {std::uint32_t(w >> 32),
              bool((w >> 31) & 1u),
              unsigned(w >> 24) & 0x7fu,
              unsigned(w >> 12) & 0xfffu,
              unsigned(w) & 0xfffu};
    }
    // Generations compare modulo 2^32 (they stay within a few of each
    // other).
    bool reached(const std::uint32_t have, const std::uint32_t need)
    {
      return std::int32_t(have - need) >= 0;
    }

    // The last generation in which a task was swept, in a line of its own.
    struct alignas(64) Finished
    {
      std::atomic<std::uint32_t> generation{0};
    };

    // A task that must be done before another: the one at list index
    // `index`, in the same sweep or the last one.
    struct Dependency
    {
      unsigned index;
      bool     same_sweep;
    };
  } // namespace

  void sweep_task(const SweepPlan &p, const unsigned t, const bool check)
  {
    PackedBlock        *blocks = p.contacts->blocks();
    QuadSums           &q      = p.sums[t].sums;
    const SweepFunction f      = check ? p.checks : p.plain;
    for (unsigned k = p.order_first[t]; k < p.order_first[t + 1]; ++k)
    {
      const ContactSegment &seg = p.contacts->segments[p.order[k]];
      f(blocks + seg.first_block,
        blocks + seg.end_block,
        p.slots,
        p.omega,
        p.contacts->shifted_cone,
        q);
    }
  }

  void sweep_alone(const SweepPlan &p, const bool check)
  {
    for (unsigned i = 0; i < p.n_listed(); ++i)
      sweep_task(p, p.list[i], check);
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
  // The plan of a solve is written by the caller before its first sweep
  // opens, and read by the second thread only between its entry into a
  // sweep (inside = generation, then the claim word found open) and its
  // exit (inside = 0); at the end of the solve the caller closes the claim
  // word and waits for the exit before it writes the next plan.
  struct SweepTeam::Worker
  {
    std::atomic<std::uint64_t> claim{0};
    alignas(64) std::atomic<std::uint32_t> inside{0};
    std::atomic<std::uint64_t> swept{0}; // tasks swept by this thread
    alignas(64) std::atomic<std::uint32_t> generation{0};
    std::atomic<bool> sleeping{false}, stop{false}, nudged{false};
    // Set when two threads were found not to pay: the thread then sleeps
    // at once instead of spinning, so that it leaves the core to whatever
    // took it.
    std::atomic<bool>       resting{false};
    std::uint64_t           reported = 0; // swept at the last Outcome
    SweepPlan               plan;
    std::vector<Finished>   finished;   // per list index
    std::vector<Dependency> depends;    // of list index i:
    std::vector<unsigned>   depends_on; // [depends_on[i], depends_on[i + 1])
    std::mutex              mutex;
    std::condition_variable wake;
    std::thread             thread;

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

    /// The dependencies of every listed task (see nsgs_team.h).
    void find_dependencies()
    {
      const SweepTasks &tasks = plan.contacts->tasks;
      const unsigned    n     = plan.n_listed();
      depends.clear();
      depends_on.assign(n + 1, 0);
      for (unsigned i = 0; i < n; ++i)
      {
        const unsigned t = plan.list[i], phase = tasks.phase(t);
        for (unsigned j = 0; j < n; ++j)
        {
          const unsigned u = plan.list[j], other = tasks.phase(u);
          if (i == j)
            depends.push_back({j, false});
          else if (other != phase && tasks.touch(t, u))
            depends.push_back({j, other < phase});
        }
        depends_on[i + 1] = unsigned(depends.size());
      }
    }

    /// Spin until the task at list index i has been swept in generation g.
    void wait_for(const unsigned i, const std::uint32_t g, double &waited)
    {
      std::atomic<std::uint32_t> &f = finished[i].generation;
      if (reached(f.load(std::memory_order_acquire), g))
        return;
      const auto t0 = Clock::now();
      for (unsigned spins = 0; !reached(f.load(std::memory_order_acquire), g);
           ++spins)
        if (spins < 4096)
          cpu_relax();
        else
          std::this_thread::yield(); // should the other share this core
      waited += std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /// Claim a task of generation g for thread me (0 from the front of the
    /// phase, 1 from the back), opening the next phase once the current
    /// one is claimed; false when none is left.
    bool claim_task(const unsigned      me,
                    const std::uint32_t g,
                    unsigned           &index,
                    bool               &check)
    {
      std::uint64_t w = claim.load(std::memory_order_acquire);
      for (;;)
      {
        const Claim c = unpack(w);
        if (c.generation != g || c.phase == closed)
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
            index = me == 0 ? c.front : c.back - 1;
            check = c.check;
            return true;
          }
          continue; // w reloaded
        }
        if (c.phase + 1 >= plan.n_phases)
          return false;
        const Claim next{g,
                         c.check,
                         c.phase + 1,
                         plan.phase_first[c.phase + 1],
                         plan.phase_first[c.phase + 2]};
        // Either thread opens the next phase; w is reloaded if the other did.
        if (claim.compare_exchange_strong(w, pack(next)))
          w = pack(next);
      }
    }

    /// Claim and sweep tasks of generation g until none is left, each once
    /// its dependencies are done; returns how many this thread swept.
    unsigned take_part(const unsigned me, const std::uint32_t g, double &waited)
    {
      unsigned n = 0, index = 0;
      bool     check = false;
      while (claim_task(me, g, index, check))
      {
        for (unsigned d = depends_on[index]; d < depends_on[index + 1]; ++d)
          wait_for(depends[d].index, depends[d].same_sweep ? g : g - 1, waited);
        sweep_task(plan, plan.list[index], check);
        finished[index].generation.store(g, std::memory_order_release);
        ++n;
      }
      return n;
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
        inside.store(seen);
        const Claim c = unpack(claim.load());
        if (c.generation == seen && c.phase != closed)
        {
          double waited = 0.;
          swept.fetch_add(take_part(1, seen, waited),
                          std::memory_order_relaxed);
        }
        inside.store(0, std::memory_order_release);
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

  void SweepTeam::begin(const SweepPlan &plan)
  {
    // The second thread is outside any sweep (end()): the plan is free to
    // write. Every task counts as swept in the current generation, so that
    // the first sweep's tasks wait for nothing of an earlier one.
    Worker &w = *worker;
    w.plan    = plan;
    w.find_dependencies();
    const std::uint32_t   g = w.generation.load(std::memory_order_relaxed);
    std::vector<Finished> fresh(plan.n_listed());
    w.finished.swap(fresh);
    for (auto &f : w.finished)
      f.generation.store(g, std::memory_order_relaxed);
  }

  SweepTeam::Outcome SweepTeam::sweep(const bool check)
  {
    Worker             &w = *worker;
    Outcome             out;
    const SweepPlan    &plan = w.plan;
    const std::uint32_t g    = w.generation.load(std::memory_order_relaxed) + 1;
    w.claim.store(
      pack({g, check, 0, plan.phase_first[0], plan.phase_first[1]}));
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
    w.take_part(0, g, out.waited);
    if (check)
      out.waited += finish();
    const std::uint64_t swept = w.swept.load(std::memory_order_relaxed);
    out.worker_tasks          = unsigned(swept - w.reported);
    w.reported                = swept;
    return out;
  }

  double SweepTeam::finish()
  {
    Worker             &w      = *worker;
    const std::uint32_t g      = w.generation.load(std::memory_order_relaxed);
    double              waited = 0.;
    for (unsigned i = 0; i < w.finished.size(); ++i)
      w.wait_for(i, g, waited);
    return waited;
  }

  void SweepTeam::end()
  {
    Worker &w = *worker;
    finish();
    // Close the sweep and wait for the second thread to leave it.
    const std::uint32_t g = w.generation.load(std::memory_order_relaxed);
    w.claim.store(pack({g, false, closed, 0, 0}));
    for (unsigned spins = 0; w.inside.load() != 0; ++spins)
      if (spins < 4096)
        cpu_relax();
      else
        std::this_thread::yield();
  }
} // namespace slump::dem
