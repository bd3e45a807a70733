#pragma once

// The sweep of packed contacts, written once for every kernel; included by
// the kernel translation units only (nsgs_scalar.cc, nsgs_avx2.cc,
// nsgs_avx512.cc), each with its lane type L:
//
//   L::Value                        double, __m256d or __m512d (with the
//                                   arithmetic operators of GCC and Clang)
//   L::width                        lanes per Value: 1, 4 or 8
//   L::broadcast, max, min          as ScalarLanes (contact_law.h)
//   L::load(p), L::store(p, v)      width doubles at p (aligned)
//   L::store_unaligned(p, v)        the same at any p
//   L::active(a, b)                 1 where a != 0 or b != 0, else 0
//   L::load_bodies(base, at)        the width body slots at base + at[l]
//   L::store_bodies(base, at, b)    as Bodies<L>: vx, vy, w, inv_mass
//
// A block of eight contacts is swept as 8 / width groups of lanes; each
// lane keeps its own Quad sums through the sweep of a colour, and they are
// reduced in one fixed order at its end, so every kernel adds the same
// numbers in the same order. The kernel translation units define L in an
// anonymous namespace, so each instantiation is private to its unit (no
// function compiled for AVX-512 can be picked by the linker for another
// unit).

#include <slump/dem/contact_law.h>
#include <slump/dem/contact_set.h>
#include <slump/dem/nsgs_kernels.h>

namespace slump::dem::sweep
{
  template <class L> struct Bodies
  {
    typename L::Value vx, vy, w, inv_mass;
  };

  /// The six Quad sums of a check sweep, one per lane.
  template <class L> struct QuadLanes
  {
    typename L::Value n_active, dv2, dv2rr, wr2, wrr, dvr;
  };

  /// The local updates of the lanes [l, l + width) of block P: the two
  /// bodies' local velocities, the local solve (contact_law.h), the
  /// relaxation, the impulses back to the bodies and, in a check sweep,
  /// the Quad terms: dV = W (r - r') with W = 1 / (1/W) (the blocks hold
  /// the inverses only), rbar = (r + r') / 2, active lanes
  /// rbar != 0 (idle lanes have rbar = 0 and add nothing).
  template <class L, bool check, bool relax>
  inline void update_lanes(double                 *base,
                           PackedBlock            &P,
                           const unsigned          l,
                           const typename L::Value cone,
                           const typename L::Value omega,
                           QuadLanes<L>           &q)
  {
    using V       = typename L::Value;
    Bodies<L> a   = L::load_bodies(base, P.at_i + l);
    Bodies<L> b   = L::load_bodies(base, P.at_j + l);
    const V   nx  = L::load(P.nx + l);
    const V   ny  = L::load(P.ny + l);
    const V   dvx = b.vx - a.vx;
    const V   dvy = b.vy - a.vy;
    const V   u_n = dvx * nx + dvy * ny;
    const V   u_t
      = dvx * ny - dvy * nx + a.w * L::load(P.li + l) + b.w * L::load(P.lj + l);
    const V rn0 = L::load(P.r_n + l);
    const V rt0 = L::load(P.r_t + l);
    const V coh = L::load(P.cohesion + l);
    V       rn1 = rn0;
    V       rt1 = rt0;
    signorini_coulomb<L>(u_n,
                         u_t,
                         rn1,
                         rt1,
                         L::load(P.inv_wnn + l),
                         L::load(P.inv_wtt + l),
                         L::load(P.offset + l),
                         coh,
                         L::load(P.mu + l),
                         cone * coh);
    if (relax)
    {
      rn1 = rn0 + omega * (rn1 - rn0);
      rt1 = rt0 + omega * (rt1 - rt0);
    }
    const V dn = rn1 - rn0;
    const V dt = rt1 - rt0;
    L::store(P.r_n + l, rn1);
    L::store(P.r_t + l, rt1);
    const V px = dn * nx + dt * ny;
    const V py = dn * ny - dt * nx;
    b.vx       = b.vx + b.inv_mass * px;
    b.vy       = b.vy + b.inv_mass * py;
    b.w        = b.w + L::load(P.sj + l) * dt;
    a.vx       = a.vx - a.inv_mass * px;
    a.vy       = a.vy - a.inv_mass * py;
    a.w        = a.w + L::load(P.si + l) * dt;
    L::store_bodies(base, P.at_j + l, b);
    L::store_bodies(base, P.at_i + l, a);
    if (check)
    {
      const V half   = L::broadcast(0.5);
      const V one    = L::broadcast(1.);
      const V wn     = one / L::load(P.inv_wnn + l);
      const V wt     = one / L::load(P.inv_wtt + l);
      const V dvn    = wn * dn;
      const V dvt    = wt * dt;
      const V bn     = half * (rn1 + rn0);
      const V bt     = half * (rt1 + rt0);
      const V active = L::active(bn, bt);
      const V d2     = active * (dvn * dvn + dvt * dvt);
      const V bn2    = bn * bn;
      const V bt2    = bt * bt;
      q.n_active     = q.n_active + active;
      q.dv2          = q.dv2 + d2;
      q.dv2rr        = q.dv2rr + d2 * (bn2 + bt2);
      q.wr2          = q.wr2 + (wn * wn * bn2 + wt * wt * bt2);
      q.wrr          = q.wrr + (wn * bn2 + wt * bt2);
      q.dvr          = q.dvr + (bn * dvn + bt * dvt);
    }
  }

