#include <slump/common/checks.h>
#include <slump/common/log_spiral_mechanism.h>

#include <deal.II/base/quadrature_lib.h>

#include <cmath>
#include <functional>
#include <sstream>

namespace slump
{
  namespace
  {
    constexpr double pi  = 3.14159265358979323846;
    constexpr double inf = std::numeric_limits<double>::infinity();

    // Gauss-Legendre on [0, 1]; the integrands are entire functions of
    // theta over at most pi, where 32 points reach round-off.
    const dealii::QGauss<1> &gauss()
    {
      static const dealii::QGauss<1> q(32);
      return q;
    }

    // Golden-section minimum of f on [a, b] (f unimodal there, +infinity
    // allowed where a mechanism does not exist).
    double golden_minimum(const std::function<double(double)> &f,
                          double                               a,
                          double                               b,
                          double                              &f_min)
    {
      const double g  = 0.5 * (std::sqrt(5.) - 1.);
      double       x1 = b - g * (b - a), x2 = a + g * (b - a);
      double       f1 = f(x1), f2 = f(x2);
      while (b - a > 1e-9 * (1. + std::abs(a) + std::abs(b)))
      {
        if (f1 < f2)
          b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
        else
          a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
      }
      f_min = std::min(f1, f2);
      return f1 < f2 ? x1 : x2;
    }

    // Minimum of f over u in (0, 1]: a scan, then golden sections around
    // the best sample (the scan guards against the kinks that the width
    // of a finite column puts into the mechanism's threshold).
    double scan_minimum(const std::function<double(double)> &f, double &f_min)
    {
      constexpr int n      = 48;
      int           best   = n;
      double        best_f = inf;
      for (int i = 1; i <= n; ++i)
      {
        const double v = f(double(i) / n);
        if (v < best_f)
          best_f = v, best = i;
      }
      f_min = best_f;
      if (!std::isfinite(best_f))
        return 1.;
      double       refined_f;
      const double u = golden_minimum(f,
                                      std::max(best - 1, 0) * 1. / n,
                                      std::min(best + 1, n) * 1. / n,
                                      refined_f);
      if (refined_f < best_f)
      {
        f_min = refined_f;
        return u;
      }
      return double(best) / n;
    }

    // Threshold of one mechanism family over its shapes: theta_h =
    // phi - pi/2 + v pi/2 with v in (0, 1], the sweep a fraction u in
    // (0, 1] of its range at that theta_h. `threshold(shape)` returns the
    // height at which the shape's block balances, +infinity where the
    // shape is not a mechanism of the column.
    LogSpiralShape
    minimise_over_shapes(double                                       phi,
                         double                                       max_sweep,
                         const std::function<double(LogSpiralShape)> &threshold,
                         double                                      &h_min)
    {
      auto shape = [&](double v, double u)
      {
        const double theta_h = phi - 0.5 * pi + 0.5 * pi * v;
        // The sweep runs from 0 to theta_0 = phi - max_sweep, never below
        // 1e-6 of that range (the planar limit u -> 0 is approached, never
        // evaluated at a degenerate zero sweep).
        const double range = theta_h - (phi - max_sweep);
        return LogSpiralShape{theta_h, std::max(u, 1e-6) * range};
      };
      auto best_over_sweep = [&](double v, double &u_best)
      {
        double f;
        u_best
          = scan_minimum([&](double u) { return threshold(shape(v, u)); }, f);
        return f;
      };
      double       u_best;
      auto         outer = [&](double v) { return best_over_sweep(v, u_best); };
      const double v     = scan_minimum(outer, h_min);
      best_over_sweep(v, u_best);
      return shape(v, u_best);
    }
  } // namespace

  LogSpiral::LogSpiral(double                friction_angle,
                       const LogSpiralShape &shape,
                       double                toe_radius)
      : friction_angle(friction_angle)
      , shape(shape)
      , toe_radius(toe_radius)
  {
    require(friction_angle >= 0. && friction_angle < 0.5 * pi,
            "friction angle phi",
            friction_angle,
            "must lie in [0, pi/2)");
    require_positive("spiral sweep", shape.sweep);
    require_positive("pole-to-toe distance", toe_radius);
  }

  double LogSpiral::radius(double theta) const
  {
    return toe_radius
           * std::exp(-(shape.toe_angle - theta) * std::tan(friction_angle));
  }

  std::array<double, 2> LogSpiral::pole() const
  {
    return {{-toe_radius * std::sin(shape.toe_angle),
             toe_radius * std::cos(shape.toe_angle)}};
  }

  std::array<double, 2> LogSpiral::point(double theta) const
  {
    const auto   o = pole();
    const double r = radius(theta);
    return {{o[0] + r * std::sin(theta), o[1] - r * std::cos(theta)}};
  }

  double LogSpiral::exit_angle() const
  {
    return shape.toe_angle - shape.sweep;
  }

  bool LogSpiral::rises_from_toe() const
  {
    const double phi = friction_angle;
    return shape.toe_angle > phi - 0.5 * pi && shape.toe_angle <= phi
           && exit_angle() >= phi - pi * (1. + 1e-14);
  }

  double LogSpiral::exit_height() const
  {
    return point(exit_angle())[1];
  }

  double LogSpiral::exit_distance() const
  {
    return -point(exit_angle())[0];
  }

  double LogSpiral::reach() const
  {
    // x(theta) - x_O = r sin(theta) is smallest at theta = phi - pi/2.
    const double leftmost = friction_angle - 0.5 * pi;
    return -point(std::max(exit_angle(), leftmost))[0];
  }

