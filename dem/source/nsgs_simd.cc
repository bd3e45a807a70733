#include <slump/dem/nsgs_simd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SLUMP_DEM_HAVE_AVX512_KERNEL 1
#define SLUMP_DEM_TARGET
#endif

namespace slump::dem
{
  namespace
  {
    bool simd_enabled = true;
  }

  void enable_simd(const bool on)
  {
    simd_enabled = on;
  }

  bool simd_available()
  {
#if defined(SLUMP_DEM_HAVE_AVX512_KERNEL)
    static const bool available = []
    {
      const char *off = std::getenv("SLUMP_DEM_SCALAR");
      if (off && off[0] && off[0] != '0')
        return false;
      __builtin_cpu_init();
      return bool(__builtin_cpu_supports("avx512f"));
    }();
    return available && simd_enabled;
#else
    return false;
#endif
  }

#if defined(SLUMP_DEM_HAVE_AVX512_KERNEL)
  // Everything below is compiled for AVX-512; it only runs when
  // simd_available() said so.
#pragma GCC push_options
#pragma GCC target("avx512f")
  namespace
  {
    // One contact, scalar (the tail of a colour), as in nsgs.cc.
    template <bool check, bool relax>
    SLUMP_DEM_TARGET inline void one_contact(ContactSet &c,
                                             BodySlot   *body,
                                             unsigned    k,
                                             double      omega,
                                             double      cone,
                                             double     *sums)
    {
      BodySlot    &A   = body[c.ij[2 * k]];
      BodySlot    &B   = body[c.ij[2 * k + 1]];
      const double dvx = B.vx - A.vx, dvy = B.vy - A.vy;
      const double un = dvx * c.nx[k] + dvy * c.ny[k];
      const double ut
        = dvx * c.ny[k] - dvy * c.nx[k] + A.w * c.li[k] + B.w * c.lj[k];
      const double rn0 = c.r_n[k], rt0 = c.r_t[k];
      double       rn1
        = std::max(rn0 - un * c.inv_wnn[k] + c.shifted[k], 0.) - c.cohesion[k];
      const double s   = c.mu[k] * std::max(rn1 + cone * c.cohesion[k], 0.);
      double       rt1 = std::min(std::max(rt0 - ut * c.inv_wtt[k], -s), s);
      if (relax)
      {
        rn1 = rn0 + omega * (rn1 - rn0);
        rt1 = rt0 + omega * (rt1 - rt0);
      }
      const double dn = rn1 - rn0, dt = rt1 - rt0;
      c.r_n[k]        = rn1;
      c.r_t[k]        = rt1;
      const double px = dn * c.nx[k] + dt * c.ny[k];
      const double py = dn * c.ny[k] - dt * c.nx[k];
      B.vx += B.inv_mass * px;
      B.vy += B.inv_mass * py;
      A.vx -= A.inv_mass * px;
      A.vy -= A.inv_mass * py;
      A.w += c.si[k] * dt;
      B.w += c.sj[k] * dt;
      if (check)
      {
        const double wn = c.wnn[k], wt = c.wtt[k];
        const double dvn = wn * dn, dvt = wt * dt;
        const double bn = 0.5 * (rn1 + rn0), bt = 0.5 * (rt1 + rt0);
        const double active = (bn != 0.) | (bt != 0.) ? 1. : 0.;
        const double d2     = active * (dvn * dvn + dvt * dvt);
        sums[0] += active;
        sums[1] += d2;
        sums[2] += d2 * (bn * bn + bt * bt);
        sums[3] += wn * wn * bn * bn + wt * wt * bt * bt;
        sums[4] += wn * bn * bn + wt * bt * bt;
        sums[5] += bn * dvn + bt * dvt;
      }
    }
  } // namespace

