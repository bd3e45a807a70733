#include <slump/common/checks.h>

#include <slump/dem/contact_law.h>
#include <slump/dem/nsgs.h>
#include <slump/dem/nsgs_simd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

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
  }

  void ContactSet::clear()
  {
    ij.clear();
    pair.clear();
    for (auto *v : {&nx,
                    &ny,
                    &inv_wnn,
                    &inv_wtt,
                    &wnn,
                    &wtt,
                    &c_n,
                    &cohesion,
                    &shifted,
                    &mu,
                    &gap,
                    &r_n,
                    &r_t})
      v->clear();
    segments.clear();
  }

  void ContactSet::copy_body_constants(const std::vector<BodyLever> &levers)
  {
    const std::size_t n = size();
    for (auto *v : {&li, &lj, &si, &sj})
      v->resize(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::uint32_t i = ij[2 * k], j = ij[2 * k + 1];
      li[k] = levers[i].lever;
      lj[k] = levers[j].lever;
      si[k] = levers[i].spin;
      sj[k] = levers[j].spin;
    }
  }

  void ContactSet::push_back(std::uint32_t i,
                             std::uint32_t j,
                             std::uint32_t pair_,
                             double        nx_,
                             double        ny_,
                             double        w_nn,
                             double        w_tt,
                             double        inv_w_nn,
                             double        inv_w_tt,
                             double        c_n_,
                             double        cohesion_,
                             double        mu_,
                             double        gap_,
                             double        r_n_,
                             double        r_t_)
  {
    ij.push_back(i);
    ij.push_back(j);
    pair.push_back(pair_);
    nx.push_back(nx_);
    ny.push_back(ny_);
    wnn.push_back(w_nn);
    wtt.push_back(w_tt);
    inv_wnn.push_back(inv_w_nn);
    inv_wtt.push_back(inv_w_tt);
    c_n.push_back(c_n_);
    cohesion.push_back(cohesion_);
    shifted.push_back(cohesion_ - c_n_ * inv_w_nn);
    mu.push_back(mu_);
    gap.push_back(gap_);
    r_n.push_back(r_n_);
    r_t.push_back(r_t_);
  }

  namespace
  {
    // max(x, 0) without a branch: whether a contact is open or closed is
    // data-dependent and unpredictable, and a branch would mispredict often
    // (GCC compiles std::max(0., x) to one).
    inline double positive_part(const double x)
    {
#if defined(__SSE2__)
      return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
      return x > 0. ? x : 0.;
#endif
    }

    // clamp(x, -s, s) without a branch.
    inline double clamp_symmetric(const double x, const double s)
    {
#if defined(__SSE2__)
      return _mm_cvtsd_f64(
        _mm_min_sd(_mm_max_sd(_mm_set_sd(x), _mm_set_sd(-s)), _mm_set_sd(s)));
#else
      return std::min(std::max(x, -s), s);
#endif
    }

    // The NSGS kernel over the contacts [begin, end) of one colour. The
    // contacts of a colour share no disk, so the loop carries no dependency
    // through the velocities and the processor overlaps the iterations.
    // The local solve is signorini_coulomb() (contact_law.h) with the
    // offsets folded into one constant: r~_n = max(0, r_n - u_n / W_nn +
    // shifted), shifted = F_adh h - c_n / W_nn; r_n = r~_n - F_adh h;
    // s = mu max(r_n + [shifted cone] F_adh h, 0); r_t = clamp(r_t - u_t /
    // W_tt, -s, s).
    template <bool check, bool relax>
    void sweep_range(ContactSet &c,
                     BodySlot *__restrict body,
                     const unsigned begin,
                     const unsigned end,
                     const double   omega,
                     QuadSums      &q)
    {
      const std::uint32_t *__restrict ij = c.ij.data();
      const double *__restrict nx        = c.nx.data();
      const double *__restrict ny        = c.ny.data();
      const double *__restrict iwn       = c.inv_wnn.data();
      const double *__restrict iwt       = c.inv_wtt.data();
      const double *__restrict sh        = c.shifted.data();
      const double *__restrict coh       = c.cohesion.data();
      const double *__restrict mu        = c.mu.data();
      const double *__restrict li        = c.li.data();
      const double *__restrict lj        = c.lj.data();
      const double *__restrict si        = c.si.data();
      const double *__restrict sj        = c.sj.data();
      double *__restrict rn              = c.r_n.data();
      double *__restrict rt              = c.r_t.data();
      const double cone                  = c.shifted_cone ? 1. : 0.;
      for (unsigned k = begin; k < end; ++k)
      {
        BodySlot    &A   = body[ij[2 * k]];
        BodySlot    &B   = body[ij[2 * k + 1]];
        const double dvx = B.vx - A.vx, dvy = B.vy - A.vy;
        const double un = dvx * nx[k] + dvy * ny[k];
        const double ut = dvx * ny[k] - dvy * nx[k] + A.w * li[k] + B.w * lj[k];
        const double rn0 = rn[k], rt0 = rt[k];
        double       rn1 = positive_part(rn0 - un * iwn[k] + sh[k]) - coh[k];
        const double s   = mu[k] * positive_part(rn1 + cone * coh[k]);
        double       rt1 = clamp_symmetric(rt0 - ut * iwt[k], s);
        if (relax)
        {
          rn1 = rn0 + omega * (rn1 - rn0);
          rt1 = rt0 + omega * (rt1 - rt0);
        }
        const double dn = rn1 - rn0, dt = rt1 - rt0;
        rn[k]           = rn1;
        rt[k]           = rt1;
        const double px = dn * nx[k] + dt * ny[k];
        const double py = dn * ny[k] - dt * nx[k];
        B.vx += B.inv_mass * px;
        B.vy += B.inv_mass * py;
        A.vx -= A.inv_mass * px;
        A.vy -= A.inv_mass * py;
        A.w += si[k] * dt;
        B.w += sj[k] * dt;
        if (check)
        {
          // dV = W (r - r'), rbar = (r + r') / 2.
          const double wn = c.wnn[k], wt = c.wtt[k];
          const double dvn = wn * dn, dvt = wt * dt;
          const double bn = 0.5 * (rn1 + rn0), bt = 0.5 * (rt1 + rt0);
          // Active contacts only (rbar != 0); a product, not a branch.
          const double active = (bn != 0.) | (bt != 0.) ? 1. : 0.;
          const double dv2    = active * (dvn * dvn + dvt * dvt);
          q.n_active += active;
          q.dv2 += dv2;
          q.dv2rr += dv2 * (bn * bn + bt * bt);
          q.wr2 += wn * wn * bn * bn + wt * wt * bt * bt;
          q.wrr += wn * bn * bn + wt * bt * bt;
          q.dvr += bn * dvn + bt * dvt;
        }
      }
    }

    // One block of the sweep, colour by colour in the step's order: with
    // the packed copy (packed != nullptr) through the packed kernel, else
    // with the AVX-512 kernel on the ContactSet in place (simd) for the
    // whole groups of eight and the scalar kernel for the rest; the
    // overflow colour (63) may hold dependent updates and is always scalar.
    template <bool check>
    void sweep_block(ContactSet                  &c,
                     PackedContacts              *packed,
                     const bool                   simd,
                     SlotVelocities              &v,
                     const std::vector<unsigned> &order,
                     const double                 omega,
                     QuadSums                    &q)
    {
      const bool relax = omega != 1.;
      for (const unsigned s : order)
      {
        const Segment &seg   = c.segments[s];
        unsigned       begin = seg.begin;
        if (packed && seg.colour < 63)
        {
          const auto kernel = relax ? sweep_blocks_simd<check, true>
                                    : sweep_blocks_simd<check, false>;
          kernel(packed->data(),
                 packed->first(s),
                 packed->end(s),
                 v.data(),
                 omega,
                 c.shifted_cone,
                 q);
          continue;
        }
        if (simd && seg.colour < 63)
        {
          const auto kernel = relax ? sweep_range_simd<check, true>
                                    : sweep_range_simd<check, false>;
          kernel(c, v.data(), seg.begin, seg.end, omega, q);
          begin += (seg.end - seg.begin) / 8 * 8;
        }
        if (relax)
          sweep_range<check, true>(c, v.data(), begin, seg.end, omega, q);
        else
          sweep_range<check, false>(c, v.data(), begin, seg.end, omega, q);
      }
    }
  } // namespace

  // A second thread that sweeps block 1 while the caller sweeps block 0.
  // It spins briefly for work (a sweep of a settled packing takes tens of
  // microseconds) and then sleeps on a condition variable, so that it does
  // not burn a core between time steps.
  struct NsgsSolver::Workers
  {
    std::thread             thread;
    std::mutex              mutex;
    std::condition_variable wake;
    std::atomic<unsigned>   generation{0}, done{0};
    // The generation whose block 1 was taken, by the worker or by the
    // caller (who takes it over when the worker has not started it, e.g.
    // because the other core is busy): each is swept exactly once.
    std::atomic<unsigned>      claimed{0};
    std::atomic<std::uint64_t> swept{0}; // blocks swept by the worker
    std::atomic<bool>          sleeping{false}, stop{false};
    // The task of the current generation.
    ContactSet                  *contacts = nullptr;
    PackedContacts              *packed   = nullptr;
    bool                         simd     = false;
    SlotVelocities              *v        = nullptr;
    const std::vector<unsigned> *order    = nullptr;
    double                       omega    = 1.;
    bool                         check    = false;
    QuadSums                     sums;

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
        unsigned spins = 0;
        while (generation.load(std::memory_order_acquire) == seen)
        {
          if (++spins < 20000)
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
        if (check)
          sweep_block<true>(*contacts, packed, simd, *v, *order, omega, sums);
        else
          sweep_block<false>(*contacts, packed, simd, *v, *order, omega, sums);
        swept.fetch_add(1, std::memory_order_relaxed);
        done.store(seen, std::memory_order_release);
      }
    }
    void start()
    {
      {
        std::lock_guard<std::mutex> lock(mutex);
        generation.fetch_add(1, std::memory_order_acq_rel);
      }
      if (sleeping)
        wake.notify_one();
    }
    /// After the caller's block: true if the caller must sweep block 1
    /// itself (the worker had not taken it), otherwise wait for the worker.
    bool take_over()
    {
      const unsigned g        = generation.load(std::memory_order_acquire);
      unsigned       expected = g - 1;
      if (claimed.compare_exchange_strong(expected, g))
        return true;
      while (done.load(std::memory_order_acquire) != g)
        std::this_thread::yield();
      return false;
    }
  };

  NsgsSolver::NsgsSolver()  = default;
  NsgsSolver::~NsgsSolver() = default;

  std::uint64_t NsgsSolver::worker_blocks() const
  {
    return workers ? workers->swept.load() : 0;
  }

  void NsgsSolver::apply_impulses(const ContactSet &c, SlotVelocities &v)
  {
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      const double dn = c.r_n[k], dt = c.r_t[k];
      if (dn == 0. && dt == 0.)
        continue;
      BodySlot    &A  = v[c.i(k)];
      BodySlot    &B  = v[c.j(k)];
      const double px = dn * c.nx[k] + dt * c.ny[k];
      const double py = dn * c.ny[k] - dt * c.nx[k];
      B.vx += B.inv_mass * px;
      B.vy += B.inv_mass * py;
      A.vx -= A.inv_mass * px;
      A.vy -= A.inv_mass * py;
      A.w += c.si[k] * dt;
      B.w += c.sj[k] * dt;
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

    // The AVX-512 kernel sweeps the contacts in place until the first
    // check; a step that has not converged by then (a dense flow, hundreds
    // of sweeps) goes on with a packed copy of the contacts (nsgs_simd.h),
    // whose idle lanes point at three extra slots at rest with zero inverse
    // mass (one per block, so that two threads never write the same slot).
    // A settled packing (2 sweeps per step) thus does not pay for the copy.
    const bool        simd    = simd_available();
    const std::size_t n_slots = v.size();
    PackedContacts   *pc      = nullptr;
    const auto        pack    = [&]
    {
      if (!packed)
        packed = std::make_unique<PackedContacts>();
      pc = packed.get();
      v.resize(n_slots + 3, BodySlot{0., 0., 0., 0.});
      const std::uint32_t idle[3] = {std::uint32_t(n_slots),
                                     std::uint32_t(n_slots + 1),
                                     std::uint32_t(n_slots + 2)};
      pc->pack(c, idle);
    };

    const bool two_threads = p.threads == 2 && !order[1].empty();
    if (two_threads && !workers)
      workers = std::make_unique<Workers>();

    const double tol = p.tolerance;
    result.converged = false;
    for (unsigned sweep = 1; sweep <= p.max_sweeps; ++sweep)
    {
      const bool check
        = sweep == p.max_sweeps
          || (sweep >= p.first_check
              && (sweep - p.first_check) % p.check_interval == 0);
      QuadSums q[3];
      if (two_threads)
      {
        workers->contacts = &c;
        workers->packed   = pc;
        workers->simd     = simd;
        workers->v        = &v;
        workers->order    = &order[1];
        workers->omega    = p.relaxation;
        workers->check    = check;
        workers->start();
      }
      for (unsigned block = 0; block < 3; ++block)
      {
        // First barrier, after block 0: the worker's block 1 is done, or
        // the caller sweeps it now if the worker never started it.
        if (block == 1 && two_threads && !workers->take_over())
        {
          q[1] = workers->sums;
          continue;
        }
        if (check)
          sweep_block<true>(
            c, pc, simd, v, order[block], p.relaxation, q[block]);
        else
          sweep_block<false>(
            c, pc, simd, v, order[block], p.relaxation, q[block]);
      }
      result.sweeps = sweep;
      if (!check)
        continue;
      QuadSums s;
      for (const auto &b : q)
        s.add(b);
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
      if (simd && !pc && sweep < p.max_sweeps)
        pack();
    }
    if (pc)
    {
      pc->unpack_impulses(c);
      v.resize(n_slots);
    }
    result.updates = std::uint64_t(result.sweeps) * c.size();
    return result;
  }
} // namespace slump::dem