  double LogSpiral::dissipation() const
  {
    // int r^2 dtheta = r_h^2 (1 - exp(-2 sweep tan(phi))) / (2 tan(phi)).
    const double t  = std::tan(friction_angle);
    const double r2 = toe_radius * toe_radius;
    return t == 0. ? r2 * shape.sweep
                   : -r2 * std::expm1(-2. * shape.sweep * t) / (2. * t);
  }

  double LogSpiral::weight_moment() const
  {
    // Horizontal slices: the slice at height y from the spiral (x_s) to the
    // face (x = 0) has moment int (x_O - x) dx = ((x_O - x_s)^2 - x_O^2) / 2
    // per unit height; y rises monotonically as theta falls from theta_h.
    const double xo = pole()[0], phi = friction_angle;
    const double a = exit_angle(), b = shape.toe_angle;
    double       m = 0.;
    for (unsigned int q = 0; q < gauss().size(); ++q)
    {
      const double theta = a + (b - a) * gauss().point(q)[0];
      const double r     = radius(theta);
      const double xs    = xo + r * std::sin(theta);
      // dy/dtheta = r sin(theta - phi) / cos(phi) < 0 on the spiral.
      const double dy = r * std::sin(theta - phi) / std::cos(phi);
      m -= gauss().weight(q) * 0.5 * ((xo - xs) * (xo - xs) - xo * xo) * dy;
    }
    return m * (b - a);
  }

  double LogSpiralBound::chord_angle() const
  {
    return std::atan2(exit_height, exit_distance);
  }

  std::string LogSpiralBound::describe() const
  {
    std::ostringstream text;
    text << "log spiral through the toe, leaving through the "
         << (truncated ? "far face" : "top") << " at " << exit_distance
         << " from the face (height " << exit_height << "), chord at "
         << chord_angle() * 180. / pi << " deg";
    return text.str();
  }

  // The spiral of `shape` at its critical size for a block that reaches
  // the top: the balance rho g s^3 M = c s^2 D fixes the size s.
  LogSpiralBound log_spiral_top_exit(const MohrCoulombMaterial &m,
                                     const LogSpiralShape      &shape)
  {
    LogSpiralBound  bound;
    const LogSpiral unit(m.friction_angle, shape, 1.);
    if (!unit.rises_from_toe() || unit.exit_distance() < 0.)
      return bound;
    const double moment = unit.weight_moment();
    if (!(moment > 0.))
      return bound;
    const double s        = m.cohesion_length * unit.dissipation() / moment;
    bound.shape           = shape;
    bound.toe_radius      = s;
    bound.critical_height = s * unit.exit_height();
    bound.exit_height     = bound.critical_height;
    bound.exit_distance   = s * unit.exit_distance();
    bound.reach           = s * unit.reach();
    return bound;
  }

  // The spiral of `shape` sized to leave through a free far face at
  // distance W (the spiral must still be moving away from the face
  // there): the block above it carries the column's whole width, whose
  // moment grows linearly with the column height H; the threshold is the
  // H at which it balances (never below the exit point's height).
  LogSpiralBound log_spiral_through_far_face(const MohrCoulombMaterial &m,
                                             const LogSpiralShape      &shape,
                                             double                     W)
  {
    LogSpiralBound  bound;
    const LogSpiral unit(m.friction_angle, shape, 1.);
    if (!unit.rises_from_toe()
        || unit.exit_angle() <= m.friction_angle - 0.5 * pi)
      return bound;
    const double s      = W / unit.exit_distance();
    const double moment = s * s * s * unit.weight_moment();
    const double work   = m.cohesion_length * s * s * unit.dissipation();
    const double h_exit = s * unit.exit_height();
    const double xo     = s * unit.pole()[0];
    // Moment of a horizontal strip of the whole width, per unit height.
    const double strip = W * xo + 0.5 * W * W;
    double       h;
    if (moment >= work)
      h = h_exit;
    else if (strip > 0.)
      h = h_exit + (work - moment) / strip;
    else
      return bound;
    bound.shape           = shape;
    bound.toe_radius      = s;
    bound.critical_height = h;
    bound.exit_height     = h_exit;
    bound.exit_distance   = W;
    bound.reach           = W;
    bound.truncated       = true;
    return bound;
  }

  namespace
  {
    LogSpiralBound best_top_exit(const MohrCoulombMaterial &m, double width)
    {
      double     h;
      const auto shape = minimise_over_shapes(
        m.friction_angle,
        pi,
        [&](const LogSpiralShape &s)
        {
          const auto b = log_spiral_top_exit(m, s);
          return b.reach <= width ? b.critical_height : inf;
        },
        h);
      auto bound = log_spiral_top_exit(m, shape);
      if (!(bound.reach <= width))
        bound = LogSpiralBound();
      return bound;
    }

    LogSpiralBound best_truncated(const MohrCoulombMaterial &m, double width)
    {
      double     h;
      const auto shape = minimise_over_shapes(
        m.friction_angle,
        0.5 * pi,
        [&](const LogSpiralShape &s)
        { return log_spiral_through_far_face(m, s, width).critical_height; },
        h);
      return log_spiral_through_far_face(m, shape, width);
    }
  } // namespace

  LogSpiralBound log_spiral_vertical_cut(const MohrCoulombMaterial &m)
  {
    require_non_negative("cohesive length l_c", m.cohesion_length);
    return best_top_exit(m, inf);
  }

  LogSpiralBound log_spiral_column(const MohrCoulombMaterial &m,
                                   double                     width,
                                   FarSide                    far_side)
  {
    require_non_negative("cohesive length l_c", m.cohesion_length);
    require_positive("column free width", width);
    const auto top = best_top_exit(m, width);
    if (far_side == FarSide::symmetry_plane)
      return top;
    const auto truncated = best_truncated(m, width);
    return truncated.critical_height < top.critical_height ? truncated : top;
  }
} // namespace slump
