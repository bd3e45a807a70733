// The rupture-line measure (Fig. 4 of the paper) on prescribed velocity
// fields with a known edge: the grains beyond the line x = a + s y move at
// speed 1, those on the axis side rest, sampled on the cell-centred lattice
// of the column measurements (R0 = 2, H0 = 1).

#include <slump/fem/rupture_line.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using slump::fem::fit_rupture_line;
  using slump::fem::RuptureLine;

  constexpr double pi = 3.14159265358979323846;

  // The line fitted to the lattice nx x ny of [0, 2] x [0, 1] where the
  // speed field is 1 beyond x = a + s y and 0 on the axis side.
  RuptureLine measured_edge(const unsigned int nx,
                            const unsigned int ny,
                            const double       a,
                            const double       s)
  {
    const double        dx = 2. / nx, dy = 1. / ny;
    std::vector<double> heights(ny);
    for (unsigned int j = 0; j < ny; ++j)
      heights[j] = (j + 0.5) * dy;
    auto speed = [&](const unsigned int k)
    {
      const double x = (k % nx + 0.5) * dx, y = heights[k / nx];
      return x > a + s * y ? 1. : 0.;
    };
    return fit_rupture_line(
      heights, nx, dx, [&](const unsigned int k) { return speed(k) >= 1e-2; });
  }
} // namespace

// Each row's boundary is found to within half a lattice spacing delta =
// dx/2, so the least-squares slope is within 3 delta / H0 of the exact one
// (the bound sum |y - ybar| / sum (y - ybar)^2 = 3 / H0 of a uniform row
// distribution over H0) and the angle within 3 delta / (H0 (1 + s^2)) rad;
// the bound falls with the lattice spacing, and the fit must follow it.
TEST(RuptureLine, RecoversAKnownEdgeToTheLatticeResolution)
{
  const double alpha = 55.4 * pi / 180., s = -1. / std::tan(alpha), a = 1.2;
  for (const unsigned int nx : {80u, 320u})
  {
    const unsigned int ny    = nx / 2;
    const double       delta = 0.5 * 2. / nx;
    const auto         line  = measured_edge(nx, ny, a, s);
    ASSERT_TRUE(line.measurable);
    EXPECT_EQ(line.rows, ny); // the line crosses every row inside the column
    const double angle_bound = 3. * delta / (1. + s * s) * 180. / pi;
    EXPECT_NEAR(line.angle_deg, 55.4, angle_bound) << nx << " points a row";
    EXPECT_NEAR(line.slope, s, 3. * delta);
    EXPECT_NEAR(line.intercept, a, delta + 0.5 * 3. * delta);
  }
}

// Rows where the boundary lies on the axis or beyond the column do not
// count: a shallow edge leaving the column through the axis at y = 0.6
// is fitted from the rows below, at its own angle.
TEST(RuptureLine, UsesOnlyRowsWithABoundaryInsideTheColumn)
{
  const double alpha = 30. * pi / 180., s = -1. / std::tan(alpha), a = 1.04;
  const auto   line = measured_edge(80, 40, a, s);
  ASSERT_TRUE(line.measurable);
  EXPECT_LT(line.rows, 40u);
  EXPECT_GT(line.rows, 3u);
  EXPECT_NEAR(line.angle_deg, 30., 3. * 0.0125 / (1. + s * s) * 180. / pi);
}

// No line: a column at rest, a column all in motion, and an edge that
// rises away from the axis (not a failure surface behind a free face).
TEST(RuptureLine, NotMeasurableWithoutARisingEdge)
{
  EXPECT_FALSE(measured_edge(80, 40, 5., 0.).measurable);   // at rest
  EXPECT_FALSE(measured_edge(80, 40, -1., 0.).measurable);  // all moving
  EXPECT_FALSE(measured_edge(80, 40, 0.5, 0.8).measurable); // rising away
}
