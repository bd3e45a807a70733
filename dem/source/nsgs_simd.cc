#include <slump/dem/nsgs_simd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SLUMP_DEM_HAVE_AVX512_KERNEL 1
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

  void PackedContacts::pack(const ContactSet   &c,
                            const std::uint32_t idle_slot[3])
  {
    const std::size_t n_segments = c.segments.size();
    segment_blocks.assign(n_segments + 1, 0);
    std::size_t n_blocks = 0;
    for (std::size_t s = 0; s < n_segments; ++s)
    {
      segment_blocks[s]  = std::uint32_t(n_blocks);
      const Segment &seg = c.segments[s];
      if (seg.colour < 63)
        n_blocks += (seg.end - seg.begin + 7) / 8;
    }
    segment_blocks[n_segments] = std::uint32_t(n_blocks);
    blocks.resize(n_blocks);
    lane_contact.assign(8 * n_blocks, idle);
    // Field by field, eight contiguous contacts at a time (the contacts of
    // a segment are contiguous in c); the lanes past the segment's end are
    // idle, with every constant zero, so that r stays 0 and the idle slot
    // keeps its zero velocity.
    for (std::size_t s = 0; s < n_segments; ++s)
    {
      const Segment &seg = c.segments[s];
      for (std::uint32_t b = segment_blocks[s]; b < segment_blocks[s + 1]; ++b)
      {
        PackedBlock        &P    = blocks[b];
        const std::uint32_t k0   = seg.begin + 8 * (b - segment_blocks[s]);
        const unsigned      live = std::min<std::uint32_t>(8, seg.end - k0);
        const auto copy = [&](double *to, const std::vector<double> &from)
        {
          if (live == 8)
            std::memcpy(to, from.data() + k0, 8 * sizeof(double));
          else
            for (unsigned l = 0; l < 8; ++l)
              to[l] = l < live ? from[k0 + l] : 0.;
        };
        copy(P.nx, c.nx);
        copy(P.ny, c.ny);
        copy(P.li, c.li);
        copy(P.lj, c.lj);
        copy(P.si, c.si);
        copy(P.sj, c.sj);
        copy(P.inv_wnn, c.inv_wnn);
        copy(P.inv_wtt, c.inv_wtt);
        copy(P.shifted, c.shifted);
        copy(P.cohesion, c.cohesion);
        copy(P.mu, c.mu);
        copy(P.wnn, c.wnn);
        copy(P.wtt, c.wtt);
        copy(P.r_n, c.r_n);
        copy(P.r_t, c.r_t);
        for (unsigned l = 0; l < 8; ++l)
        {
          const bool on = l < live;
          P.at_i[l] = on ? 4 * c.ij[2 * (k0 + l)] : 4 * idle_slot[seg.block];
          P.at_j[l]
            = on ? 4 * c.ij[2 * (k0 + l) + 1] : 4 * idle_slot[seg.block];
          lane_contact[8 * b + l] = on ? k0 + l : idle;
        }
      }
    }
  }

  void PackedContacts::unpack_impulses(ContactSet &c) const
  {
    for (std::size_t q = 0; q < lane_contact.size(); ++q)
    {
      const std::uint32_t k = lane_contact[q];
      if (k == idle)
        continue;
      c.r_n[k] = blocks[q / 8].r_n[q % 8];
      c.r_t[k] = blocks[q / 8].r_t[q % 8];
    }
  }

#if defined(SLUMP_DEM_HAVE_AVX512_KERNEL)
  // Everything below is compiled for AVX-512; it only runs when
  // simd_available() said so.
