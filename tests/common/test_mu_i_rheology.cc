// Unit tests of the regularised cohesive mu(I) rheology (Eq. 6-10).

#include <slump/common/mu_i_rheology.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
  slump::MuIRheology paper_rheology(double tau_c = 0.1)
  {
    slump::MuIRheology r; // mu_s = 0.38, dmu = 0.26, I0 = 0.279, d = 1/30
    r.yield_stress = tau_c;
    return r;
  }
} // namespace

TEST(MuIRheology, FrictionLimits)
{
  const auto r = paper_rheology();
  EXPECT_DOUBLE_EQ(r.friction(0.), 0.38);
  // At I = I0 the friction is halfway between mu_s and mu_s + dmu.
  EXPECT_NEAR(r.friction(0.279), 0.38 + 0.13, 1e-15);
  EXPECT_NEAR(r.friction(1e12), 0.64, 1e-12);
  EXPECT_DOUBLE_EQ(r.friction(INFINITY), 0.64);
}

TEST(MuIRheology, InertialNumber)
{
  const auto r = paper_rheology();
  // I = gamma_dot d / sqrt(P/rho): gamma_dot = 3, d = 1/30, P = 0.25.
  EXPECT_NEAR(r.inertial_number(3., 0.25), 3. / 30. / 0.5, 1e-15);
  // P = max(p, 0): a negative pressure is clipped, I infinite.
  EXPECT_TRUE(std::isinf(r.inertial_number(1., -2.)));
  EXPECT_EQ(r.inertial_number(0., 1.), 0.);
}

// In simple shear u = (gamma_dot y, 0), D:D = gamma_dot^2 / 2 so
// sqrt(2 D:D) = gamma_dot, and |tau| = sqrt(tau:tau/2) = eta gamma_dot must
// equal tau_c + mu(I) P exactly wherever eta is not capped.
TEST(MuIRheology, SimpleShearIdentity)
{
  const auto r = paper_rheology(0.1);
  for (const double gd : {0.05, 0.5, 2., 10.})
    for (const double p : {0.01, 0.3, 1.})
    {
      const double D_colon_D = 0.5 * gd * gd; // D_xy = D_yx = gd/2
      const double strain_rate
        = slump::strain_rate_from_double_contraction(D_colon_D);
      EXPECT_NEAR(strain_rate, gd, 1e-14);
      const auto eta = r.viscosity(strain_rate, p);
      ASSERT_FALSE(eta.capped);
      // tau = 2 eta D: tau_xy = eta gd; sqrt(tau:tau/2) = eta gd.
      const double tau_xy    = 2. * eta.viscosity * 0.5 * gd;
      const double invariant = std::sqrt(0.5 * 2. * tau_xy * tau_xy);
      const double I         = gd * r.grain_diameter / std::sqrt(p);
      EXPECT_NEAR(invariant, 0.1 + r.friction(I) * p, 1e-13);
      EXPECT_NEAR(invariant, r.shear_stress(gd, p), 1e-13);
    }
}

TEST(MuIRheology, CapFloorAndZeroStrainRate)
{
  auto r              = paper_rheology(0.1);
  r.minimum_viscosity = std::sqrt(std::pow(r.grain_diameter, 3));
  // At gamma_dot = 0 the strain rate floor makes eta_p huge: capped.
  auto v = r.viscosity(0., 0.5);
  EXPECT_TRUE(v.capped);
  EXPECT_EQ(v.viscosity, 100.);
  EXPECT_EQ(v.derivative_wrt_strain_rate, 0.);
  // Fast shear without pressure or cohesion: floored.
  r.yield_stress = 0.;
  v              = r.viscosity(1e6, 0.);
  EXPECT_TRUE(v.floored);
  EXPECT_DOUBLE_EQ(v.viscosity, r.minimum_viscosity);
  // The harmonic cap is below both the plastic viscosity and eta_max.
  r.cap          = slump::MuIRheology::Cap::harmonic;
  r.yield_stress = 0.1;
  v              = r.viscosity(0.01, 0.5);
  EXPECT_LT(v.viscosity, 100.);
  EXPECT_LT(v.viscosity,
            (0.1 + r.friction(0.01 / 30. / std::sqrt(0.5)) * 0.5) / 0.01
              + r.minimum_viscosity);
}

// Derivatives against central finite differences, for both caps, away from
// the kinks of min().
TEST(MuIRheology, DerivativesMatchFiniteDifferences)
{
  for (const auto cap : {slump::MuIRheology::Cap::minimum,
                         slump::MuIRheology::Cap::harmonic,
                         slump::MuIRheology::Cap::smooth})
  {
    auto r              = paper_rheology(0.05);
    r.cap               = cap;
    r.minimum_viscosity = 1e-3;
    for (const double gd : {0.02, 0.3, 4.})
      for (const double p : {0.05, 0.4, 2.})
      {
        const auto v = r.viscosity(gd, p);
        if (v.capped && cap == slump::MuIRheology::Cap::minimum)
          continue;
        const double h  = 1e-6 * gd;
        const double fd = (r.viscosity(gd + h, p).viscosity
                           - r.viscosity(gd - h, p).viscosity)
                          / (2. * h);
        EXPECT_NEAR(v.derivative_wrt_strain_rate,
                    fd,
                    1e-6 * std::abs(fd) + 1e-9)
          << "gd " << gd << " p " << p;
        const double hp  = 1e-6 * p;
        const double fdp = (r.viscosity(gd, p + hp).viscosity
                            - r.viscosity(gd, p - hp).viscosity)
                           / (2. * hp);
        EXPECT_NEAR(v.derivative_wrt_pressure, fdp, 1e-6 * std::abs(fdp) + 1e-9)
          << "gd " << gd << " p " << p;
      }
  }
}

