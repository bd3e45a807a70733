// The scalar NSGS kernel: the sweep of nsgs_sweep.h one lane at a time.
// Portable (any processor), the reference of the vector kernels; compiled
// without contraction into fused multiply-adds like them (CMakeLists.txt).

#include <slump/dem/nsgs_sweep.h>

#include <cstdint>

namespace slump::dem
{
  namespace
  {
    struct Lanes : ScalarLanes
    {
      static constexpr unsigned width = 1;
      static double             load(const double *p)
      {
        return *p;
      }
      static void store(double *p, const double v)
      {
        *p = v;
      }
      static void store_unaligned(double *p, const double v)
      {
        *p = v;
      }
      static double active(const double a, const double b)
      {
        return (a != 0.) | (b != 0.) ? 1. : 0.;
      }
      static sweep::Bodies<Lanes> load_bodies(const double        *base,
                                              const std::uint32_t *at)
      {
        const double *s = base + *at;
        return {s[0], s[1], s[2], s[3]};
      }
      static void store_bodies(double                     *base,
                               const std::uint32_t        *at,
                               const sweep::Bodies<Lanes> &b)
      {
        double *s = base + *at;
        s[0]      = b.vx;
        s[1]      = b.vy;
        s[2]      = b.w;
      }
    };
  } // namespace

  SweepFunction scalar_sweep(const bool check, const bool relax)
  {
    return sweep::select<Lanes>(check, relax);
  }
} // namespace slump::dem
