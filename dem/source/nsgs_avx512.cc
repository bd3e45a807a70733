// The AVX-512 NSGS kernel: the sweep of nsgs_sweep.h eight lanes at a time
// (one packed block). This file alone is compiled with -mavx512f
// (CMakeLists.txt), and its functions run only when the processor has
// AVX-512 (nsgs_kernels.cc); everything it defines is private to it but
// avx512_sweep.

#include <slump/dem/nsgs_sweep.h>

#include <immintrin.h>

#include <cstdint>

namespace slump::dem
{
  namespace
  {
    struct Lanes
    {
      using Value                     = __m512d;
      static constexpr unsigned width = 8;
      static __m512d            broadcast(const double x)
      {
        return _mm512_set1_pd(x);
      }
      static __m512d max(const __m512d a, const __m512d b)
      {
        return _mm512_max_pd(a, b);
      }
      static __m512d min(const __m512d a, const __m512d b)
      {
        return _mm512_min_pd(a, b);
      }
      static __m512d load(const double *p)
      {
        return _mm512_load_pd(p);
      }
      static void store(double *p, const __m512d v)
      {
        _mm512_store_pd(p, v);
      }
      static void store_unaligned(double *p, const __m512d v)
      {
        _mm512_storeu_pd(p, v);
      }
      static __m512d active(const __m512d a, const __m512d b)
      {
        const __m512d  zero = _mm512_setzero_pd();
        const __mmask8 on   = _mm512_cmp_pd_mask(a, zero, _CMP_NEQ_UQ)
                            | _mm512_cmp_pd_mask(b, zero, _CMP_NEQ_UQ);
        return _mm512_mask_blend_pd(on, zero, _mm512_set1_pd(1.));
      }

      // The bodies of eight contacts as four vectors (vx, vy, w, inv_mass)
      // of one lane per contact: one aligned 256-bit load per slot and a
      // transpose in registers (no gathers). Element l of the 8x4 block
      // [r_l] goes through t_a = [r_a | r_a+4], u0 = unpacklo(t0, t1),
      // u2 = unpacklo(t2, t3) (vx and w), u1, u3 = unpackhi (vy and
      // inv_mass), then one two-source permutation per field puts body l
      // in lane l.
      static sweep::Bodies<Lanes> load_bodies(const double        *base,
                                              const std::uint32_t *at)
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
        return {_mm512_permutex2var_pd(u0, first, u2),
                _mm512_permutex2var_pd(u1, first, u3),
                _mm512_permutex2var_pd(u0, second, u2),
                _mm512_permutex2var_pd(u1, second, u3)};
      }

      // The inverse of load_bodies: (vx, vy, w) of lane l to its slot with
      // one aligned 256-bit store (the inverse mass, unchanged, is written
      // back with them).
      static void store_bodies(double                     *base,
                               const std::uint32_t        *at,
                               const sweep::Bodies<Lanes> &b)
      {
        const __m512i first  = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
        const __m512i second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
        // a0 = [vx0 vx1 w0 w1 | vx4 vx5 w4 w5], a2 = the same for 2, 3, 6,
        // 7; b0, b2: vy and inv_mass in the same places.
        const __m512d a0 = _mm512_permutex2var_pd(b.vx, first, b.w);
        const __m512d a2 = _mm512_permutex2var_pd(b.vx, second, b.w);
        const __m512d b0 = _mm512_permutex2var_pd(b.vy, first, b.inv_mass);
        const __m512d b2 = _mm512_permutex2var_pd(b.vy, second, b.inv_mass);
        // Rows: t0 = [r0 | r4], t1 = [r1 | r5], t2 = [r2 | r6], t3.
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
    };
  } // namespace

  SweepFunction avx512_sweep(const bool check, const bool relax)
  {
    return sweep::select<Lanes>(check, relax);
  }
} // namespace slump::dem