  namespace
  {
    // The bodies of eight contacts (slots at[0], at[2], ..., at[14]: the i
    // or the j entries of ij) as four vectors (vx, vy, w, inv_mass) of one
    // lane per contact: one aligned 256-bit load per body and a transpose
    // in registers (no gathers).
    // Element l of the 8x4 block [r_l] goes through
    //   t_a = [r_a | r_a+4], u0 = unpacklo(t0, t1), u2 = unpacklo(t2, t3)
    // (vx and w), u1, u3 = unpackhi (vy and inv_mass), then one two-source
    // permutation per field puts body l in lane l.
    inline void load_bodies(const BodySlot      *body,
                            const std::uint32_t *at,
                            __m512d             &vx,
                            __m512d             &vy,
                            __m512d             &w,
                            __m512d             &inv_mass)
    {
      const __m512d t0     = _mm512_insertf64x4(_mm512_castpd256_pd512(
                                              _mm256_load_pd(&body[at[0]].vx)),
                                            _mm256_load_pd(&body[at[8]].vx),
                                            1);
      const __m512d t1     = _mm512_insertf64x4(_mm512_castpd256_pd512(
                                              _mm256_load_pd(&body[at[2]].vx)),
                                            _mm256_load_pd(&body[at[10]].vx),
                                            1);
      const __m512d t2     = _mm512_insertf64x4(_mm512_castpd256_pd512(
                                              _mm256_load_pd(&body[at[4]].vx)),
                                            _mm256_load_pd(&body[at[12]].vx),
                                            1);
      const __m512d t3     = _mm512_insertf64x4(_mm512_castpd256_pd512(
                                              _mm256_load_pd(&body[at[6]].vx)),
                                            _mm256_load_pd(&body[at[14]].vx),
                                            1);
      const __m512i first  = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
      const __m512i second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
      const __m512d u0     = _mm512_unpacklo_pd(t0, t1);
      const __m512d u1     = _mm512_unpackhi_pd(t0, t1);
      const __m512d u2     = _mm512_unpacklo_pd(t2, t3);
      const __m512d u3     = _mm512_unpackhi_pd(t2, t3);
      vx                   = _mm512_permutex2var_pd(u0, first, u2);
      w                    = _mm512_permutex2var_pd(u0, second, u2);
      vy                   = _mm512_permutex2var_pd(u1, first, u3);
      inv_mass             = _mm512_permutex2var_pd(u1, second, u3);
    }

    // The inverse of load_bodies: (vx, vy, w) of lane l to the body at
    // at[2 l], with one aligned 256-bit store per body (inv_mass, unchanged,
    // is written back with the velocity).
    inline void store_bodies(BodySlot            *body,
                             const std::uint32_t *at,
                             const __m512d        vx,
                             const __m512d        vy,
                             const __m512d        w,
                             const __m512d        inv_mass)
    {
      const __m512i first  = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
      const __m512i second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
      // a0 = [vx0 vx1 w0 w1 | vx4 vx5 w4 w5], a2 = the same for 2, 3, 6, 7;
      // b0, b2: vy and inv_mass in the same places.
      const __m512d a0 = _mm512_permutex2var_pd(vx, first, w);
      const __m512d a2 = _mm512_permutex2var_pd(vx, second, w);
      const __m512d b0 = _mm512_permutex2var_pd(vy, first, inv_mass);
      const __m512d b2 = _mm512_permutex2var_pd(vy, second, inv_mass);
      // Rows (vx, vy, w, inv_mass): t0 = [r0 | r4], t1 = [r1 | r5], t2, t3.
      const __m512d t0 = _mm512_unpacklo_pd(a0, b0);
      const __m512d t1 = _mm512_unpackhi_pd(a0, b0);
      const __m512d t2 = _mm512_unpacklo_pd(a2, b2);
      const __m512d t3 = _mm512_unpackhi_pd(a2, b2);
      _mm256_store_pd(&body[at[0]].vx, _mm512_castpd512_pd256(t0));
      _mm256_store_pd(&body[at[2]].vx, _mm512_castpd512_pd256(t1));
      _mm256_store_pd(&body[at[4]].vx, _mm512_castpd512_pd256(t2));
      _mm256_store_pd(&body[at[6]].vx, _mm512_castpd512_pd256(t3));
      _mm256_store_pd(&body[at[8]].vx, _mm512_extractf64x4_pd(t0, 1));
      _mm256_store_pd(&body[at[10]].vx, _mm512_extractf64x4_pd(t1, 1));
      _mm256_store_pd(&body[at[12]].vx, _mm512_extractf64x4_pd(t2, 1));
      _mm256_store_pd(&body[at[14]].vx, _mm512_extractf64x4_pd(t3, 1));
    }
  } // namespace

