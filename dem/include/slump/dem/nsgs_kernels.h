#pragma once

// The NSGS kernels and their choice at run time.
//
// A kernel sweeps the packed blocks of one colour (contact_set.h): the
// scalar kernel one lane at a time (portable, the reference), the AVX2
// kernel four lanes at a time (two 256-bit halves of a block), the AVX-512
// kernel eight. All three instantiate one template (nsgs_sweep.h) around
// the one local solve of contact_law.h, and only the loads and stores of
// the bodies differ (a transpose in registers for the vector kernels). The
// vector kernels are compiled in translation units of their own with
// -mavx2 or -mavx512f (never -march=native), every kernel without
// contraction into fused multiply-adds, and the Quad sums are accumulated
// per lane and reduced in one fixed order, so the three kernels give the
// same impulses, velocities and residuals bit for bit: the kernel changes
// the speed of a run, never its result.
//
// The choice: Solver/Kernel (auto, avx512, avx2, scalar); auto takes the
// fastest kernel this build has and this processor runs (AVX-512, then
// AVX2, then scalar), unless the environment variable SLUMP_DEM_KERNEL
// names another (for the test suite; the kernel used is printed in the
// run's log and written to summary.json).

#include <slump/dem/contact_set.h>

#include <string>
#include <vector>

namespace slump::dem
{
  enum class Kernel
  {
    automatic,
    avx512,
    avx2,
    scalar
  };

  /// "auto", "avx512", "avx2", "scalar".
  std::string kernel_name(Kernel kernel);

  /// The inverse of kernel_name; throws std::invalid_argument naming
  /// Solver/Kernel for another string.
  Kernel kernel_from_name(const std::string &name);

  /// True when this build has the kernel and this processor can run it
  /// (automatic and scalar: always).
  bool kernel_available(Kernel kernel);

  /// The kernels available here, fastest first (scalar last).
  std::vector<Kernel> available_kernels();

  /// The kernels this build has (whether or not this processor runs them).
  std::vector<Kernel> built_kernels();

  /// The kernel a run with Solver/Kernel = requested uses: requested itself,
  /// or for automatic SLUMP_DEM_KERNEL if set, else the fastest available.
  /// Throws std::invalid_argument naming Solver/Kernel (or the environment
  /// variable) when that kernel is not available here.
  Kernel resolve_kernel(Kernel requested);

  /// Sums of the Quad criterion over a check sweep (nsgs.h), one set per
  /// block of the sweep.
  struct QuadSums
  {
    double n_active = 0., dv2 = 0., dv2rr = 0., wr2 = 0., wrr = 0., dvr = 0.;
  };

  /// Sweep the packed blocks [first, end) of one colour, the body slots at
  /// slots, with relaxation omega; in a check sweep add the Quad sums of
  /// the sweep to sums.
  using SweepFunction = void (*)(PackedBlock *first,
                                 PackedBlock *end,
                                 BodySlot    *slots,
                                 double       omega,
                                 bool         shifted_cone,
                                 QuadSums    &sums);

  /// The sweep of a resolved kernel (not automatic), for a check sweep or
  /// not, with relaxation (omega != 1) or not.
  SweepFunction sweep_function(Kernel kernel, bool check, bool relax);

  // The kernels' own entries (one translation unit each; the AVX ones
  // exist only where the build has them, see kernel_available).
  SweepFunction scalar_sweep(bool check, bool relax);
  SweepFunction avx2_sweep(bool check, bool relax);
  SweepFunction avx512_sweep(bool check, bool relax);
} // namespace slump::dem
