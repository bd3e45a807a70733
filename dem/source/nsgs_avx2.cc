// The AVX2 NSGS kernel: the sweep of nsgs_sweep.h four lanes at a time
// (the two halves of a packed block). This file alone is compiled with
// -mavx2 (CMakeLists.txt), and its functions run only when the processor
// has AVX2 (nsgs_kernels.cc); everything it defines is private to it but
// avx2_sweep.

#include <slump/dem/nsgs_sweep.h>

#include <immintrin.h>

#include <cstdint>

namespace slump::dem
{
  namespace
  {
    struct Lanes
    {
      using Value                     = __m256d;
      static constexpr unsigned width = 4;
      static __m256d            broadcast(const double x)
      {
        return _mm256_set1_pd(x);
      }
      static __m256d max(const __m256d a, const __m256d b)
      {
        return _mm256_max_pd(a, b);
      }
      static __m256d min(const __m256d a, const __m256d b)
      {
        return _mm256_min_pd(a, b);
      }
      static __m256d load(const double *p)
      {
        return _mm256_load_pd(p);
      }
      static void store(double *p, const __m256d v)
      {
        _mm256_store_pd(p, v);
      }
      static void store_unaligned(double *p, const __m256d v)
      {
        _mm256_storeu_pd(p, v);
      }
      static __m256d active(const __m256d a, const __m256d b)
      {
        const __m256d zero = _mm256_setzero_pd();
        return _mm256_and_pd(_mm256_or_pd(_mm256_cmp_pd(a, zero, _CMP_NEQ_UQ),
                                          _mm256_cmp_pd(b, zero, _CMP_NEQ_UQ)),
                             _mm256_set1_pd(1.));
      }

      // The bodies of four contacts as four vectors (vx, vy, w, inv_mass)
      // of one lane per contact: each 32-byte slot r_l is read as its two
      // 16-byte halves, the halves of slots 0 and 2 (1 and 3) into the two
      // 128-bit lanes of one register, and one in-lane unpack per field
      // puts body l in lane l:
      //   p = [r0.vx r0.vy | r2.vx r2.vy], q = [r1.vx r1.vy | r3.vx r3.vy]
      //   vx = unpacklo(p, q), vy = unpackhi(p, q); w, inv_mass likewise.
      static sweep::Bodies<Lanes> load_bodies(const double        *base,
                                              const std::uint32_t *at)
      {
        const auto pair = [&](const unsigned a, const unsigned half)
        {
          return _mm256_insertf128_pd(_mm256_castpd128_pd256(
                                        _mm_load_pd(base + at[a] + half)),
                                      _mm_load_pd(base + at[a + 2] + half),
                                      1);
        };
        const __m256d p = pair(0, 0), q = pair(1, 0);
        const __m256d r = pair(0, 2), s = pair(1, 2);
        return {_mm256_unpacklo_pd(p, q),
                _mm256_unpackhi_pd(p, q),
                _mm256_unpacklo_pd(r, s),
                _mm256_unpackhi_pd(r, s)};
      }

      // The inverse of load_bodies: (vx, vy, w) of lane l to its slot (the
      // inverse mass, unchanged, is written back with them).
      static void store_bodies(double                     *base,
                               const std::uint32_t        *at,
                               const sweep::Bodies<Lanes> &b)
      {
        const __m256d p = _mm256_unpacklo_pd(b.vx, b.vy);
        const __m256d q = _mm256_unpackhi_pd(b.vx, b.vy);
        const __m256d r = _mm256_unpacklo_pd(b.w, b.inv_mass);
        const __m256d s = _mm256_unpackhi_pd(b.w, b.inv_mass);
        _mm256_store_pd(base + at[0], _mm256_permute2f128_pd(p, r, 0x20));
        _mm256_store_pd(base + at[1], _mm256_permute2f128_pd(q, s, 0x20));
        _mm256_store_pd(base + at[2], _mm256_permute2f128_pd(p, r, 0x31));
        _mm256_store_pd(base + at[3], _mm256_permute2f128_pd(q, s, 0x31));
      }
    };
  } // namespace

  SweepFunction avx2_sweep(const bool check, const bool relax)
  {
    return sweep::select<Lanes>(check, relax);
  }
} // namespace slump::dem