  template <bool check, bool relax>
  SLUMP_DEM_TARGET void sweep_range_simd(ContactSet    &c,
                                         BodySlot      *body,
                                         const unsigned begin,
                                         const unsigned end,
                                         const double   omega,
                                         double        &n_active,
                                         double        &dv2,
                                         double        &dv2rr,
                                         double        &wr2,
                                         double        &wrr,
                                         double        &dvr)
  {
    const double cone = c.shifted_cone ? 1. : 0.;
    static_assert(sizeof(BodySlot) == 4 * sizeof(double));

    const __m512d zero  = _mm512_setzero_pd();
    const __m512d vcone = _mm512_set1_pd(cone);
    const __m512d vom   = _mm512_set1_pd(omega);
    const __m512d half  = _mm512_set1_pd(0.5);
    const __m512d one   = _mm512_set1_pd(1.);
    __m512d       s_act = zero, s_dv2 = zero, s_dv2rr = zero, s_wr2 = zero,
            s_wrr = zero, s_dvr = zero;
    // The arrays through restrict pointers: the stores to the body slots
    // cannot then alias the vectors' data pointers, which the compiler
    // would otherwise reload at every iteration.
    const std::uint32_t *__restrict ij_ = c.ij.data();
    const double *__restrict nx_        = c.nx.data();
    const double *__restrict ny_        = c.ny.data();
    const double *__restrict li_        = c.li.data();
    const double *__restrict lj_        = c.lj.data();
    double *__restrict r_n_             = c.r_n.data();
    double *__restrict r_t_             = c.r_t.data();
    const double *__restrict cohesion_  = c.cohesion.data();
    const double *__restrict inv_wnn_   = c.inv_wnn.data();
    const double *__restrict shifted_   = c.shifted.data();
    const double *__restrict mu_        = c.mu.data();
    const double *__restrict inv_wtt_   = c.inv_wtt.data();
    const double *__restrict si_        = c.si.data();
    const double *__restrict sj_        = c.sj.data();
    const double *__restrict wnn_       = c.wnn.data();
    const double *__restrict wtt_       = c.wtt.data();
    unsigned k                          = begin;
    for (; k + 8 <= end; k += 8)
    {
      // Slots i (the even entries of ij) and j (the odd ones).
      __m512d avx, avy, aw, am, bvx, bvy, bw, bm;
      load_bodies(body, &ij_[2 * k], avx, avy, aw, am);
      load_bodies(body, &ij_[2 * k + 1], bvx, bvy, bw, bm);
      const __m512d nx  = _mm512_loadu_pd(&nx_[k]);
      const __m512d ny  = _mm512_loadu_pd(&ny_[k]);
      const __m512d dvx = _mm512_sub_pd(bvx, avx);
      const __m512d dvy = _mm512_sub_pd(bvy, avy);
      const __m512d un
        = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
      const __m512d ut
        = _mm512_add_pd(_mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(dvx, ny),
                                                    _mm512_mul_pd(dvy, nx)),
                                      _mm512_mul_pd(aw,
                                                    _mm512_loadu_pd(&li_[k]))),
                        _mm512_mul_pd(bw, _mm512_loadu_pd(&lj_[k])));
      const __m512d rn0 = _mm512_loadu_pd(&r_n_[k]);
      const __m512d rt0 = _mm512_loadu_pd(&r_t_[k]);
      const __m512d coh = _mm512_loadu_pd(&cohesion_[k]);
      __m512d       rn1 = _mm512_sub_pd(
        _mm512_max_pd(
          _mm512_add_pd(
            _mm512_sub_pd(rn0,
                          _mm512_mul_pd(un, _mm512_loadu_pd(&inv_wnn_[k]))),
            _mm512_loadu_pd(&shifted_[k])),
          zero),
        coh);
      const __m512d s = _mm512_mul_pd(
        _mm512_loadu_pd(&mu_[k]),
        _mm512_max_pd(_mm512_add_pd(rn1, _mm512_mul_pd(vcone, coh)), zero));
      const __m512d ns  = _mm512_sub_pd(zero, s);
      __m512d       rt1 = _mm512_min_pd(
        _mm512_max_pd(
          _mm512_sub_pd(rt0, _mm512_mul_pd(ut, _mm512_loadu_pd(&inv_wtt_[k]))),
          ns),
        s);
      if (relax)
      {
        rn1 = _mm512_add_pd(rn0, _mm512_mul_pd(vom, _mm512_sub_pd(rn1, rn0)));
        rt1 = _mm512_add_pd(rt0, _mm512_mul_pd(vom, _mm512_sub_pd(rt1, rt0)));
      }
      const __m512d dn = _mm512_sub_pd(rn1, rn0);
      const __m512d dt = _mm512_sub_pd(rt1, rt0);
      _mm512_storeu_pd(&r_n_[k], rn1);
      _mm512_storeu_pd(&r_t_[k], rt1);
      const __m512d px
        = _mm512_add_pd(_mm512_mul_pd(dn, nx), _mm512_mul_pd(dt, ny));
      const __m512d py
        = _mm512_sub_pd(_mm512_mul_pd(dn, ny), _mm512_mul_pd(dt, nx));
      const __m512d mi = am, mj = bm; // the inverse masses
      store_bodies(body,
                   &ij_[2 * k + 1],
                   _mm512_add_pd(bvx, _mm512_mul_pd(mj, px)),
                   _mm512_add_pd(bvy, _mm512_mul_pd(mj, py)),
                   _mm512_add_pd(bw,
                                 _mm512_mul_pd(_mm512_loadu_pd(&sj_[k]), dt)),
                   bm);
      store_bodies(body,
                   &ij_[2 * k],
                   _mm512_sub_pd(avx, _mm512_mul_pd(mi, px)),
                   _mm512_sub_pd(avy, _mm512_mul_pd(mi, py)),
                   _mm512_add_pd(aw,
                                 _mm512_mul_pd(_mm512_loadu_pd(&si_[k]), dt)),
                   am);
      if (check)
      {
        const __m512d  wn  = _mm512_loadu_pd(&wnn_[k]);
        const __m512d  wt  = _mm512_loadu_pd(&wtt_[k]);
        const __m512d  dvn = _mm512_mul_pd(wn, dn);
        const __m512d  dvt = _mm512_mul_pd(wt, dt);
        const __m512d  bn  = _mm512_mul_pd(half, _mm512_add_pd(rn1, rn0));
        const __m512d  bt  = _mm512_mul_pd(half, _mm512_add_pd(rt1, rt0));
        const __mmask8 act = _mm512_cmp_pd_mask(bn, zero, _CMP_NEQ_UQ)
                             | _mm512_cmp_pd_mask(bt, zero, _CMP_NEQ_UQ);
        const __m512d active = _mm512_mask_blend_pd(act, zero, one);
        const __m512d d2
          = _mm512_mul_pd(active,
                          _mm512_add_pd(_mm512_mul_pd(dvn, dvn),
                                        _mm512_mul_pd(dvt, dvt)));
        const __m512d bn2 = _mm512_mul_pd(bn, bn), bt2 = _mm512_mul_pd(bt, bt);
        s_act = _mm512_add_pd(s_act, active);
        s_dv2 = _mm512_add_pd(s_dv2, d2);
        s_dv2rr
          = _mm512_add_pd(s_dv2rr, _mm512_mul_pd(d2, _mm512_add_pd(bn2, bt2)));
        s_wr2 = _mm512_add_pd(
          s_wr2,
          _mm512_add_pd(_mm512_mul_pd(_mm512_mul_pd(wn, wn), bn2),
                        _mm512_mul_pd(_mm512_mul_pd(wt, wt), bt2)));
        s_wrr = _mm512_add_pd(s_wrr,
                              _mm512_add_pd(_mm512_mul_pd(wn, bn2),
                                            _mm512_mul_pd(wt, bt2)));
        s_dvr = _mm512_add_pd(s_dvr,
                              _mm512_add_pd(_mm512_mul_pd(bn, dvn),
                                            _mm512_mul_pd(bt, dvt)));
      }
    }
    double sums[6] = {0., 0., 0., 0., 0., 0.};
    for (; k < end; ++k)
      one_contact<check, relax>(c, body, k, omega, cone, sums);
    if (check)
    {
      n_active += _mm512_reduce_add_pd(s_act) + sums[0];
      dv2 += _mm512_reduce_add_pd(s_dv2) + sums[1];
      dv2rr += _mm512_reduce_add_pd(s_dv2rr) + sums[2];
      wr2 += _mm512_reduce_add_pd(s_wr2) + sums[3];
      wrr += _mm512_reduce_add_pd(s_wrr) + sums[4];
      dvr += _mm512_reduce_add_pd(s_dvr) + sums[5];
    }
  }