#pragma GCC push_options
#pragma GCC target("avx512f")
  namespace
  {
    // The bodies of eight contacts (slots at offsets at[0..7], in doubles
    // from base) as four vectors (vx, vy, w, inv_mass) of one lane per
    // contact: one aligned 256-bit load per body and a transpose in
    // registers (no gathers). Element l of the 8x4 block [r_l] goes through
    //   t_a = [r_a | r_a+4], u0 = unpacklo(t0, t1), u2 = unpacklo(t2, t3)
    // (vx and w), u1, u3 = unpackhi (vy and inv_mass), then one two-source
    // permutation per field puts body l in lane l.
    inline void load_bodies(const double        *base,
                            const std::uint32_t *at,
                            __m512d             &vx,
                            __m512d             &vy,
                            __m512d             &w,
                            __m512d             &inv_mass)
    {
      const auto row = [&](const unsigned a)
      {
        return _mm512_insertf64x4(_mm512_castpd256_pd512(
                                    _mm256_load_pd(base + at[a])),
                                  _mm256_load_pd(base + at[a + 4]),
                                  1);
      };
      const __m512d t0     = row(0);
      const __m512d t1     = row(1);
      const __m512d t2     = row(2);
      const __m512d t3     = row(3);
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
    // at[l], with one aligned 256-bit store per body (inv_mass, unchanged,
    // is written back with the velocity).
    inline void store_bodies(double              *base,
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
      _mm256_store_pd(base + at[0], _mm512_castpd512_pd256(t0));
      _mm256_store_pd(base + at[1], _mm512_castpd512_pd256(t1));
      _mm256_store_pd(base + at[2], _mm512_castpd512_pd256(t2));
      _mm256_store_pd(base + at[3], _mm512_castpd512_pd256(t3));
      _mm256_store_pd(base + at[4], _mm512_extractf64x4_pd(t0, 1));
      _mm256_store_pd(base + at[5], _mm512_extractf64x4_pd(t1, 1));
      _mm256_store_pd(base + at[6], _mm512_extractf64x4_pd(t2, 1));
      _mm256_store_pd(base + at[7], _mm512_extractf64x4_pd(t3, 1));
    }
  } // namespace

  template <bool check, bool relax>
  void sweep_blocks_simd(PackedBlock   *blocks,
                         const unsigned first,
                         const unsigned end,
                         BodySlot      *body,
                         const double   omega,
                         const bool     shifted_cone,
                         double        &n_active,
                         double        &dv2,
                         double        &dv2rr,
                         double        &wr2,
                         double        &wrr,
                         double        &dvr)
  {
    static_assert(sizeof(BodySlot) == 4 * sizeof(double));
    static_assert(sizeof(PackedBlock) == 64 * 16);
    double *const base  = &body[0].vx;
    const __m512d zero  = _mm512_setzero_pd();
    const __m512d vcone = _mm512_set1_pd(shifted_cone ? 1. : 0.);
    const __m512d vom   = _mm512_set1_pd(omega);
    const __m512d half  = _mm512_set1_pd(0.5);
    const __m512d one   = _mm512_set1_pd(1.);
    __m512d       s_act = zero, s_dv2 = zero, s_dv2rr = zero, s_wr2 = zero,
            s_wrr = zero, s_dvr = zero;
    for (PackedBlock *P = blocks + first; P != blocks + end; ++P)
    {
      __m512d avx, avy, aw, am, bvx, bvy, bw, bm;
      load_bodies(base, P->at_i, avx, avy, aw, am);
      load_bodies(base, P->at_j, bvx, bvy, bw, bm);
      const __m512d nx  = _mm512_load_pd(P->nx);
      const __m512d ny  = _mm512_load_pd(P->ny);
      const __m512d dvx = _mm512_sub_pd(bvx, avx);
      const __m512d dvy = _mm512_sub_pd(bvy, avy);
      const __m512d un
        = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
      const __m512d ut
        = _mm512_add_pd(_mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(dvx, ny),
                                                    _mm512_mul_pd(dvy, nx)),
                                      _mm512_mul_pd(aw, _mm512_load_pd(P->li))),
                        _mm512_mul_pd(bw, _mm512_load_pd(P->lj)));
      const __m512d rn0 = _mm512_load_pd(P->r_n);
      const __m512d rt0 = _mm512_load_pd(P->r_t);
      const __m512d coh = _mm512_load_pd(P->cohesion);
      // The local Signorini-Coulomb solve (nsgs.cc, sweep_range).
      __m512d rn1 = _mm512_sub_pd(
        _mm512_max_pd(
          _mm512_add_pd(
            _mm512_sub_pd(rn0, _mm512_mul_pd(un, _mm512_load_pd(P->inv_wnn))),
            _mm512_load_pd(P->shifted)),
          zero),
        coh);
      const __m512d s = _mm512_mul_pd(
        _mm512_load_pd(P->mu),
        _mm512_max_pd(_mm512_add_pd(rn1, _mm512_mul_pd(vcone, coh)), zero));
      const __m512d ns  = _mm512_sub_pd(zero, s);
      __m512d       rt1 = _mm512_min_pd(
        _mm512_max_pd(
          _mm512_sub_pd(rt0, _mm512_mul_pd(ut, _mm512_load_pd(P->inv_wtt))),
          ns),
        s);
      if (relax)
      {
        rn1 = _mm512_add_pd(rn0, _mm512_mul_pd(vom, _mm512_sub_pd(rn1, rn0)));
        rt1 = _mm512_add_pd(rt0, _mm512_mul_pd(vom, _mm512_sub_pd(rt1, rt0)));
      }
      const __m512d dn = _mm512_sub_pd(rn1, rn0);
      const __m512d dt = _mm512_sub_pd(rt1, rt0);
      _mm512_store_pd(P->r_n, rn1);
      _mm512_store_pd(P->r_t, rt1);
      const __m512d px
        = _mm512_add_pd(_mm512_mul_pd(dn, nx), _mm512_mul_pd(dt, ny));
      const __m512d py
        = _mm512_sub_pd(_mm512_mul_pd(dn, ny), _mm512_mul_pd(dt, nx));
      store_bodies(base,
                   P->at_j,
                   _mm512_add_pd(bvx, _mm512_mul_pd(bm, px)),
                   _mm512_add_pd(bvy, _mm512_mul_pd(bm, py)),
                   _mm512_add_pd(bw, _mm512_mul_pd(_mm512_load_pd(P->sj), dt)),
                   bm);
      store_bodies(base,
                   P->at_i,
                   _mm512_sub_pd(avx, _mm512_mul_pd(am, px)),
                   _mm512_sub_pd(avy, _mm512_mul_pd(am, py)),
                   _mm512_add_pd(aw, _mm512_mul_pd(_mm512_load_pd(P->si), dt)),
                   am);
      if (check)
      {
        // dV = W (r - r'), rbar = (r + r') / 2, active lanes rbar != 0
        // (idle lanes have rbar = 0 and add nothing).
        const __m512d  wn  = _mm512_load_pd(P->wnn);
        const __m512d  wt  = _mm512_load_pd(P->wtt);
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
    if (check)
    {
      n_active += _mm512_reduce_add_pd(s_act);
      dv2 += _mm512_reduce_add_pd(s_dv2);
      dv2rr += _mm512_reduce_add_pd(s_dv2rr);
      wr2 += _mm512_reduce_add_pd(s_wr2);
      wrr += _mm512_reduce_add_pd(s_wrr);
      dvr += _mm512_reduce_add_pd(s_dvr);
    }
  }
#else
  template <bool check, bool relax>
  void sweep_blocks_simd(PackedBlock *,
                         unsigned,
                         unsigned,
                         BodySlot *,
                         double,
                         bool,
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
#define SLUMP_DEM_INSTANTIATE(check, relax)                    \
  template void sweep_blocks_simd<check, relax>(PackedBlock *, \
                                                unsigned,      \
                                                unsigned,      \
                                                BodySlot *,    \
                                                double,        \
                                                bool,          \
                                                double &,      \
                                                double &,      \
                                                double &,      \
                                                double &,      \
                                                double &,      \
                                                double &);
  SLUMP_DEM_INSTANTIATE(false, false)
  SLUMP_DEM_INSTANTIATE(false, true)
  SLUMP_DEM_INSTANTIATE(true, false)
  SLUMP_DEM_INSTANTIATE(true, true)
#undef SLUMP_DEM_INSTANTIATE
#if defined(SLUMP_DEM_HAVE_AVX512_KERNEL)
#pragma GCC pop_options
#endif

} // namespace slump::dem
