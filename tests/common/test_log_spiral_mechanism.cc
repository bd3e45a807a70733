// Unit tests of the log-spiral (rotational) upper bound for a vertical face
// of a Mohr-Coulomb material: the vertical cut against the published
// critical-height factors N = rho g H_c / c, and the finite column against
// the limits it must reach.

#include <slump/common/log_spiral_mechanism.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace
{
  constexpr double deg = M_PI / 180.;

  slump::MohrCoulombMaterial material(double phi_deg, double c = 1.)
  {
    return {c, phi_deg * deg};
  }

  double planar_factor(double phi)
  {
    return 4. * std::tan(M_PI / 4. + phi / 2.);
  }

  // A mechanism near the vertical cut's critical one at phi = 20 deg.
  const slump::LogSpiralShape typical{-0.46, 0.43};
} // namespace

// The associated flow rule: the jump between the rotating block and the
// material at rest makes the angle phi with the spiral and opens it (its
// normal component points into the block, toward the pole's side).
TEST(LogSpiral, VelocityJumpAtFrictionAngle)
{
  for (const double phi_deg : {0., 15., 30.})
  {
    const slump::LogSpiral spiral(phi_deg * deg, typical, 2.);
    const auto             o = spiral.pole();
    for (double f = 0.05; f < 1.; f += 0.15)
    {
      const double theta = spiral.exit_angle() + f * typical.sweep;
      const double h     = 1e-5;
      const auto   p = spiral.point(theta), a = spiral.point(theta - h),
                 b      = spiral.point(theta + h);
      double       t[2] = {b[0] - a[0], b[1] - a[1]};
      const double tn   = std::hypot(t[0], t[1]);
      t[0] /= tn, t[1] /= tn;
      // Rigid rotation about the pole, Omega = 1 counter-clockwise (the
      // block above the spiral moves out of the face and down).
      const double v[2] = {-(p[1] - o[1]), p[0] - o[0]};
      const double vn   = std::hypot(v[0], v[1]);
      double       n[2] = {-t[1], t[0]};
      if (n[0] * (o[0] - p[0]) + n[1] * (o[1] - p[1]) < 0.)
        n[0] = -n[0], n[1] = -n[1];
      // Central differences: O(h^2) = 1e-10 relative.
      EXPECT_NEAR((v[0] * n[0] + v[1] * n[1]) / vn,
                  std::sin(phi_deg * deg),
                  1e-8);
      EXPECT_NEAR(std::abs(v[0] * t[0] + v[1] * t[1]) / vn,
                  std::cos(phi_deg * deg),
                  1e-8);
    }
  }
}

// The block's weight moment and the plastic work, integrated by Gauss
// quadrature and in closed form, against a polygon of the block (the exact
// moment of a polygon, with the spiral as 20,000 chords: the chord error
// is O(n^-2) = 2.5e-9 relative) and the jump summed chord by chord.
TEST(LogSpiral, EnergyAgainstPolygon)
{
  for (const double phi_deg : {0., 20., 40.})
  {
    const double           phi = phi_deg * deg;
    const slump::LogSpiral spiral(phi, typical, 1.7);
    ASSERT_TRUE(spiral.rises_from_toe());
    const auto          o = spiral.pole();
    const int           n = 20000;
    std::vector<double> x, y;
    for (int i = 0; i <= n; ++i) // toe to the exit
    {
      const auto p = spiral.point(typical.toe_angle - typical.sweep * i / n);
      x.push_back(p[0]), y.push_back(p[1]);
    }
    x.push_back(0.), y.push_back(spiral.exit_height()); // top of the face
    double area = 0., first = 0., work = 0.;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const std::size_t j     = (i + 1) % x.size();
      const double      cross = x[i] * y[j] - x[j] * y[i];
      area += 0.5 * cross;
      first += (x[i] + x[j]) * cross / 6.; // int x dA
      if (i < std::size_t(n))
      {
        const double xm = 0.5 * (x[i] + x[j]) - o[0],
                     ym = 0.5 * (y[i] + y[j]) - o[1];
        work += std::cos(phi) * std::hypot(xm, ym)
                * std::hypot(x[j] - x[i], y[j] - y[i]);
      }
    }
    // The loop runs clockwise: the signed area and first moment are
    // negative.
    const double moment = -(o[0] * area - first);
    EXPECT_NEAR(spiral.weight_moment(), moment, 1e-7 * std::abs(moment));
    EXPECT_NEAR(spiral.dissipation(), work, 1e-7 * work);
    EXPECT_GT(moment, 0.);
  }
}

