#include <slump/common/checks.h>

#include <slump/dem/nsgs.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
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
  } // namespace

  // A second thread that sweeps block 1 while the caller sweeps block 0.
  // Between two sweeps of a step it spins (the gap is the interface block
  // and a check, a few microseconds); after about 50 us without work (the
  // end of a step) it sleeps on a condition variable, so that it does not
  // burn a core between steps nor take it from another process.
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
    std::atomic<bool>          sleeping{false}, stop{false};
    BlockTask                  task; // of the current generation
    QuadSums                   sums;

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
        const auto spin_start = Clock::now();
        for (unsigned spins = 0;
             generation.load(std::memory_order_acquire) == seen;
             ++spins)
        {
          cpu_relax();
          if (spins % 256 != 255)
            continue;
          // Every few microseconds: let the scheduler run another thread
          // on this core if one waits (more threads than cores), and after
          // 50 us without work, sleep.
          std::this_thread::yield();
          if (Clock::now() - spin_start < std::chrono::microseconds(50))
            continue;
          std::unique_lock<std::mutex> lock(mutex);
          sleeping = true;
          wake.wait(lock, [&] { return generation.load() != seen; });
          sleeping = false;
        }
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
    void start(const BlockTask &t)
    {
      task = t;
      // Sequentially consistent with the worker's store of sleeping and
      // its load of generation: either it sees the new generation or this
      // sees it sleeping (no lost wake-up).
      generation.fetch_add(1);
      if (sleeping.load())
      {
        std::lock_guard<std::mutex> lock(mutex);
        wake.notify_one();
      }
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

    // The second thread joins after the first check that fails, unless it
    // was found not to pay in the last sweeps (see below).
    bool     dense = false;         // a check failed in this step
    double   own = 0., waited = 0.; // s, over the shared sweeps of a window
    unsigned window = 0, missed = 0;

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
        workers->start(task[1]);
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
          own += std::chrono::duration<double>(t1 - t0).count();
          waited += std::chrono::duration<double>(t2 - t1).count();
          missed += mine;
          ++window;
          if (!mine)
          {
            q[1] = workers->sums;
            continue;
          }
        }
        sweep_block(task[block], q[block]);
      }
      if (window == 32)
      {
        // Two threads pay when the second one sweeps its block in about
        // the time the caller sweeps its own. If over 32 sweeps the caller
        // waited more than a quarter of its own time for it (the worker
        // was descheduled: more threads than free cores), or swept block 1
        // itself in half of them (the worker did not get a core), the
        // solver goes on with one thread for 256 dense sweeps, twice as
        // many after each such failure (up to 16,384), half as many after
        // a success (down to 256). The result is the same either way.
        counters.wait_time += waited;
        if (p.thread_backoff && (waited > 0.25 * own || 2 * missed > window))
        {
          shared  = false;
          skip    = backoff;
          backoff = std::min(2 * backoff, 16384u);
          ++counters.backoffs;
        }
        else
          backoff = std::max(backoff / 2, 256u);
        own = waited = 0.;
        window = missed = 0;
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
    counters.wait_time += waited;
    result.updates = std::uint64_t(result.sweeps) * c.size();
    return result;
  }
} // namespace slump::dem
