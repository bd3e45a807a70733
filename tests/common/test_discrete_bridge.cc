// Unit tests of the discrete-continuum bridge (the paper's Eqs. 15-22).

#include <slump/common/discrete_bridge.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

// Eq. 17: k = 0.45 gives n = 9.38 (mu_s 0.3) and 11.30 (mu_s 0.5);
// values to 3-4 significant digits, tolerance half a unit of the last one.
TEST(DiscreteBridge, LengthScaleFromSlope)
{
  EXPECT_NEAR(slump::cohesion_length_scale_from_slope(0.45, 0.3), 9.38, 5e-3);
  EXPECT_NEAR(slump::cohesion_length_scale_from_slope(0.45, 0.5), 11.30, 5e-3);
  // Consistency: Eq. 17 with this n gives back the slope.
  const double n = slump::cohesion_length_scale_from_slope(0.45, 0.3);
  EXPECT_NEAR(slump::critical_height_over_diameter(1., n, 0.3), 0.45, 1e-12);
}

// Eq. 21 with n = 9: l_c/d = 0.0873 Bond (paper: 0.087 +- 0.005).
TEST(DiscreteBridge, CalibrationEq21)
{
  EXPECT_NEAR(slump::cohesive_length_per_bond(9.), 0.0873, 5e-5);
  EXPECT_NEAR(slump::cohesive_length_over_diameter(100., 9.), 8.727, 5e-4);
}

// Eq. 19-20 with phi = 0.82, Z_c = 1.3: H_c/d = 0.430 Bond (mu 0.3), 0.862
// (mu 0.5); l_c/d = 0.080 Bond (mu 0.3).
TEST(DiscreteBridge, RumpfRicheffeu)
{
  EXPECT_NEAR(slump::rumpf_critical_height_over_diameter(0.3, 0.82, 1.3, 1.),
              0.430,
              5e-4);
  EXPECT_NEAR(slump::rumpf_critical_height_over_diameter(0.5, 0.82, 1.3, 1.),
              0.862,
              5e-4);
  EXPECT_NEAR(slump::rumpf_cohesive_length_over_diameter(0.3, 0.82, 1.3, 1.),
              0.080,
              5e-4);
  EXPECT_NEAR(slump::rumpf_tensile_strength_over_diameter(0.82, 1.3, 125.),
              0.82 * 1.3 * 125. / 4.,
              1e-12);
}

// Eq. 11: m_ij = (2/m_i + 2/m_j)^-1; a wall (infinite mass) gives m/2, so a
// disk under a ceiling is held for Bond >= 2.
TEST(DiscreteBridge, AdhesionForce)
{
  EXPECT_NEAR(slump::adhesion_force(10., 1., 1., 9.81),
              10. * 0.25 * 9.81,
              1e-12);
  EXPECT_NEAR(slump::adhesion_force(2., 3., INFINITY, 9.81), 3. * 9.81, 1e-12);
}

TEST(DiscreteBridge, BadArguments)
{
  EXPECT_THROW(slump::adhesion_force(-1., 1., 1., 9.81), std::invalid_argument);
  EXPECT_THROW(slump::cohesive_length_over_diameter(-5., 9.),
               std::invalid_argument);
  EXPECT_THROW(slump::cohesion_length_scale_from_slope(0.45, -0.3),
               std::invalid_argument);
  EXPECT_THROW(slump::cohesion_length_scale_from_slope(0., 0.3),
               std::invalid_argument);
  EXPECT_THROW(slump::rumpf_critical_height_over_diameter(0.3, 1.5, 1.3, 1.),
               std::invalid_argument);
  EXPECT_THROW(slump::rumpf_critical_height_over_diameter(0.3, 0.8, 1.3, -1.),
               std::invalid_argument);
}