// phi = 0: the spiral is a circle and the bound is the toe circle of the
// vertical cut, N = 3.83 (Drucker & Prager 1952; Chen 1975; Taylor's
// stability number c / (rho g H) = 0.261 for a vertical face). The
// published figure has three significant digits: tolerance 0.005.
TEST(LogSpiralCut, CircleAtZeroFriction)
{
  const auto cut = slump::log_spiral_vertical_cut(material(0.));
  EXPECT_NEAR(cut.critical_height, 3.83, 5e-3);
  EXPECT_NEAR(1. / cut.critical_height, 0.261, 5e-4);
  EXPECT_FALSE(cut.truncated);
  // A circle: the pole-to-exit distance equals the pole-to-toe distance.
  const slump::LogSpiral circle(0., cut.shape, cut.toe_radius);
  const auto             o = circle.pole();
  const auto             e = circle.point(circle.exit_angle());
  EXPECT_NEAR(std::hypot(e[0] - o[0], e[1] - o[1]), cut.toe_radius, 1e-12);
  EXPECT_NEAR(e[1], cut.critical_height, 1e-9);
  // Linear in c.
  EXPECT_NEAR(
    slump::log_spiral_vertical_cut(material(0., 0.25)).critical_height,
    0.25 * cut.critical_height,
    1e-9);
}

// Chen (1975, Limit Analysis and Soil Plasticity, the stability factors of
// the log-spiral mechanism through the toe for a vertical slope) tabulates
// N = 3.83, 4.19, 4.59, 5.02, 5.51, 6.06, 6.69, 7.43, 8.30 for
// phi = 0, 5, ..., 40 deg. The figures have three significant digits, and
// a minimisation on a parameter grid lies above the true minimum: the
// tolerance is 0.015 (the last digit plus one).
TEST(LogSpiralCut, ChenTable)
{
  const double published[]
    = {3.83, 4.19, 4.59, 5.02, 5.51, 6.06, 6.69, 7.43, 8.30};
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(
      slump::log_spiral_vertical_cut(material(5. * i)).critical_height,
      published[i],
      0.015)
      << "phi = " << 5 * i << " deg";
}

// Chen's approximation H_c = 3.83 (c / rho g) tan(pi/4 + phi/2), the
// phi = 0 circle scaled like the planar wedge 4 tan(pi/4 + phi/2): the
// exact minimum rises slowly above it (the spiral gains less on the plane
// as phi grows); within 1 % up to phi = 40 deg.
TEST(LogSpiralCut, ChenApproximation)
{
  for (double phi_deg = 0.; phi_deg <= 40.; phi_deg += 5.)
  {
    const double approx = 3.83 * std::tan(M_PI / 4. + phi_deg * deg / 2.);
    const double n
      = slump::log_spiral_vertical_cut(material(phi_deg)).critical_height;
    EXPECT_NEAR(n / approx, 1., 0.01) << "phi = " << phi_deg;
  }
}

// Exact brackets: the bound is never above the planar wedge (planes are
// spirals of vanishing sweep) and never below the lower bound
// 2 (c / rho g) tan(pi/4 + phi/2) of Drucker & Prager's (1952) stress
// field; it rises with phi. The critical spiral leaves through the top
// behind the face and is a local minimum over both shape parameters.
TEST(LogSpiralCut, BracketedAndMonotonic)
{
  double previous = 0.;
  for (double phi_deg = 0.; phi_deg <= 60.; phi_deg += 2.5)
  {
    const auto   m   = material(phi_deg);
    const auto   cut = slump::log_spiral_vertical_cut(m);
    const double n   = cut.critical_height;
    EXPECT_LT(n, m.critical_height() * (1. - 1e-3)) << phi_deg;
    EXPECT_NEAR(m.critical_height(), planar_factor(m.friction_angle), 1e-12);
    EXPECT_GT(n, 0.5 * planar_factor(m.friction_angle));
    EXPECT_GT(n, previous);
    previous = n;
    EXPECT_GT(cut.exit_distance, 0.);
    EXPECT_NEAR(cut.reach, cut.exit_distance, 1e-12);
    for (const double d : {-1e-3, 1e-3})
    {
      auto a = cut.shape, b = cut.shape;
      a.toe_angle += d, b.sweep += d;
      EXPECT_GT(slump::log_spiral_top_exit(m, a).critical_height, n);
      EXPECT_GT(slump::log_spiral_top_exit(m, b).critical_height, n);
    }
  }
}