  /// The sum of the eight lanes of one Quad sum, in the order of a tree
  /// over the lanes: ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7)).
  template <class L>
  inline double reduce(const typename L::Value (&lanes)[8 / L::width])
  {
    double x[8];
    for (unsigned g = 0; g < 8 / L::width; ++g)
      L::store_unaligned(x + g * L::width, lanes[g]);
    return ((x[0] + x[4]) + (x[2] + x[6])) + ((x[1] + x[5]) + (x[3] + x[7]));
  }

  /// The sweep of the blocks [first, end) of one colour (a SweepFunction).
  template <class L, bool check, bool relax>
  void sweep_blocks(PackedBlock *first,
                    PackedBlock *end,
                    BodySlot    *slots,
                    const double omega,
                    const bool   shifted_cone,
                    QuadSums    &sums)
  {
    static_assert(sizeof(BodySlot) == 4 * sizeof(double));
    static_assert(sizeof(PackedBlock) == 64 * 14);
    using V                  = typename L::Value;
    constexpr unsigned width = L::width, groups = 8 / width;
    double *const      base = &slots[0].vx;
    const V            cone = L::broadcast(shifted_cone ? 1. : 0.);
    const V            om   = L::broadcast(omega);
    QuadLanes<L>       q[groups];
    for (auto &g : q)
      g.n_active = g.dv2 = g.dv2rr = g.wr2 = g.wrr = g.dvr = L::broadcast(0.);
    for (PackedBlock *P = first; P != end; ++P)
      for (unsigned g = 0; g < groups; ++g)
        // The scalar kernel skips the idle lanes (both bodies the idle
        // slot; they would add exact zeros); the vector kernels sweep them.
        if (width > 1 || P->at_i[g] != P->at_j[g])
          update_lanes<L, check, relax>(base, *P, g * width, cone, om, q[g]);
    if (!check)
      return;
    const auto field = [&](V QuadLanes<L>::*f)
    {
      V lanes[groups];
      for (unsigned g = 0; g < groups; ++g)
        lanes[g] = q[g].*f;
      return reduce<L>(lanes);
    };
    sums.n_active += field(&QuadLanes<L>::n_active);
    sums.dv2 += field(&QuadLanes<L>::dv2);
    sums.dv2rr += field(&QuadLanes<L>::dv2rr);
    sums.wr2 += field(&QuadLanes<L>::wr2);
    sums.wrr += field(&QuadLanes<L>::wrr);
    sums.dvr += field(&QuadLanes<L>::dvr);
  }

  /// The four instantiations of one kernel, as SweepFunction.
  template <class L> SweepFunction select(const bool check, const bool relax)
  {
    if (check)
      return relax ? sweep_blocks<L, true, true> : sweep_blocks<L, true, false>;
    return relax ? sweep_blocks<L, false, true> : sweep_blocks<L, false, false>;
  }
} // namespace slump::dem::sweep
