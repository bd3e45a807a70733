#include <slump/common/checks.h>
#include <slump/common/mu_i_rheology.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace slump
{
  void MuIRheology::check() const
  {
    require_non_negative("static friction mu_s", static_friction);
    require_non_negative("friction increment dmu", friction_increment);
    require_positive("reference inertial number I0", reference_inertial);
    require_positive("grain diameter d", grain_diameter);
    require_positive("density rho", density);
    require_non_negative("yield stress tau_c", yield_stress);
    require_positive("maximum viscosity eta_max", maximum_viscosity);
    require_non_negative("minimum viscosity eta_min", minimum_viscosity);
    require(minimum_viscosity < maximum_viscosity,
            "minimum viscosity eta_min",
            minimum_viscosity,
            "must be smaller than eta_max");
    require_positive("minimum strain rate", minimum_strain_rate);
  }

  double MuIRheology::friction(const double I) const
  {
    // mu_s + dmu I / (I0 + I): the form without 1/I, finite at I = 0 and
    // tending to mu_s + dmu as I -> infinity.
    if (std::isinf(I))
      return static_friction + friction_increment;
    return static_friction + friction_increment * I / (reference_inertial + I);
  }

  double MuIRheology::friction_derivative(const double I) const
  {
    if (std::isinf(I))
      return 0.;
    const double s = reference_inertial + I;
    return friction_increment * reference_inertial / (s * s);
  }

  double MuIRheology::inertial_number(const double strain_rate,
                                      const double pressure) const
  {
    const double P = std::max(pressure, 0.);
    if (strain_rate <= 0.)
      return 0.;
    if (P <= 0.)
      return std::numeric_limits<double>::infinity();
    return strain_rate * grain_diameter / std::sqrt(P / density);
  }

  double MuIRheology::shear_stress(const double strain_rate,
                                   const double pressure) const
  {
    const double P = std::max(pressure, 0.);
    if (P <= 0.)
      return cohesion_without_pressure ? yield_stress : 0.;
    return yield_stress + friction(inertial_number(strain_rate, P)) * P;
  }

  ViscosityAndDerivatives MuIRheology::viscosity(const double strain_rate,
                                                 const double pressure) const
  {
    const double gd = std::max(strain_rate, minimum_strain_rate);
    const bool   strain_rate_floored = strain_rate < minimum_strain_rate;
    const double P                   = std::max(pressure, 0.);

    // Plastic viscosity eta_p = (tau_c + mu(I) P) / gd and its derivatives.
    // With dI/dgd = I/gd and dI/dP = -I/(2P):
    //   d eta_p / d gd = (mu'(I) I P / gd - (tau_c + mu P) / gd) / gd,
    //   d eta_p / d P  = (mu(I) - mu'(I) I / 2) / gd.
    const double tau_0
      = cohesion_without_pressure || P > 0. ? yield_stress : 0.;
    double eta_p      = tau_0 / gd;
    double deta_p_dgd = -tau_0 / (gd * gd), deta_p_dp = 0.;
    if (P > 0.)
    {
      const double I   = gd * grain_diameter / std::sqrt(P / density);
      const double mu  = friction(I);
      const double dmu = friction_derivative(I);
      eta_p            = (yield_stress + mu * P) / gd;
      deta_p_dgd       = (dmu * I * P / gd - (yield_stress + mu * P) / gd) / gd;
      deta_p_dp        = (mu - 0.5 * dmu * I) / gd;
    }
    if (strain_rate_floored)
      deta_p_dgd = 0.; // the floor makes eta independent of gamma_dot there

    ViscosityAndDerivatives result;
    switch (cap)
    {
      case Cap::minimum:
        if (eta_p >= maximum_viscosity)
        {
          result.viscosity = maximum_viscosity;
          result.capped    = true;
        }
        else if (eta_p <= minimum_viscosity)
        {
          result.viscosity = minimum_viscosity;
          result.floored   = true;
        }
        else
        {
          result.viscosity                  = eta_p;
          result.derivative_wrt_strain_rate = deta_p_dgd;
          result.derivative_wrt_pressure    = deta_p_dp;
        }
        break;
      case Cap::harmonic:
      {
        const double a     = eta_p + minimum_viscosity;
        result.viscosity   = 1. / (1. / a + 1. / maximum_viscosity);
        const double chain = result.viscosity * result.viscosity / (a * a);
        result.derivative_wrt_strain_rate = chain * deta_p_dgd;
        result.derivative_wrt_pressure    = chain * deta_p_dp;
        result.capped                     = eta_p >= maximum_viscosity;
        break;
      }
      case Cap::smooth:
      {
        // eta = a / sqrt(1 + (a / eta_max)^2) with a = max(eta_p, eta_min):
        // the 2-norm of (1/a, 1/eta_max) instead of Eq. 10's max norm, so
        // d eta / d a = (eta / a)^3 is continuous across the cap.
        result.floored   = eta_p <= minimum_viscosity;
        const double a   = result.floored ? minimum_viscosity : eta_p;
        const double r   = a / maximum_viscosity;
        result.viscosity = a / std::sqrt(1. + r * r);
        if (!result.floored)
        {
          const double ratio                = result.viscosity / a;
          const double chain                = ratio * ratio * ratio;
          result.derivative_wrt_strain_rate = chain * deta_p_dgd;
          result.derivative_wrt_pressure    = chain * deta_p_dp;
        }
        result.capped = eta_p >= maximum_viscosity;
        break;
      }
    }
    return result;
  }

  void MuIRheology::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;
    prm.declare_entry("Static friction",
                      "0.38",
                      Double(0.),
                      "mu_s of mu(I) = mu_s + dmu / (I0/I + 1) (Eq. 7); the "
                      "paper's value from Jop et al. (2006).");
    prm.declare_entry("Friction increment",
                      "0.26",
                      Double(0.),
                      "dmu = mu_2 - mu_s of Eq. 7.");
    prm.declare_entry("Reference inertial number",
                      "0.279",
                      Double(0.),
                      "I0 of Eq. 7 (> 0).");
    prm.declare_entry("Grain diameter",
                      "0.0333333333333333",
                      Double(0.),
                      "d in I = gamma_dot d / sqrt(P/rho) (Eq. 6); the paper "
                      "takes d = R0/30 (> 0). Replaced by 'Grain diameter "
                      "over R0' when that is set.");
    prm.declare_entry("Grain diameter over R0",
                      "",
                      Anything(),
                      "d / R0, as the paper gives the grain size of the "
                      "column (30 grains across R0: 0.0333333333333333); "
                      "only for a case with a column width R0 (column "
                      "collapse). Empty: 'Grain diameter' is used.");
    prm.declare_entry("Yield stress",
                      "0",
                      Double(0.),
                      "Cohesive yield stress tau_c of Eq. 8; in the units of "
                      "Table I (rho = g = 1) it equals the cohesive length "
                      "l_c = tau_c/(rho g) of Eq. 4. Replaced by 'Cohesive "
                      "length over H0' when that is set.");
    prm.declare_entry(
      "Cohesive length over H0",
      "",
      Anything(),
      "l_c / H0 with l_c = tau_c / (rho g) (Eq. 4): tau_c = (l_c/H0) H0 "
      "rho |g|, for a case with a column height H0 (column collapse). The "
      "paper's Fig. 4: 0.1; 0 is the dry column; Eq. 3 puts the threshold "
      "at H_c = 4 l_c / (sqrt(mu_s^2 + 1) - mu_s), i.e. l_c / H0 = 0.172 "
      "for mu_s = 0.38. Empty: 'Yield stress' is used.");
    prm.declare_entry("Maximum viscosity",
                      "100",
                      Double(0.),
                      "eta_max of Eq. 10, the regularisation cap (> 0); the "
                      "paper uses 100 and shows that the deposit does not "
                      "change above it.");
    prm.declare_entry("Minimum viscosity",
                      "0",
                      Anything(),
                      "Floor eta_min of the effective viscosity (>= 0), or "
                      "sqrt(d^3): the floor of the reference Basilisk code, "
                      "computed from the grain diameter d.");
    prm.declare_entry("Minimum strain rate",
                      "1e-12",
                      Double(0.),
                      "gamma_dot is floored at this value before "
                      "(tau_c + mu P)/gamma_dot is evaluated: the explicit "
                      "choice at gamma_dot = 0 (> 0).");
    prm.declare_entry("Viscosity cap",
                      "minimum",
                      Selection("minimum|harmonic|smooth"),
                      "minimum: eta = min(max(eta_p, eta_min), eta_max), the "
                      "paper's Eq. 10; harmonic: eta = 1/(1/(eta_p + eta_min) "
                      "+ 1/eta_max), smooth (continuous derivative), the "
                      "Bingham form (eta_min added, not a floor); smooth: "
                      "eta = a / sqrt(1 + (a/eta_max)^2), a = max(eta_p, "
                      "eta_min): Eq. 10 with the kink of its cap rounded "
                      "(within 1 % of it wherever a/eta_max is below 0.14 "
                      "or above 7), so that Newton-type iterations do not "
                      "stall where the material starts to yield (the "
                      "reference column at finest level 7). Material just "
                      "below yield creeps faster under it (eta_max/sqrt(2) "
                      "where eta_p = eta_max), which lowers a column's "
                      "stability threshold at eta_max = 100 by 1.5-6 %.");
    prm.declare_entry(
      "Strength without pressure",
      "cohesion",
      Selection("cohesion|none"),
      "What resists shear where the total pressure is not positive (P = "
      "max(p, 0) = 0). cohesion: the cohesive yield stress, eta_p = tau_c / "
      "gamma_dot (Eq. 8 as written); none: no plastic strength (eta_p = 0, "
      "the floor eta_min applies), as the reference Basilisk code of this "
      "case, which evaluates the rheology only where p > 0. Matters in "
      "tension, where a cohesive column starts to fail near its free "
      "surface.");
  }

  namespace
  {
    // An optional non-negative number ("" : not set).
    std::optional<double> optional_number(const dealii::ParameterHandler &prm,
                                          const std::string              &entry)
    {
      const std::string text = prm.get(entry);
      if (text.find_first_not_of(" \t") == std::string::npos)
        return std::nullopt;
      std::size_t end   = 0;
      double      value = 0.;
      try
      {
        value = std::stod(text, &end);
      }
      catch (...)
      {
        end = 0;
      }
      if (end == 0 || text.find_first_not_of(" \t", end) != std::string::npos)
        throw std::invalid_argument(entry + " = '" + text
                                    + "': must be a number (or empty)");
      require_non_negative(entry, value);
      return value;
    }
  } // namespace

  void MuIRheology::parse_parameters(const dealii::ParameterHandler &prm)
  {
    static_friction         = prm.get_double("Static friction");
    friction_increment      = prm.get_double("Friction increment");
    reference_inertial      = prm.get_double("Reference inertial number");
    grain_diameter          = prm.get_double("Grain diameter");
    grain_diameter_over_R0  = optional_number(prm, "Grain diameter over R0");
    yield_stress            = prm.get_double("Yield stress");
    cohesive_length_over_H0 = optional_number(prm, "Cohesive length over H0");
    maximum_viscosity       = prm.get_double("Maximum viscosity");
    const std::string floor = prm.get("Minimum viscosity");
    grain_scale_floor       = floor == "sqrt(d^3)";
    if (!grain_scale_floor)
    {
      if (std::strtod(floor.c_str(), nullptr) < 0.)
        throw std::invalid_argument(
          "Minimum viscosity = " + floor
          + ": must be >= 0; sqrt(d^3) selects the reference code's floor "
            "(a negative value no longer does)");
      const auto value = optional_number(prm, "Minimum viscosity");
      if (!value)
        throw std::invalid_argument(
          "Minimum viscosity = '': must be a number or sqrt(d^3)");
      minimum_viscosity = *value;
    }
    else
      minimum_viscosity = std::sqrt(std::pow(grain_diameter, 3));
    minimum_strain_rate        = prm.get_double("Minimum strain rate");
    const std::string cap_name = prm.get("Viscosity cap");
    cap                        = cap_name == "harmonic" ? Cap::harmonic
                                 : cap_name == "smooth" ? Cap::smooth
                                                        : Cap::minimum;
    cohesion_without_pressure
      = prm.get("Strength without pressure") == "cohesion";
    if (!has_relative_entries())
      check();
  }

  void MuIRheology::resolve_relative_entries(const double R0,
                                             const double H0,
                                             const double g)
  {
    if (grain_diameter_over_R0)
      grain_diameter = *grain_diameter_over_R0 * R0;
    if (cohesive_length_over_H0)
      yield_stress = *cohesive_length_over_H0 * H0 * density * g;
    if (grain_scale_floor)
      minimum_viscosity = std::sqrt(std::pow(grain_diameter, 3));
    check();
  }

  double strain_rate_from_double_contraction(const double D_colon_D)
  {
    return std::sqrt(2. * std::max(D_colon_D, 0.));
  }
} // namespace slump