// A shape that is no mechanism has no threshold.
TEST(LogSpiralCut, InadmissibleShapes)
{
  const auto m = material(20.);
  // Toe beyond the spiral's lowest point: it would dip under the base.
  EXPECT_TRUE(std::isinf(
    slump::log_spiral_top_exit(m, {20.5 * deg, 0.3}).critical_height));
  // Sweeping past the highest point (theta_0 < phi - pi).
  EXPECT_TRUE(std::isinf(
    slump::log_spiral_top_exit(m, {0., M_PI + 0.5}).critical_height));
  EXPECT_THROW(slump::LogSpiral(M_PI / 2., typical, 1.), std::invalid_argument);
  EXPECT_THROW(slump::LogSpiral(0.3, {0., -0.1}, 1.), std::invalid_argument);
  EXPECT_THROW(slump::log_spiral_column(m, 0., slump::FarSide::free_face),
               std::invalid_argument);
}

// A column wider than the critical spiral's reach has the vertical cut's
// threshold, whatever bounds it behind.
TEST(LogSpiralColumn, WideColumnIsTheCut)
{
  for (const double phi_deg : {0., 16.7, 22.3})
  {
    const auto   m   = material(phi_deg, 0.1);
    const double cut = slump::log_spiral_vertical_cut(m).critical_height;
    for (const auto side :
         {slump::FarSide::free_face, slump::FarSide::symmetry_plane})
      EXPECT_NEAR(slump::log_spiral_column(m, 2., side).critical_height,
                  cut,
                  1e-9 * cut);
  }
}

// With a free far face, spirals that leave through it carry the whole
// width above them: a narrower column is weaker, never stronger than its
// truncated planes (critical_height_of_finite_column), and a slender one
// tends to the planar slender limit H_c / 2 (the block barely rotates
// about a distant pole).
TEST(LogSpiralColumn, FreeFarFace)
{
  const auto   m        = material(20.8, 1.); // plane law mu_s = 0.38
  const double cut      = slump::log_spiral_vertical_cut(m).critical_height;
  double       previous = cut;
  for (const double w : {5., 4., 3., 2., 1.})
  {
    const auto col = slump::log_spiral_column(m, w, slump::FarSide::free_face);
    EXPECT_LE(col.critical_height, previous * (1. + 1e-9)) << w;
    EXPECT_LE(col.critical_height,
              slump::critical_height_of_finite_column(m, w) * (1. + 1e-9))
      << w;
    EXPECT_LE(col.reach, w * (1. + 1e-12));
    previous = col.critical_height;
  }
  EXPECT_TRUE(
    slump::log_spiral_column(m, 2., slump::FarSide::free_face).truncated);
  const double slender
    = slump::log_spiral_column(m, 1e-3, slump::FarSide::free_face)
        .critical_height;
  EXPECT_LE(slender,
            slump::critical_height_of_finite_column(m, 1e-3) * (1. + 1e-9));
  EXPECT_NEAR(slender, 0.5 * m.critical_height(), 2e-3 * m.critical_height());
}

// A half column (symmetry plane behind): only spirals that leave through
// the top within the half width, so a narrower one is stronger; never
// stronger than its planar wedges (critical_height_of_half_column), and no
// mechanism at all when not even the smallest block fits.
TEST(LogSpiralColumn, HalfColumn)
{
  const auto m        = material(22.3, 1.); // invariant law mu_s = 0.38
  const auto cut      = slump::log_spiral_vertical_cut(m);
  double     previous = cut.critical_height;
  for (const double f : {1., 0.9, 0.75, 0.6})
  {
    const double w = f * cut.reach;
    const auto   col
      = slump::log_spiral_column(m, w, slump::FarSide::symmetry_plane);
    EXPECT_GE(col.critical_height, previous * (1. - 1e-9)) << w;
    EXPECT_LE(col.critical_height,
              slump::critical_height_of_half_column(m, w) * (1. + 1e-9))
      << w;
    EXPECT_LE(col.reach, w * (1. + 1e-9));
    EXPECT_FALSE(col.truncated);
    previous = col.critical_height;
  }
  EXPECT_GT(previous, cut.critical_height * 1.01);
  EXPECT_TRUE(
    std::isinf(slump::log_spiral_column(m, 0.5, slump::FarSide::symmetry_plane)
                 .critical_height));
}
