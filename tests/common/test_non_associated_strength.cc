// Unit tests of Davis's (1968) reduced strength for a non-associated
// Mohr-Coulomb material.

#include <slump/common/non_associated_strength.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
  constexpr double deg = M_PI / 180.;
}

// The reduced law is the Coulomb law that holds on the velocity
// characteristic of a material dilating at psi: on the line at
// pi/4 - psi/2 from the major principal stress, a Mohr circle of centre p
// and radius R (compression positive) has sigma = p - R sin(psi) and
// tau = R cos(psi); at yield R = c cos(phi) + p sin(phi). Checked on circles
// at yield over a range of centres, to round-off.
TEST(DavisReducedStrength, CoulombLawOnTheVelocityCharacteristic)
{
  for (const double phi_deg : {10., 22.3, 35.})
    for (const double psi_deg : {0., 5., 10.})
    {
      const double                     phi = phi_deg * deg, psi = psi_deg * deg;
      const slump::MohrCoulombMaterial m{0.7, phi};
      const auto reduced = slump::davis_reduced_material(m, psi);
      for (double p = 0.; p < 10.; p += 1.3)
      {
        const double r = m.cohesion_length * std::cos(phi) + p * std::sin(phi);
        const double sigma = p - r * std::sin(psi);
        const double tau   = r * std::cos(psi);
        EXPECT_NEAR(tau,
                    reduced.cohesion_length
                      + sigma * std::tan(reduced.friction_angle),
                    1e-12 * (1. + tau));
      }
    }
}

// Associated flow (psi = phi) leaves the material unchanged; a
// non-dilatant one (psi = 0) has c* = c cos(phi), tan(phi*) = sin(phi).
TEST(DavisReducedStrength, Limits)
{
  const slump::MohrCoulombMaterial m{1.3, 0.4};
  const auto                       same = slump::davis_reduced_material(m, 0.4);
  EXPECT_NEAR(same.cohesion_length, 1.3, 1e-14);
  EXPECT_NEAR(same.friction_angle, 0.4, 1e-14);
  const auto flat = slump::davis_reduced_material(m, 0.);
  EXPECT_NEAR(flat.cohesion_length, 1.3 * std::cos(0.4), 1e-14);
  EXPECT_NEAR(std::tan(flat.friction_angle), std::sin(0.4), 1e-14);
  EXPECT_THROW(slump::davis_reduced_material(m, 0.5), std::invalid_argument);
  EXPECT_THROW(slump::davis_reduced_material(m, -0.1), std::invalid_argument);
}

// The 2-D invariant law (sin(phi) = mu_s, c = tau_c / cos(phi)), reduced
// for a non-dilatant material, is the paper's plane law (tan(phi) = mu_s,
// c = tau_c) exactly, and its planar wedge is Eq. 3: 5.376, 5.799, 6.472
// l_c for mu_s = 0.3, 0.38, 0.5 (four significant digits: tolerance
// 5e-4).
TEST(DavisReducedStrength, InvariantLawBecomesEq3)
{
  const double eq3[] = {5.376, 5.799, 6.472};
  int          i     = 0;
  for (const double mu : {0.3, 0.38, 0.5})
  {
    const auto reduced = slump::davis_reduced_material(
      slump::MohrCoulombMaterial::from_invariant_law(1., mu), 0.);
    const auto plane = slump::MohrCoulombMaterial::from_plane_law(1., mu);
    EXPECT_NEAR(reduced.cohesion_length, plane.cohesion_length, 1e-14);
    EXPECT_NEAR(reduced.friction_angle, plane.friction_angle, 1e-14);
    EXPECT_NEAR(reduced.critical_height(), eq3[i++], 5e-4);
  }
}
