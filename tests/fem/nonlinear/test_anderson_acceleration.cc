// Anderson acceleration (anderson_acceleration.h) on linear fixed-point
// maps G(x) = M x + b, where its theory is exact (Walker & Ni 2011, SIAM
// J. Numer. Anal. 49, Sec. 4): with a depth m >= n on R^n, the iterates
// are those of GMRES on (I - M) x = b, so the fixed point is reached, to
// rounding, within n + 1 corrections; the plain iteration contracts only
// by the spectral radius of M a step.

#include <deal.II/lac/vector.h>

#include <slump/fem/anderson_acceleration.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using dealii::Vector;
  constexpr unsigned int n = 6;

  // A nonsymmetric M with eigenvalues in [0.5, 0.98] (a slow Picard map,
  // as in a yielded region of a plastic law) and b, the fixed point x* of
  // G solving (I - M) x* = b.
  struct LinearMap
  {
    double         M[n][n] = {};
    Vector<double> b       = Vector<double>(n);
    LinearMap()
    {
      for (unsigned int i = 0; i < n; ++i)
      {
        M[i][i] = 0.5 + 0.48 * i / (n - 1.);
        if (i + 1 < n)
          M[i][i + 1] = 0.3;
        b(i) = 1. + i;
      }
    }
    Vector<double> correction(const Vector<double> &x) const
    {
      // f = G(x) - x
      Vector<double> f(n);
      for (unsigned int i = 0; i < n; ++i)
      {
        double g = b(i);
        for (unsigned int j = 0; j < n; ++j)
          g += M[i][j] * x(j);
        f(i) = g - x(i);
      }
      return f;
    }
  };

  unsigned int iterations_to(const unsigned int depth, const double tol)
  {
    const LinearMap                                  map;
    slump::fem::AndersonAcceleration<Vector<double>> aa(depth);
    Vector<double>                                   x(n);
    for (unsigned int k = 0; k < 5000; ++k)
    {
      const Vector<double> f = map.correction(x);
      if (f.l2_norm() <= tol)
        return k;
      aa.next(x, f);
    }
    return 5000;
  }
} // namespace

TEST(AndersonAcceleration, DepthZeroIsThePlainIteration)
{
  // Spectral radius 0.98: |f_k| ~ 0.98^k (times the Jordan-like factor of
  // the coupling), hundreds of iterations to 1e-10.
  EXPECT_GT(iterations_to(0, 1e-10), 500u);
}

TEST(AndersonAcceleration, FullDepthReachesTheFixedPointInNPlusOneSteps)
{
  // GMRES on R^6 terminates in at most 6 steps; one more evaluation
  // checks it.
  EXPECT_LE(iterations_to(n, 1e-9), n + 2);
}

TEST(AndersonAcceleration, ShallowDepthStillAccelerates)
{
  // Depth 3 < n: no finite termination (not GMRES-exact), but the mixing
  // still removes the slowest modes: fewer than half the plain iteration's
  // count (Walker & Ni: AA(m) is at least as fast as the fixed-point
  // iteration asymptotically on a contractive linear map).
  EXPECT_LT(2 * iterations_to(3, 1e-10), iterations_to(0, 1e-10));
}

TEST(AndersonAcceleration, ResetForgetsTheHistory)
{
  const LinearMap                                  map;
  slump::fem::AndersonAcceleration<Vector<double>> aa(n), plain(0);
  Vector<double>                                   x(n), y(n);
  aa.next(x, map.correction(x));
  aa.next(x, map.correction(x));
  aa.reset();
  // Right after a reset the step is the plain one.
  y                      = x;
  const Vector<double> f = map.correction(x);
  EXPECT_EQ(aa.next(x, f), 0u);
  plain.next(y, f);
  for (unsigned int i = 0; i < n; ++i)
    EXPECT_EQ(x(i), y(i));
}
