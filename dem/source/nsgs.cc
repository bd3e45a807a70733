#include <slump/common/checks.h>

#include <slump/dem/nsgs.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace slump::dem
{
  void SolverParameters::check() const
  {
    require_positive("Solver/Tolerance", tolerance);
    require(max_sweeps >= 1,
            "Solver/Maximum sweeps",
            max_sweeps,
            "must be >= 1");
    require(first_check >= 1,
            "Solver/First check",
            first_check,
            "must be >= 1");
    require(check_interval >= 1,
            "Solver/Check interval",
            check_interval,
            "must be >= 1");
    require(relaxation > 0. && relaxation <= 2.,
            "Solver/Relaxation",
            relaxation,
            "must lie in (0, 2]");
    require(threads == 1 || threads == 2,
            "Solver/Threads",
            threads,
            "must be 1 or 2");
    resolve_kernel(kernel); // throws if not available here
  }

  std::string nsgs_description(const SolverParameters &p)
  {
    std::string here;
    for (const Kernel k : available_kernels())
      here += (here.empty() ? "" : ", ") + kernel_name(k);
    return "NSGS: " + kernel_name(resolve_kernel(p.kernel))
           + " kernel (Solver/Kernel = " + kernel_name(p.kernel)
           + "; available here: " + here + "), " + std::to_string(p.threads)
           + (p.threads > 1 ? " threads" : " thread");
  }

  std::string thread_report(const ThreadStatistics &t)
  {
    const double       shared = std::max<double>(1., double(t.shared_sweeps));
    const double       timed  = std::max<double>(1., double(t.timed_sweeps));
    std::ostringstream out;
    out << std::setprecision(3) << "two threads: " << t.shared_sweeps
        << " shared sweeps, block 1 swept by the second thread in "
        << 100. * double(t.worker_blocks) / shared
        << " % of them; per shared sweep the caller swept its block in "
        << 1e6 * t.own_time / timed << " us and waited "
        << 1e6 * t.wait_time / timed << " us for the second thread; "
        << t.backoffs << " pauses on one thread";
    return out.str();
  }

  namespace
  {
    using Clock = std::chrono::steady_clock;

    inline void cpu_relax()
    {
#if defined(__SSE2__)
      _mm_pause();
#endif
    }

    // What one block of a sweep needs: the contacts, the slots, the
    // colour order of the block and the kernel's sweep.
    struct BlockTask
    {
      ContactSet                  *contacts = nullptr;
      SlotVelocities              *v        = nullptr;
      const std::vector<unsigned> *order    = nullptr;
      SweepFunction                sweep    = nullptr;
      double                       omega    = 1.;
    };

    // One block of the sweep, colour by colour in the step's order.
    void sweep_block(const BlockTask &t, QuadSums &q)
    {
      PackedBlock *blocks = t.contacts->blocks();
      for (const unsigned s : *t.order)
      {
        const ContactSegment &seg = t.contacts->segments[s];
        t.sweep(blocks + seg.first_block,
                blocks + seg.end_block,
                t.v->data(),
                t.omega,
                t.contacts->shifted_cone,
                q);
      }
    }

    // Whether two threads pay, judged over windows of 32 shared sweeps. A
    // shared sweep costs the caller's own block plus its wait for the
    // worker; one thread would sweep both blocks, about twice its own. Two
    // threads pay while the wait stays well below the own time: on a
    // virtual machine one core may run 20 % slower than the other for a
    // while, and two threads still pay then. They do not pay if over the
    // window the caller waited more than 3/4 of its own time (the worker
    // was descheduled: more threads than free cores), or swept block 1
    // itself in half of the sweeps (the worker did not get a core).
    //
    // A worker that starts is not yet up to speed: waking it takes 5-100
    // us, and its block's data are in the caller's cache (the assembly
    // wrote them there, or the caller swept the block itself during a
    // pause): its first blocks cost more than the next ones. They say
    // nothing of whether two threads pay and are left out of the window,
    // up to its fourth block or 256 sweeps (a worker that sweeps nothing
    // by then has no core, and counts as missing).
    struct ShareWindow
    {
      unsigned started_sweeps = 0, started_blocks = 0;
      double   own = 0., waited = 0.; // s, over the window's sweeps
      unsigned window = 0, missed = 0;

      /// The worker starts (a new step, after a pause, or a wake-up).
      void restart()
      {
        started_sweeps = started_blocks = 0;
      }
      /// One shared sweep: the caller's block took own_s, then it waited
      /// waited_s; mine: the caller swept block 1 itself.
      void record(const double own_s, const double waited_s, const bool mine)
      {
        ++started_sweeps;
        started_blocks += !mine;
        if (started_blocks <= 4 && started_sweeps <= 256)
          return;
        own += own_s;
        waited += waited_s;
        missed += mine;
        ++window;
      }
      bool full() const
      {
        return window == 32;
      }
      /// Add the window to the counters and start the next one; true if
      /// two threads paid over it.
      bool close(ThreadStatistics &counters)
      {
        const bool paid = waited <= 0.75 * own && 2 * missed <= window;
        counters.wait_time += waited;
        counters.own_time += own;
        counters.timed_sweeps += window;
        own = waited = 0.;
        window = missed = 0;
        return paid;
      }
    };
  } // namespace

  // A second thread that sweeps block 1 while the caller sweeps block 0.
  // Between two sweeps it spins (the gap is the interface block and a
  // check, a few microseconds), and it keeps spinning through the gap
  // between the solves of two dense steps (detection and assembly, 0.3-1.5
  // ms for 4,200 disks): waking a sleeping thread costs 5-100 us, median
  // 70 us, measured on a 2-core virtual machine, several sweeps' worth.
  // After `spin_budget` without work it sleeps on a condition variable, so
  // that it does not burn a core once the packing has settled; while it
  // spins it yields every few microseconds to any other thread waiting
  // for the core.
  struct NsgsSolver::Workers
  {
    std::thread             thread;
    std::mutex              mutex;
    std::condition_variable wake;
    std::atomic<unsigned>   generation{0}, done{0};
    // The generation whose block 1 was taken, by the worker or by the
    // caller (who takes it over when the worker has not started it):
    // each is swept exactly once.
    std::atomic<unsigned>      claimed{0};
    std::atomic<std::uint64_t> swept{0}; // blocks swept by the worker
    std::atomic<bool>          sleeping{false}, stop{false}, nudged{false};
    // Set when two threads were found not to pay (a pause): the worker
    // then sleeps at once instead of spinning, so that it leaves the core
    // to whatever took it.
    std::atomic<bool> resting{false};
    BlockTask         task; // of the current generation
    QuadSums          sums;

    Workers()
    {
      thread = std::thread([this] { loop(); });
    }
    ~Workers()
    {
      {
        std::lock_guard<std::mutex> lock(mutex);
        stop = true;
        generation.fetch_add(1);
      }
      wake.notify_one();
      thread.join();
    }
    void loop()
    {
      unsigned seen = 0;
      for (;;)
      {
        wait_for_work(seen);
        seen = generation.load(std::memory_order_acquire);
        if (stop)
          return;
        unsigned expected = seen - 1;
        if (!claimed.compare_exchange_strong(expected, seen))
          continue; // the caller took it
        sums = QuadSums();
        sweep_block(task, sums);
        swept.fetch_add(1, std::memory_order_relaxed);
        done.store(seen, std::memory_order_release);
      }
    }
    static constexpr std::chrono::microseconds spin_budget{2000};
    /// Spin until a generation after seen; after spin_budget without one
    /// (at once when resting), sleep until woken (by start, or by
    /// wake_early, after which it spins again).
    void wait_for_work(const unsigned seen)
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
    /// Wake a sleeping worker ahead of the work (waking a sleeping thread
    /// takes tens of microseconds, longer on a virtual machine, where the
    /// core may have been handed back to the host), so that it spins
    /// when the first shared sweep starts.
    void wake_early()
    {
      resting.store(false, std::memory_order_relaxed);
      if (!sleeping.load())
        return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        nudged = true;
      }
      wake.notify_one();
    }
    /// Hand block 1 of the next sweep to the worker. Returns true if the
    /// worker was asleep (this sweep then pays its wake-up).
    bool start(const BlockTask &t)
    {
      task = t;
      resting.store(false, std::memory_order_relaxed);
      // Sequentially consistent with the worker's store of sleeping and
      // its load of generation: either it sees the new generation or this
      // sees it sleeping (no lost wake-up).
      generation.fetch_add(1);
      if (!sleeping.load())
        return false;
      {
        std::lock_guard<std::mutex> lock(mutex);
      }
      wake.notify_one();
      return true;
    }
    /// After the caller's block: true if the caller must sweep block 1
    /// itself (the worker had not taken it), otherwise wait for the worker.
    bool take_over()
    {
      const unsigned g        = generation.load(std::memory_order_relaxed);
      unsigned       expected = g - 1;
      if (claimed.compare_exchange_strong(expected, g))
        return true;
      // The worker took it: wait for it, spinning, and after a while
      // letting the scheduler run it should it share this core.
      for (unsigned spins = 0; done.load(std::memory_order_acquire) != g;
           ++spins)
        if (spins < 4096)
          cpu_relax();
        else
          std::this_thread::yield();
      return false;
    }
  };

  NsgsSolver::NsgsSolver()  = default;
  NsgsSolver::~NsgsSolver() = default;

  ThreadStatistics NsgsSolver::thread_statistics() const
  {
    ThreadStatistics s = counters;
    s.worker_blocks    = workers ? workers->swept.load() : 0;
    return s;
  }

  void NsgsSolver::apply_impulses(const ContactSet &c, SlotVelocities &v)
  {
    double *const base = &v[0].vx;
    for (std::size_t b = 0; b < c.n_blocks(); ++b)
    {
      const PackedBlock &P = c.blocks()[b];
      // Every lane, without a branch: a lane without impulse (an idle one
      // too) adds zeros.
      for (unsigned l = 0; l < 8; ++l)
      {
        const double dn = P.r_n[l], dt = P.r_t[l];
        double      *A  = base + P.at_i[l];
        double      *B  = base + P.at_j[l];
        const double px = dn * P.nx[l] + dt * P.ny[l];
        const double py = dn * P.ny[l] - dt * P.nx[l];
        B[0] += B[3] * px;
        B[1] += B[3] * py;
        A[0] -= A[3] * px;
        A[1] -= A[3] * py;
        A[2] += P.si[l] * dt;
        B[2] += P.sj[l] * dt;
      }
    }
  }

  SolveStatistics NsgsSolver::solve(ContactSet             &c,
                                    SlotVelocities         &v,
                                    const SolverParameters &p,
                                    Rng                    &rng)
  {
    SolveStatistics result;
    if (c.size() == 0)
      return result;
    // Colour order of each block, drawn once for this step (Fisher-Yates).
    std::vector<unsigned> order[3];
    for (unsigned s = 0; s < c.segments.size(); ++s)
      order[c.segments[s].block].push_back(s);
    for (auto &o : order)
      for (std::size_t k = o.size(); k > 1; --k)
        std::swap(o[k - 1], o[rng.below(k)]);

    const Kernel  kernel = resolve_kernel(p.kernel);
    const bool    relax  = p.relaxation != 1.;
    SweepFunction plain  = sweep_function(kernel, false, relax);
    SweepFunction checks = sweep_function(kernel, true, relax);

    const bool two_threads = p.threads == 2 && !order[1].empty();
    if (two_threads && !workers)
      workers = std::make_unique<Workers>();
    // Dense steps come in runs (a slump): after one, wake the worker now,
    // so that its wake-up overlaps the sweeps before the first check.
    if (two_threads && last_step_dense && skip == 0)
      workers->wake_early();

    // The second thread joins after the first check that fails, unless it
    // was found not to pay in the last sweeps (see below).
    bool        dense = false; // a check failed in this step
    ShareWindow share;

    const double tol = p.tolerance;
    result.converged = false;
    bool shared      = false; // the second thread joined this step
    for (unsigned sweep = 1; sweep <= p.max_sweeps; ++sweep)
    {
      const bool check
        = sweep == p.max_sweeps
          || (sweep >= p.first_check
              && (sweep - p.first_check) % p.check_interval == 0);
      BlockTask task[3];
      for (unsigned b = 0; b < 3; ++b)
        task[b] = {&c, &v, &order[b], check ? checks : plain, p.relaxation};
      QuadSums          q[3];
      Clock::time_point t0;
      if (shared)
      {
        if (workers->start(task[1]))
          share.restart(); // it was asleep
        ++counters.shared_sweeps;
        t0 = Clock::now();
      }
      for (unsigned block = 0; block < 3; ++block)
      {
        // After block 0: the worker's block 1 is done, or the caller
        // sweeps it now if the worker has not started it.
        if (block == 1 && shared)
        {
          const auto t1   = Clock::now();
          const bool mine = workers->take_over();
          const auto t2   = Clock::now();
          share.record(std::chrono::duration<double>(t1 - t0).count(),
                       std::chrono::duration<double>(t2 - t1).count(),
                       mine);
          if (!mine)
          {
            q[1] = workers->sums;
            continue;
          }
        }
        sweep_block(task[block], q[block]);
      }
      if (share.full())
      {
        // Two threads did not pay over the window (ShareWindow): the
        // solver goes on with one thread for 256 dense sweeps, twice as
        // many after each such failure (up to 16,384), half as many after
        // a success (down to 256). The result is the same either way.
        if (!share.close(counters) && p.thread_backoff)
        {
          shared = false;
          share.restart();
          workers->resting = true;
          skip             = backoff;
          backoff          = std::min(2 * backoff, 16384u);
          ++counters.backoffs;
        }
        else
          backoff = std::max(backoff / 2, 256u);
      }
      else if (dense && !shared && two_threads)
      {
        // One thread for now: count down to the next try.
        skip   = skip > 0 ? skip - 1 : 0;
        shared = skip == 0;
      }
      result.sweeps = sweep;
      if (!check)
        continue;
      QuadSums s;
      for (const auto &b : q)
      {
        s.n_active += b.n_active;
        s.dv2 += b.dv2;
        s.dv2rr += b.dv2rr;
        s.wr2 += b.wr2;
        s.wrr += b.wrr;
        s.dvr += b.dvr;
      }
      if (s.n_active == 0. || s.wrr == 0.)
      {
        result.residual  = 0.;
        result.converged = true;
        break;
      }
      const double n        = s.n_active;
      const double quad_dv  = std::sqrt(s.dv2 / n) / std::sqrt(s.wr2 / n);
      const double quad_dvr = std::sqrt(s.dv2rr / n) / (s.wrr / n);
      const double mean_dvr = std::abs(s.dvr) / s.wrr;
      result.residual       = std::max({quad_dv, quad_dvr, mean_dvr});
      if (!std::isfinite(result.residual))
        break;
      if (result.residual < tol)
      {
        result.converged = true;
        break;
      }
      // Not converged at a check: a dense step, the second thread joins.
      if (!dense)
        shared = two_threads && skip == 0;
      dense = true;
    }
    share.close(counters);
    last_step_dense = dense;
    result.updates  = std::uint64_t(result.sweeps) * c.size();
    return result;
  }
} // namespace slump::dem
