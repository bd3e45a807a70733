// Unit tests of the rupture-angle lines of Fig. 5: Coulomb (Eq. 5), Roscoe
// and Arthur.

#include <slump/common/column_stability.h>
#include <slump/common/rupture_angles.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
  constexpr double deg = M_PI / 180.;
}

// With the plane law (phi = atan(mu_s)) the Coulomb angle is Eq. 5: 53.35,
// 55.40, 58.28 deg for mu_s = 0.3, 0.38, 0.5 (targets to 0.01 deg).
TEST(RuptureAngles, CoulombIsEq5)
{
  const double eq5[] = {53.35, 55.40, 58.28};
  int          i     = 0;
  for (const double mu : {0.3, 0.38, 0.5})
  {
    EXPECT_NEAR(slump::coulomb_rupture_angle(std::atan(mu)) / deg,
                eq5[i++],
                5e-3);
    EXPECT_NEAR(slump::coulomb_rupture_angle(std::atan(mu)),
                slump::rupture_angle(mu),
                1e-15);
  }
}

// A non-dilatant material's velocity characteristics are at 45 deg;
// Arthur's angle lies half-way between Roscoe's and Coulomb's, and the
// three coincide for associated flow (psi = phi).
TEST(RuptureAngles, OrderedBetweenVelocityAndStressCharacteristics)
{
  EXPECT_NEAR(slump::roscoe_rupture_angle(0.) / deg, 45., 1e-12);
  EXPECT_NEAR(slump::arthur_rupture_angle(std::asin(0.38), 0.) / deg,
              45. + std::asin(0.38) / deg / 4.,
              1e-12);
  for (const double phi_deg : {10., 20., 30.})
    for (const double psi_deg : {0., 5., 10.})
    {
      const double phi = phi_deg * deg, psi = psi_deg * deg;
      const double roscoe  = slump::roscoe_rupture_angle(psi);
      const double arthur  = slump::arthur_rupture_angle(phi, psi);
      const double coulomb = slump::coulomb_rupture_angle(phi);
      EXPECT_NEAR(arthur, 0.5 * (roscoe + coulomb), 1e-15);
      EXPECT_LE(roscoe, arthur);
      EXPECT_LE(arthur, coulomb);
    }
  EXPECT_NEAR(slump::arthur_rupture_angle(0.3, 0.3),
              slump::coulomb_rupture_angle(0.3),
              1e-15);
  EXPECT_THROW(slump::roscoe_rupture_angle(-0.1), std::invalid_argument);
}