#else
  template <bool check, bool relax>
  void sweep_range_simd(ContactSet &,
                        BodySlot *,
                        unsigned,
                        unsigned,
                        double,
                        double &,
                        double &,
                        double &,
                        double &,
                        double &,
                        double &)
  {
  }
#endif

  // Both kernels (AVX-512 and the empty fallback) are instantiated here.
  template void sweep_range_simd<false, false>(ContactSet &,
                                               BodySlot *,
                                               unsigned,
                                               unsigned,
                                               double,
                                               double &,
                                               double &,
                                               double &,
                                               double &,
                                               double &,
                                               double &);
  template void sweep_range_simd<false, true>(ContactSet &,
                                              BodySlot *,
                                              unsigned,
                                              unsigned,
                                              double,
                                              double &,
                                              double &,
                                              double &,
                                              double &,
                                              double &,
                                              double &);
  template void sweep_range_simd<true, false>(ContactSet &,
                                              BodySlot *,
                                              unsigned,
                                              unsigned,
                                              double,
                                              double &,
                                              double &,
                                              double &,
                                              double &,
                                              double &,
                                              double &);
  template void sweep_range_simd<true, true>(ContactSet &,
                                             BodySlot *,
                                             unsigned,
                                             unsigned,
                                             double,
                                             double &,
                                             double &,
                                             double &,
                                             double &,
                                             double &,
                                             double &);
#pragma GCC pop_options

} // namespace slump::dem
