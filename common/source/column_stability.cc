#include <slump/common/checks.h>
#include <slump/common/column_stability.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace slump
{
  namespace
  {
    constexpr double pi = 3.14159265358979323846;

    void check_friction(double static_friction)
    {
      require_non_negative("static friction mu_s", static_friction);
    }

    // Resisting over driving force on the plane through the toe at angle
    // alpha, in units of rho g; sets `truncated` when the plane exits the
    // opposite face.
    double plane_safety_factor(const MohrCoulombMaterial &m,
                               double                     H0,
                               double                     W,
                               double                     alpha,
                               bool                      &truncated)
    {
      const double s = std::sin(alpha), c = std::cos(alpha);
      const double tan_phi = std::tan(m.friction_angle);
      truncated            = H0 / std::tan(alpha) > W;
      double weight, length;
      if (!truncated)
      {
        weight = 0.5 * H0 * H0 / std::tan(alpha);
        length = H0 / s;
      }
      else
      {
        weight = W * H0 - 0.5 * W * W * std::tan(alpha);
        length = W / c;
      }
      const double driving = weight * s;
      const double resisting
        = m.cohesion_length * length + tan_phi * weight * c;
      return resisting / driving;
    }
  } // namespace

  double cohesive_length(double yield_stress, double density, double gravity)
  {
    require_non_negative("yield stress tau_c", yield_stress);
    require_positive("density rho", density);
    require_positive("gravity g", gravity);
    return yield_stress / (density * gravity);
  }

  MohrCoulombMaterial MohrCoulombMaterial::from_plane_law(double l_c,
                                                          double mu_s)
  {
    require_non_negative("cohesive length l_c", l_c);
    check_friction(mu_s);
    return {l_c, std::atan(mu_s)};
  }

  MohrCoulombMaterial MohrCoulombMaterial::from_invariant_law(double l_c,
                                                              double mu_s)
  {
    require_non_negative("cohesive length l_c", l_c);
    check_friction(mu_s);
    require(mu_s < 1.,
            "static friction mu_s",
            mu_s,
            "must be < 1 for the 2-D invariant law (sin(phi) = mu_s)");
    const double phi = std::asin(mu_s);
    return {l_c / std::cos(phi), phi};
  }

  double MohrCoulombMaterial::rupture_angle() const
  {
    return 0.25 * pi + 0.5 * friction_angle;
  }

  double MohrCoulombMaterial::wedge_height(double alpha) const
  {
    require(alpha > friction_angle && alpha < 0.5 * pi,
            "wedge angle alpha",
            alpha,
            "must lie between the friction angle and pi/2");
    return 2. * cohesion_length * std::cos(friction_angle)
           / (std::cos(alpha) * std::sin(alpha - friction_angle));
  }

  double MohrCoulombMaterial::critical_height() const
  {
    return 4. * cohesion_length * std::cos(friction_angle)
           / (1. - std::sin(friction_angle));
  }

  double critical_height(double l_c, double mu_s)
  {
    require_non_negative("cohesive length l_c", l_c);
    check_friction(mu_s);
    return 4. * l_c / (std::sqrt(mu_s * mu_s + 1.) - mu_s);
  }

  double critical_height_invariant_law(double l_c, double mu_s)
  {
    return MohrCoulombMaterial::from_invariant_law(l_c, mu_s).critical_height();
  }

  double rupture_angle(double mu_s)
  {
    check_friction(mu_s);
    return 0.5 * std::atan(mu_s) + 0.25 * pi;
  }

  double wedge_height(double l_c, double mu_s, double alpha)
  {
    return MohrCoulombMaterial::from_plane_law(l_c, mu_s).wedge_height(alpha);
  }

  ColumnStability
  analyse_column(const MohrCoulombMaterial &m, double H0, double W)
  {
    require_positive("column height H0", H0);
    require_positive("column free width", W);

    // The safety factor is smooth in alpha on either side of the angle
    // atan(H0/W) at which the plane passes through the far top corner: scan
    // densely, then refine the best bracket by golden sections.
    const double lo = m.friction_angle, hi = 0.5 * pi;
    const int    n = 4000;
    bool         truncated;
    auto         f
      = [&](double a) { return plane_safety_factor(m, H0, W, a, truncated); };
    int    best   = 1;
    double best_f = std::numeric_limits<double>::infinity();
    for (int i = 1; i < n; ++i)
    {
      const double v = f(lo + (hi - lo) * i / n);
      if (v < best_f)
        best_f = v, best = i;
    }
    double a       = lo + (hi - lo) * (best - 1) / n,
           b       = lo + (hi - lo) * (best + 1) / n;
    const double g = 0.5 * (std::sqrt(5.) - 1.);
    for (int it = 0; it < 100 && b - a > 1e-13; ++it)
    {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (f(x1) < f(x2))
        b = x2;
      else
        a = x1;
    }
    // The corner angle is a candidate of its own (a kink of f).
    double       alpha  = 0.5 * (a + b);
    const double corner = std::atan(H0 / W);
    if (corner > lo && corner < hi && f(corner) < f(alpha))
      alpha = corner;

    ColumnStability result;
    result.critical_angle = alpha;
    result.safety_factor  = f(alpha);
    result.truncated      = truncated;
    result.stable         = result.safety_factor >= 1.;
    std::ostringstream text;
    text << (result.truncated ? "truncated plane through the toe, leaving the "
                                "column through the opposite face"
                              : "wedge above a plane from the toe to the top")
         << " at alpha = " << alpha * 180. / pi << " deg, safety factor "
         << result.safety_factor;
    result.mechanism = text.str();
    return result;
  }

  double critical_height_of_finite_column(const MohrCoulombMaterial &m,
                                          double                     W,
                                          double relative_tolerance)
  {
    require_positive("column free width", W);
    require_positive("relative tolerance", relative_tolerance);
    if (m.cohesion_length == 0.)
      return 0.;
    // H_c / 2 (the slender limit) is stable for every width and H_c fails
    // every wide column; the loops below guard both bounds anyway.
    double low = 0.5 * m.critical_height(), high = m.critical_height();
    while (!analyse_column(m, low, W).stable)
      high = low, low *= 0.5;
    while (analyse_column(m, high, W).stable)
      low = high, high *= 2.;
    while (high - low > relative_tolerance * high)
    {
      const double mid                                = 0.5 * (low + high);
      (analyse_column(m, mid, W).stable ? low : high) = mid;
    }
    return high;
  }

  double critical_height_of_half_column(const MohrCoulombMaterial &m, double W)
  {
    require_positive("column half width", W);
    const double alpha_star = m.rupture_angle();
    const double c          = m.cohesion_length;
    if (m.critical_height() / std::tan(alpha_star) <= W)
      return m.critical_height();
    if (W <= 2. * c * (1. + 1e-12))
      return std::numeric_limits<double>::infinity();
    // Width of the critical wedge at angle alpha:
    // 2 c cos(phi) / (sin(alpha) sin(alpha - phi)), and
    // 2 sin(alpha) sin(alpha - phi) = cos(phi) - cos(2 alpha - phi).
    const double cos_2a
      = std::cos(m.friction_angle) - 4. * c * std::cos(m.friction_angle) / W;
    const double alpha_w = 0.5 * (m.friction_angle + std::acos(cos_2a));
    return m.wedge_height(alpha_w);
  }

  double full_wedge_width(const MohrCoulombMaterial &m,
                          double                     relative_tolerance)
  {
    require_positive("cohesive length l_c", m.cohesion_length);
    const double hc = m.critical_height();
    // Below the critical wedge's own width Eq. 3 cannot hold; far above it
    // the truncated planes are harmless. Bisect the width at which the
    // finite-column threshold reaches H_c.
    double narrow = hc / std::tan(m.rupture_angle()), wide = 2. * narrow;
    auto   holds
      = [&](double W) { return analyse_column(m, hc * (1. - 1e-9), W).stable; };
    while (!holds(wide))
      narrow = wide, wide *= 2.;
    while (wide - narrow > relative_tolerance * wide)
    {
      const double mid             = 0.5 * (narrow + wide);
      (holds(mid) ? wide : narrow) = mid;
    }
    return wide;
  }
} // namespace slump
