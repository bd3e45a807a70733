// Unit tests of the stability theory of a vertical cohesive column
// (the paper's Eqs. 3-5 and their exact limits).

#include <slump/common/column_stability.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
  constexpr double deg = 3.14159265358979323846 / 180.;
}

// Table values are given to 4 significant digits: tolerance 5e-4.
TEST(ColumnStability, CriticalHeightEq3)
{
  EXPECT_NEAR(slump::critical_height(1., 0.), 4.000, 5e-4);
  EXPECT_NEAR(slump::critical_height(1., 0.3), 5.376, 5e-4);
  EXPECT_NEAR(slump::critical_height(1., 0.38), 5.799, 5e-4);
  EXPECT_NEAR(slump::critical_height(1., 0.5), 6.472, 5e-4);
  // Linear in l_c.
  EXPECT_NEAR(slump::critical_height(0.1, 0.38), 0.5799, 5e-5);
}

TEST(ColumnStability, RuptureAngleEq5)
{
  EXPECT_NEAR(slump::rupture_angle(0.3) / deg, 53.35, 5e-3);
  EXPECT_NEAR(slump::rupture_angle(0.38) / deg, 55.40, 5e-3);
  EXPECT_NEAR(slump::rupture_angle(0.5) / deg, 58.28, 5e-3);
}

// The wedge height H_0(alpha) has its minimum, H_c, at Eq. 5's angle.
TEST(ColumnStability, WedgeMinimumIsCriticalHeight)
{
  for (const double mu : {0., 0.3, 0.38, 0.5, 0.8})
  {
    const double alpha_star = slump::rupture_angle(mu);
    const double hc         = slump::critical_height(1., mu);
    EXPECT_NEAR(slump::wedge_height(1., mu, alpha_star), hc, 1e-12);
    for (double a = std::atan(mu) + 0.01; a < 0.5 * M_PI - 0.01; a += 0.01)
      EXPECT_GE(slump::wedge_height(1., mu, a), hc - 1e-12);
  }
  EXPECT_THROW(slump::wedge_height(1., 0.38, 0.2), std::invalid_argument);
}

TEST(ColumnStability, InvariantLaw)
{
  EXPECT_NEAR(slump::critical_height_invariant_law(1., 0.38), 6.452, 5e-4);
  EXPECT_NEAR(slump::critical_height_invariant_law(1., 0.5), 8.000, 5e-4);
  const auto m = slump::MohrCoulombMaterial::from_invariant_law(1., 0.5);
  EXPECT_NEAR(m.friction_angle, std::asin(0.5), 1e-15);
  EXPECT_NEAR(m.wedge_height(m.rupture_angle()), 8., 1e-12);
  EXPECT_THROW(slump::MohrCoulombMaterial::from_invariant_law(1., 1.2),
               std::invalid_argument);
}

// A wide column fails exactly above Eq. 3's H_c, on Eq. 5's plane.
TEST(ColumnStability, WideColumnFollowsEq3)
{
  const auto   m  = slump::MohrCoulombMaterial::from_plane_law(0.1, 0.38);
  const double hc = slump::critical_height(0.1, 0.38);
  EXPECT_TRUE(slump::analyse_column(m, 0.99 * hc, 2.).stable);
  const auto fail = slump::analyse_column(m, 1.01 * hc, 2.);
  EXPECT_FALSE(fail.stable);
  EXPECT_FALSE(fail.truncated);
  EXPECT_NEAR(slump::critical_height_of_finite_column(m, 2.), hc, 1e-8 * hc);
  // At the threshold the most dangerous plane is Eq. 5's.
  const auto at = slump::analyse_column(m, hc, 2.);
  EXPECT_NEAR(at.critical_angle, slump::rupture_angle(0.38), 1e-6);
  EXPECT_NEAR(at.safety_factor, 1., 1e-9);
}

