#include <slump/common/checks.h>

#include <slump/dem/nsgs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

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
    require(strips >= 2 && strips <= 64,
            "Solver/Strips",
            strips,
            "must lie in [2, 64]");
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
    const double       tasks = std::max<double>(1., double(t.shared_tasks));
    const double       timed = std::max<double>(1., double(t.timed_sweeps));
    std::ostringstream out;
    out << std::setprecision(3) << "two threads: " << t.shared_sweeps
        << " shared sweeps, the second thread swept "
        << 100. * double(t.worker_tasks) / tasks
        << " % of their tasks; per shared sweep the caller swept its tasks "
           "in "
        << 1e6 * t.own_time / timed << " us and waited "
        << 1e6 * t.wait_time / timed << " us for the second thread; "
        << t.backoffs << " pauses on one thread";
    return out.str();
  }

  namespace
  {
    using Clock = std::chrono::steady_clock;

    // Whether two threads pay, judged over windows of 32 shared sweeps. A
    // shared sweep costs the caller its own tasks plus its waits for the
    // second thread (at the ends of the phases); one thread would sweep
    // the second thread's tasks too. Two threads pay while the waits stay
    // well below what the second thread's tasks would cost the caller (its
    // own time in the ratio of the two threads' tasks): on a virtual
    // machine one core may run 20 % slower than the other for a while, and
    // two threads still pay then. They do not pay if over the window the
    // caller waited more than 3/4 of that (the second thread was
    // descheduled in the middle of a task: more threads than free cores),
    // or the second thread swept no task in half of the sweeps (it did not
    // get a core).
    //
    // A second thread that starts is not yet up to speed: waking it takes
    // 5-100 us, and its tasks' data are in the caller's cache (the
    // assembly wrote them there, or the caller swept them itself during a
    // pause): its first sweeps cost more than the next ones. They say
    // nothing of whether two threads pay and are left out of the window,
    // up to its fourth sweep with a task or 256 sweeps (a second thread
    // that sweeps nothing by then has no core, and counts as missing).
    struct ShareWindow
    {
      unsigned started_sweeps = 0, started_with_tasks = 0;
      double   own = 0., waited = 0.;   // s, over the window's sweeps
      double   tasks = 0., theirs = 0.; // of the window's sweeps
      unsigned window = 0, missed = 0;

      /// The second thread starts (a new step, after a pause, a wake-up).
      void restart()
      {
        started_sweeps = started_with_tasks = 0;
      }
      /// One shared sweep of n tasks: the caller swept its tasks in own_s
      /// and waited waited_s; the second thread swept `second` tasks.
      void record(const double   own_s,
                  const double   waited_s,
                  const unsigned n,
                  const unsigned second)
      {
        ++started_sweeps;
        started_with_tasks += second > 0;
        if (started_with_tasks <= 4 && started_sweeps <= 256)
          return;
        own += own_s;
        waited += waited_s;
        tasks += n;
        theirs += second;
        missed += second == 0;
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
        // What the second thread's tasks would have cost the caller.
        const double saved
          = own * std::min(theirs / std::max(tasks - theirs, 1.), 1.);
        const bool paid = waited <= 0.75 * saved && 2 * missed <= window;
        counters.wait_time += waited;
        counters.own_time += own;
        counters.timed_sweeps += window;
        own = waited = tasks = theirs = 0.;
        window = missed = 0;
        return paid;
      }
    };
  } // namespace

  NsgsSolver::NsgsSolver()  = default;
  NsgsSolver::~NsgsSolver() = default;

  ThreadStatistics NsgsSolver::thread_statistics() const
  {
    ThreadStatistics s = counters;
    s.worker_tasks     = team ? team->worker_tasks() : 0;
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


  void NsgsSolver::plan_tasks(ContactSet &c, Rng &rng)
  {
    const SweepTasks &tasks = c.tasks;
    const unsigned    n     = tasks.size();
    // The segments of each task, then their colour order (Fisher-Yates),
    // task by task in task order.
    order_first.assign(n + 1, 0);
    for (const ContactSegment &seg : c.segments)
      ++order_first[seg.block + 1];
    for (unsigned t = 0; t < n; ++t)
      order_first[t + 1] += order_first[t];
    order.resize(c.segments.size());
    {
      std::vector<unsigned> fill(order_first.begin(), order_first.end() - 1);
      for (unsigned s = 0; s < c.segments.size(); ++s)
        order[fill[c.segments[s].block]++] = s;
    }
    for (unsigned t = 0; t < n; ++t)
      for (unsigned k = order_first[t + 1] - order_first[t]; k > 1; --k)
        std::swap(order[order_first[t] + k - 1],
                  order[order_first[t] + rng.below(k)]);
    // The tasks with contacts, phase by phase (the phases without any
    // left out).
    list.clear();
    plan        = SweepPlan();
    unsigned np = 0;
    for (unsigned phase = 0; phase < SweepTasks::n_phases; ++phase)
    {
      const auto first = unsigned(list.size());
      for (unsigned t = tasks.phase_begin(phase);
           t < tasks.phase_begin(phase + 1);
           ++t)
        if (order_first[t + 1] > order_first[t])
          list.push_back(t);
      if (list.size() > first)
        plan.phase_first[np++] = first;
    }
    plan.phase_first[np] = unsigned(list.size());
    plan.n_phases        = np;
    plan.list            = list.data();
    plan.order           = order.data();
    plan.order_first     = order_first.data();
    plan.contacts        = &c;
    sums.assign(n, TaskSums());
    plan.sums = sums.data();
  }

  SolveStatistics NsgsSolver::solve(ContactSet             &c,
                                    SlotVelocities         &v,
                                    const SolverParameters &p,
                                    Rng                    &rng)
  {
    SolveStatistics result;
    if (c.size() == 0)
      return result;
    plan_tasks(c, rng);
    plan.slots = v.data();
    plan.omega = p.relaxation;

    const Kernel  kernel = resolve_kernel(p.kernel);
    const bool    relax  = p.relaxation != 1.;
    SweepFunction plain  = sweep_function(kernel, false, relax);
    SweepFunction checks = sweep_function(kernel, true, relax);

    // Two threads need a phase of two tasks or more.
    bool parallel = false;
    for (unsigned k = 0; k < plan.n_phases; ++k)
      parallel = parallel || plan.phase_first[k + 1] - plan.phase_first[k] > 1;
    const bool two_threads = p.threads == 2 && parallel;
    if (two_threads && !team)
      team = std::make_unique<SweepTeam>();
    // Dense steps come in runs (a slump): after one, wake the second thread
    // now, so that its wake-up overlaps the sweeps before the first check.
    if (two_threads && last_step_dense && skip == 0)
      team->wake_early();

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
      plan.sweep = check ? checks : plain;
      if (check)
        std::fill(sums.begin(), sums.end(), TaskSums());
      if (shared)
      {
        const auto               t0 = Clock::now();
        const SweepTeam::Outcome o  = team->sweep(plan);
        const double             own
          = std::chrono::duration<double>(Clock::now() - t0).count() - o.waited;
        if (o.woke)
          share.restart();
        ++counters.shared_sweeps;
        counters.shared_tasks += plan.n_listed();
        share.record(own, o.waited, plan.n_listed(), o.worker_tasks);
      }
      else
        sweep_alone(plan);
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
          team->rest();
          skip    = backoff;
          backoff = std::min(2 * backoff, 16384u);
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
      // The tasks' sums in task order, whichever thread swept them.
      QuadSums s;
      for (const TaskSums &t : sums)
      {
        s.n_active += t.sums.n_active;
        s.dv2 += t.sums.dv2;
        s.dv2rr += t.sums.dv2rr;
        s.wr2 += t.sums.wr2;
        s.wrr += t.sums.wrr;
        s.dvr += t.sums.dvr;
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