// The smooth cap is Eq. 10 with its kink rounded: eta = a / sqrt(1 + r^2),
// r = a / eta_max, a = max(eta_p, eta_min). Exactly eta_max / sqrt(2) where
// eta_p = eta_max, within r^2 / 2 of eta_p below the cap and 1 / (2 r^2) of
// eta_max above it (the first terms of the binomial series), the floor
// unchanged, and the derivative continuous through the cap, where min()
// jumps from d eta_p / d gamma_dot to 0.
TEST(MuIRheology, SmoothCapRoundsOnlyTheKink)
{
  auto r              = paper_rheology(0.1);
  r.minimum_viscosity = 1e-3;
  auto smooth         = r;
  smooth.cap          = slump::MuIRheology::Cap::smooth;
  const double p      = 0.5;
  // The strain rate at which eta_p = eta_max, by bisection on the law.
  double lo = 1e-6, hi = 1.;
  for (int i = 0; i < 200; ++i)
  {
    const double mid = std::sqrt(lo * hi);
    (r.shear_stress(mid, p) / mid > r.maximum_viscosity ? lo : hi) = mid;
  }
  EXPECT_NEAR(smooth.viscosity(hi, p).viscosity,
              r.maximum_viscosity / std::sqrt(2.),
              1e-9 * r.maximum_viscosity);
  for (const double factor : {1e-3, 1e-2, 1e-1, 10., 1e2, 1e3})
  {
    const double gd    = hi / factor; // eta_p ~ factor * eta_max
    const double exact = r.viscosity(gd, p).viscosity;
    const double ratio = r.shear_stress(gd, p) / gd / r.maximum_viscosity;
    const double bound
      = ratio < 1. ? ratio * ratio / 2. : 0.5 / (ratio * ratio);
    EXPECT_NEAR(smooth.viscosity(gd, p).viscosity / exact, 1., bound)
      << "eta_p / eta_max = " << ratio;
    EXPECT_LT(smooth.viscosity(gd, p).viscosity, exact);
  }
  const auto fast = smooth.viscosity(1e9, p);
  EXPECT_TRUE(fast.floored);
  EXPECT_DOUBLE_EQ(fast.viscosity,
                   1e-3 / std::sqrt(1. + 1e-10)); // a = eta_min, r = 1e-5
  // Continuous derivative across the cap: left and right of it agree to
  // the change of the derivative over the interval (min() jumps to 0).
  const double below
    = smooth.viscosity(hi * (1. + 1e-7), p).derivative_wrt_strain_rate,
    above = smooth.viscosity(hi * (1. - 1e-7), p).derivative_wrt_strain_rate;
  EXPECT_NEAR(below / above, 1., 1e-5);
  EXPECT_LT(above, 0.);
  EXPECT_EQ(r.viscosity(hi * (1. - 1e-7), p).derivative_wrt_strain_rate, 0.);
}

TEST(MuIRheology, ClippedPressureHasNoPressureDerivative)
{
  const auto r = paper_rheology(0.05);
  const auto v = r.viscosity(0.5, -1.);
  EXPECT_DOUBLE_EQ(v.viscosity, 0.05 / 0.5);
  EXPECT_EQ(v.derivative_wrt_pressure, 0.);
}

TEST(MuIRheology, NoStrengthWithoutPressure)
{
  // The reference code's choice: where p <= 0 no plastic strength, so the
  // viscosity is the floor; where p > 0 the law is unchanged.
  auto r                      = paper_rheology(0.05);
  r.minimum_viscosity         = 1e-3;
  const auto with             = r.viscosity(0.5, 0.2);
  r.cohesion_without_pressure = false;
  const auto tension          = r.viscosity(0.5, -1.);
  EXPECT_DOUBLE_EQ(tension.viscosity, 1e-3);
  EXPECT_TRUE(tension.floored);
  EXPECT_EQ(tension.derivative_wrt_strain_rate, 0.);
  EXPECT_EQ(r.shear_stress(0.5, -1.), 0.);
  EXPECT_DOUBLE_EQ(r.viscosity(0.5, 0.).viscosity, 1e-3);
  const auto compressed = r.viscosity(0.5, 0.2);
  EXPECT_DOUBLE_EQ(compressed.viscosity, with.viscosity);
  EXPECT_DOUBLE_EQ(compressed.derivative_wrt_pressure,
                   with.derivative_wrt_pressure);

  // The entry.
  dealii::ParameterHandler prm;
  slump::MuIRheology::declare_parameters(prm);
  prm.parse_input_from_string("set Strength without pressure = none\n");
  slump::MuIRheology parsed;
  parsed.parse_parameters(prm);
  EXPECT_FALSE(parsed.cohesion_without_pressure);
  EXPECT_ANY_THROW(
    prm.parse_input_from_string("set Strength without pressure = some\n"));
}

TEST(MuIRheology, BadParametersAreRejected)
{
  auto r            = paper_rheology();
  r.static_friction = -0.1;
  EXPECT_THROW(r.check(), std::invalid_argument);
  r                   = paper_rheology();
  r.maximum_viscosity = -1.;
  EXPECT_THROW(r.check(), std::invalid_argument);
  r              = paper_rheology();
  r.yield_stress = -1.;
  try
  {
    r.check();
    FAIL();
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("yield stress"), std::string::npos);
  }
}