// A column narrower than its critical wedge (R0 < H_c / tan alpha*) cannot
// hold Eq. 3's wedge: its dangerous plane leaves through the opposite face
// and carries the whole width of the column above it, so it is weaker. For
// a slender column the block above the plane weighs rho g W H0 on a plane
// of length W / cos(alpha), and the limit is
//   H0 = c cos(phi) / (cos(alpha) sin(alpha - phi)) >= H_c / 2,
// reached at Eq. 5's angle: the threshold falls from H_c to H_c / 2 as the
// width goes to zero.
TEST(ColumnStability, NarrowColumnIsTruncated)
{
  const auto   m        = slump::MohrCoulombMaterial::from_plane_law(0.1, 0.38);
  const double hc       = slump::critical_height(0.1, 0.38);
  const double wedge    = hc / std::tan(slump::rupture_angle(0.38));
  double       previous = hc;
  for (const double f : {0.9, 0.6, 0.3, 0.1})
  {
    const double h = slump::critical_height_of_finite_column(m, f * wedge);
    EXPECT_LT(h, previous * (1. - 1e-9)) << "width " << f * wedge;
    EXPECT_GT(h, 0.5 * hc);
    EXPECT_TRUE(slump::analyse_column(m, 0.999 * h, f * wedge).stable);
    const auto fail = slump::analyse_column(m, 1.001 * h, f * wedge);
    EXPECT_FALSE(fail.stable);
    EXPECT_TRUE(fail.truncated);
    previous = h;
  }
  // Eq. 3 holds from full_wedge_width() on, which is wider than the
  // critical wedge itself.
  const double full = slump::full_wedge_width(m);
  EXPECT_GT(full, wedge);
  EXPECT_NEAR(slump::critical_height_of_finite_column(m, full), hc, 1e-6 * hc);
  EXPECT_LT(slump::critical_height_of_finite_column(m, 0.99 * full),
            hc * (1. - 1e-6));
  // Slender limit: H_c / 2 (the trapezoid's triangle is O(W / H0) of it).
  const double slender = slump::critical_height_of_finite_column(m, 1e-4);
  EXPECT_NEAR(slender, 0.5 * hc, 1e-3 * hc);
  EXPECT_NEAR(slump::analyse_column(m, slender, 1e-4).critical_angle,
              slump::rupture_angle(0.38),
              1e-2);
  // Cohesionless: fails at any height.
  EXPECT_FALSE(slump::analyse_column(
                 slump::MohrCoulombMaterial::from_plane_law(0., 0.38), 0.01, 1.)
                 .stable);
}

// A half column (a symmetry plane at the half width, a smooth wall) keeps
// only the wedges that leave through the top within the half width: Eq. 3
// while the critical wedge fits, above it for narrower columns, where the
// plane through the far top corner is the most dangerous that fits; no
// plane fits below a half width of 2 c / (rho g).
TEST(ColumnStability, HalfColumn)
{
  const auto   m     = slump::MohrCoulombMaterial::from_plane_law(0.1, 0.38);
  const double hc    = slump::critical_height(0.1, 0.38);
  const double wedge = hc / std::tan(slump::rupture_angle(0.38));
  EXPECT_NEAR(slump::critical_height_of_half_column(m, wedge), hc, 1e-12);
  EXPECT_NEAR(slump::critical_height_of_half_column(m, 3.), hc, 1e-12);
  double previous = hc;
  for (const double f : {0.9, 0.7, 0.6})
  {
    const double w = f * wedge, h = slump::critical_height_of_half_column(m, w);
    EXPECT_GT(h, previous);
    // The balancing plane passes through the far top corner.
    const double alpha = std::atan(h / w);
    EXPECT_NEAR(m.wedge_height(alpha), h, 1e-10 * h);
    previous = h;
  }
  EXPECT_TRUE(std::isinf(slump::critical_height_of_half_column(
    m, 2. * m.cohesion_length * std::cos(m.friction_angle))));
  EXPECT_TRUE(std::isinf(slump::critical_height_of_half_column(m, 0.2)));
}

TEST(ColumnStability, BadArguments)
{
  EXPECT_THROW(slump::cohesive_length(-1., 1., 1.), std::invalid_argument);
  EXPECT_THROW(slump::cohesive_length(1., 0., 1.), std::invalid_argument);
  EXPECT_THROW(slump::critical_height(1., -0.1), std::invalid_argument);
  EXPECT_THROW(slump::critical_height(-1., 0.3), std::invalid_argument);
  EXPECT_THROW(slump::rupture_angle(-0.3), std::invalid_argument);
  EXPECT_NEAR(slump::cohesive_length(2., 4., 0.5), 1., 1e-15);
}
