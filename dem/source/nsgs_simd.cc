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
    // The bodies of eight contacts (the slots at base + scale at[stride l],
    // l = 0..7) as four vectors (vx, vy, w, inv_mass) of one lane per
    // contact: one aligned 256-bit load per body and a transpose in
    // registers (no gathers). Element l of the 8x4 block [r_l] goes through
    //   t_a = [r_a | r_a+4], u0 = unpacklo(t0, t1), u2 = unpacklo(t2, t3)
    // (vx and w), u1, u3 = unpackhi (vy and inv_mass), then one two-source
    // permutation per field puts body l in lane l. The packed blocks hold
    // offsets (stride 1, scale 1), the ContactSet interleaved slot indices
    // (stride 2, scale 4).
    template <unsigned stride, unsigned scale>
    inline void load_bodies(const double        *base,
                            const std::uint32_t *at,
                            __m512d             &vx,
                            __m512d             &vy,
                            __m512d             &w,
                            __m512d             &inv_mass)
    {
      const auto row = [&](const unsigned a)
      {
        return _mm512_insertf64x4(
          _mm512_castpd256_pd512(_mm256_load_pd(base + scale * at[stride * a])),
          _mm256_load_pd(base + scale * at[stride * (a + 4)]),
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

    // The inverse of load_bodies: (vx, vy, w) of lane l to its body, with
    // one aligned 256-bit store per body (inv_mass, unchanged, is written
    // back with the velocity).
    template <unsigned stride, unsigned scale>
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
      const auto    at_
        = [&](const unsigned l) { return base + scale * at[stride * l]; };
      _mm256_store_pd(at_(0), _mm512_castpd512_pd256(t0));
      _mm256_store_pd(at_(1), _mm512_castpd512_pd256(t1));
      _mm256_store_pd(at_(2), _mm512_castpd512_pd256(t2));
      _mm256_store_pd(at_(3), _mm512_castpd512_pd256(t3));
      _mm256_store_pd(at_(4), _mm512_extractf64x4_pd(t0, 1));
      _mm256_store_pd(at_(5), _mm512_extractf64x4_pd(t1, 1));
      _mm256_store_pd(at_(6), _mm512_extractf64x4_pd(t2, 1));
      _mm256_store_pd(at_(7), _mm512_extractf64x4_pd(t3, 1));
    }

    // Where the fields of eight consecutive contacts are: eight doubles
    // from each pointer (a packed block, or the ContactSet's arrays at k).
    struct EightContacts
    {
      const std::uint32_t *at_i, *at_j;
      const double        *nx, *ny, *li, *lj, *si, *sj, *inv_wnn, *inv_wtt;
      const double        *shifted, *cohesion, *mu, *wnn, *wtt;
      double              *r_n, *r_t;
    };

    // The six Quad sums of a check sweep, one lane per contact.
    struct QuadLanes
    {
      __m512d n_active, dv2, dv2rr, wr2, wrr, dvr;
      void    reduce_into(QuadSums &s) const
      {
        s.n_active += _mm512_reduce_add_pd(n_active);
        s.dv2 += _mm512_reduce_add_pd(dv2);
        s.dv2rr += _mm512_reduce_add_pd(dv2rr);
        s.wr2 += _mm512_reduce_add_pd(wr2);
        s.wrr += _mm512_reduce_add_pd(wrr);
        s.dvr += _mm512_reduce_add_pd(dvr);
      }
    };

    // Eight local updates at once: the local Signorini-Coulomb solve of
    // nsgs.cc (sweep_range) in vector registers, then the two bodies'
    // velocities, and in a check sweep the Quad sums.
    template <bool check, bool relax, unsigned stride, unsigned scale>
    inline void update_eight(double              *base,
                             const EightContacts &e,
                             const __m512d        vcone,
                             const __m512d        vom,
                             QuadLanes           &q)
    {
      const __m512d zero = _mm512_setzero_pd();
      __m512d       avx, avy, aw, am, bvx, bvy, bw, bm;
      load_bodies<stride, scale>(base, e.at_i, avx, avy, aw, am);
      load_bodies<stride, scale>(base, e.at_j, bvx, bvy, bw, bm);
      const __m512d nx  = _mm512_loadu_pd(e.nx);
      const __m512d ny  = _mm512_loadu_pd(e.ny);
      const __m512d dvx = _mm512_sub_pd(bvx, avx);
      const __m512d dvy = _mm512_sub_pd(bvy, avy);
      const __m512d un
        = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
      const __m512d ut
        = _mm512_add_pd(_mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(dvx, ny),
                                                    _mm512_mul_pd(dvy, nx)),
                                      _mm512_mul_pd(aw, _mm512_loadu_pd(e.li))),
                        _mm512_mul_pd(bw, _mm512_loadu_pd(e.lj)));
      const __m512d rn0 = _mm512_loadu_pd(e.r_n);
      const __m512d rt0 = _mm512_loadu_pd(e.r_t);
      const __m512d coh = _mm512_loadu_pd(e.cohesion);
      __m512d       rn1 = _mm512_sub_pd(
        _mm512_max_pd(
          _mm512_add_pd(
            _mm512_sub_pd(rn0, _mm512_mul_pd(un, _mm512_loadu_pd(e.inv_wnn))),
            _mm512_loadu_pd(e.shifted)),
          zero),
        coh);
      const __m512d s = _mm512_mul_pd(
        _mm512_loadu_pd(e.mu),
        _mm512_max_pd(_mm512_add_pd(rn1, _mm512_mul_pd(vcone, coh)), zero));
      const __m512d ns  = _mm512_sub_pd(zero, s);
      __m512d       rt1 = _mm512_min_pd(
        _mm512_max_pd(
          _mm512_sub_pd(rt0, _mm512_mul_pd(ut, _mm512_loadu_pd(e.inv_wtt))),
          ns),
        s);
      if (relax)
      {
        rn1 = _mm512_add_pd(rn0, _mm512_mul_pd(vom, _mm512_sub_pd(rn1, rn0)));
        rt1 = _mm512_add_pd(rt0, _mm512_mul_pd(vom, _mm512_sub_pd(rt1, rt0)));
      }
      const __m512d dn = _mm512_sub_pd(rn1, rn0);
      const __m512d dt = _mm512_sub_pd(rt1, rt0);
      _mm512_storeu_pd(e.r_n, rn1);
      _mm512_storeu_pd(e.r_t, rt1);
      const __m512d px
        = _mm512_add_pd(_mm512_mul_pd(dn, nx), _mm512_mul_pd(dt, ny));
      const __m512d py
        = _mm512_sub_pd(_mm512_mul_pd(dn, ny), _mm512_mul_pd(dt, nx));
      store_bodies<stride, scale>(
        base,
        e.at_j,
        _mm512_add_pd(bvx, _mm512_mul_pd(bm, px)),
        _mm512_add_pd(bvy, _mm512_mul_pd(bm, py)),
        _mm512_add_pd(bw, _mm512_mul_pd(_mm512_loadu_pd(e.sj), dt)),
        bm);
      store_bodies<stride, scale>(
        base,
        e.at_i,
        _mm512_sub_pd(avx, _mm512_mul_pd(am, px)),
        _mm512_sub_pd(avy, _mm512_mul_pd(am, py)),
        _mm512_add_pd(aw, _mm512_mul_pd(_mm512_loadu_pd(e.si), dt)),
        am);
      if (check)
      {
        // dV = W (r - r'), rbar = (r + r') / 2, active lanes rbar != 0
        // (idle lanes have rbar = 0 and add nothing).
        const __m512d  half = _mm512_set1_pd(0.5);
        const __m512d  wn   = _mm512_loadu_pd(e.wnn);
        const __m512d  wt   = _mm512_loadu_pd(e.wtt);
        const __m512d  dvn  = _mm512_mul_pd(wn, dn);
        const __m512d  dvt  = _mm512_mul_pd(wt, dt);
        const __m512d  bn   = _mm512_mul_pd(half, _mm512_add_pd(rn1, rn0));
        const __m512d  bt   = _mm512_mul_pd(half, _mm512_add_pd(rt1, rt0));
        const __mmask8 act  = _mm512_cmp_pd_mask(bn, zero, _CMP_NEQ_UQ)
                             | _mm512_cmp_pd_mask(bt, zero, _CMP_NEQ_UQ);
        const __m512d active
          = _mm512_mask_blend_pd(act, zero, _mm512_set1_pd(1.));
        const __m512d d2
          = _mm512_mul_pd(active,
                          _mm512_add_pd(_mm512_mul_pd(dvn, dvn),
                                        _mm512_mul_pd(dvt, dvt)));
        const __m512d bn2 = _mm512_mul_pd(bn, bn), bt2 = _mm512_mul_pd(bt, bt);
        q.n_active = _mm512_add_pd(q.n_active, active);
        q.dv2      = _mm512_add_pd(q.dv2, d2);
        q.dv2rr
          = _mm512_add_pd(q.dv2rr, _mm512_mul_pd(d2, _mm512_add_pd(bn2, bt2)));
        q.wr2 = _mm512_add_pd(
          q.wr2,
          _mm512_add_pd(_mm512_mul_pd(_mm512_mul_pd(wn, wn), bn2),
                        _mm512_mul_pd(_mm512_mul_pd(wt, wt), bt2)));
        q.wrr = _mm512_add_pd(q.wrr,
                              _mm512_add_pd(_mm512_mul_pd(wn, bn2),
                                            _mm512_mul_pd(wt, bt2)));
        q.dvr = _mm512_add_pd(q.dvr,
                              _mm512_add_pd(_mm512_mul_pd(bn, dvn),
                                            _mm512_mul_pd(bt, dvt)));
      }
    }
  } // namespace

  template <bool check, bool relax>
  void sweep_blocks_simd(PackedBlock   *blocks,
                         const unsigned first,
                         const unsigned end,
                         BodySlot      *body,
                         const double   omega,
                         const bool     shifted_cone,
                         QuadSums      &sums)
  {
    static_assert(sizeof(BodySlot) == 4 * sizeof(double));
    static_assert(sizeof(PackedBlock) == 64 * 16);
    double *const base  = &body[0].vx;
    const __m512d vcone = _mm512_set1_pd(shifted_cone ? 1. : 0.);
    const __m512d vom   = _mm512_set1_pd(omega);
    const __m512d zero  = _mm512_setzero_pd();
    QuadLanes     q{zero, zero, zero, zero, zero, zero};
    for (PackedBlock *P = blocks + first; P != blocks + end; ++P)
      update_eight<check, relax, 1, 1>(base,
                                       {P->at_i,
                                        P->at_j,
                                        P->nx,
                                        P->ny,
                                        P->li,
                                        P->lj,
                                        P->si,
                                        P->sj,
                                        P->inv_wnn,
                                        P->inv_wtt,
                                        P->shifted,
                                        P->cohesion,
                                        P->mu,
                                        P->wnn,
                                        P->wtt,
                                        P->r_n,
                                        P->r_t},
                                       vcone,
                                       vom,
                                       q);
    if (check)
      q.reduce_into(sums);
  }

  template <bool check, bool relax>
  void sweep_range_simd(ContactSet    &c,
                        BodySlot      *body,
                        const unsigned begin,
                        const unsigned end,
                        const double   omega,
                        QuadSums      &sums)
  {
    double *const base  = &body[0].vx;
    const __m512d vcone = _mm512_set1_pd(c.shifted_cone ? 1. : 0.);
    const __m512d vom   = _mm512_set1_pd(omega);
    const __m512d zero  = _mm512_setzero_pd();
    QuadLanes     q{zero, zero, zero, zero, zero, zero};
    // The arrays through restrict pointers: the stores to the body slots
    // cannot then alias the vectors' data pointers, which the compiler
    // would otherwise reload at every iteration.
    const std::uint32_t *__restrict ij = c.ij.data();
    const double *__restrict nx        = c.nx.data();
    const double *__restrict ny        = c.ny.data();
    const double *__restrict li        = c.li.data();
    const double *__restrict lj        = c.lj.data();
    const double *__restrict si        = c.si.data();
    const double *__restrict sj        = c.sj.data();
    const double *__restrict inv_wnn   = c.inv_wnn.data();
    const double *__restrict inv_wtt   = c.inv_wtt.data();
    const double *__restrict shifted   = c.shifted.data();
    const double *__restrict cohesion  = c.cohesion.data();
    const double *__restrict mu        = c.mu.data();
    const double *__restrict wnn       = c.wnn.data();
    const double *__restrict wtt       = c.wtt.data();
    double *__restrict r_n             = c.r_n.data();
    double *__restrict r_t             = c.r_t.data();
    for (unsigned k = begin; k + 8 <= end; k += 8)
      update_eight<check, relax, 2, 4>(base,
                                       {ij + 2 * k,
                                        ij + 2 * k + 1,
                                        nx + k,
                                        ny + k,
                                        li + k,
                                        lj + k,
                                        si + k,
                                        sj + k,
                                        inv_wnn + k,
                                        inv_wtt + k,
                                        shifted + k,
                                        cohesion + k,
                                        mu + k,
                                        wnn + k,
                                        wtt + k,
                                        r_n + k,
                                        r_t + k},
                                       vcone,
                                       vom,
                                       q);
    if (check)
      q.reduce_into(sums);
  }
#else
  template <bool check, bool relax>
  void sweep_blocks_simd(PackedBlock *,
                         unsigned,
                         unsigned,
                         BodySlot *,
                         double,
                         bool,
                         QuadSums &)
  {
  }
  template <bool check, bool relax>
  void sweep_range_simd(ContactSet &,
                        BodySlot *,
                        unsigned,
                        unsigned,
                        double,
                        QuadSums &)
  {
  }
#endif

  // Both kernels (AVX-512 and the empty fallbacks) are instantiated here.
#define SLUMP_DEM_INSTANTIATE(check, relax)                                   \
  template void sweep_blocks_simd<check, relax>(                              \
    PackedBlock *, unsigned, unsigned, BodySlot *, double, bool, QuadSums &); \
  template void sweep_range_simd<check, relax>(                               \
    ContactSet &, BodySlot *, unsigned, unsigned, double, QuadSums &);
  SLUMP_DEM_INSTANTIATE(false, false)
  SLUMP_DEM_INSTANTIATE(false, true)
  SLUMP_DEM_INSTANTIATE(true, false)
  SLUMP_DEM_INSTANTIATE(true, true)
#undef SLUMP_DEM_INSTANTIATE
#if defined(SLUMP_DEM_HAVE_AVX512_KERNEL)
#pragma GCC pop_options
#endif

} // namespace slump::dem
