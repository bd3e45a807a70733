#pragma once

// The regularised cohesive mu(I) rheology of the paper (Eqs. 6-10).
//
// Conventions (those of the mu(I) literature, Jop et al. 2006; shared by
// both solvers and the tests):
//   D          = (grad u + grad u^T) / 2,
//   gamma_dot  = sqrt(2 D:D)                (= du/dy in simple shear),
//   P          = max(p, 0)                  (the clipped total pressure),
//   I          = gamma_dot d / sqrt(P / rho),
//   mu(I)      = mu_s + dmu / (I0 / I + 1),
//   eta_plastic= (tau_c + mu(I) P) / gamma_dot,
// and the effective viscosity is eta_plastic floored at eta_min and capped
// at eta_max, either by the paper's min() (Eq. 10), by the smooth harmonic
// cap eta = 1 / (1 / (eta_plastic + eta_min) + 1 / eta_max) that ASPECT's
// Drucker-Prager model uses (continuous derivative, and the Bingham law
// for eta_min = the Bingham viscosity), or by Eq. 10 with the kink of its
// cap rounded: with a = max(eta_plastic, eta_min),
//   eta = a / sqrt(1 + (a / eta_max)^2),
// 1 / eta the 2-norm of (1 / a, 1 / eta_max) where Eq. 10 takes the larger
// of the two. Its derivative is continuous where the material starts to
// yield, which a Newton-type iteration needs on fine meshes: the kink of
// min() makes its line search stall at the onset of a collapse. The price
// is a softer material just below yield (eta_max / sqrt(2) where
// eta_plastic = eta_max), which a stability verdict decided by creep feels.
//
// With these conventions the deviatoric stress tau = 2 eta D has the
// invariant |tau| = sqrt(tau:tau / 2) = eta gamma_dot = tau_c + mu(I) P
// wherever the viscosity is neither capped nor floored.
//
// Where p <= 0 the law as written keeps the cohesive part, eta_plastic =
// tau_c / gamma_dot; the reference code (a Basilisk example of this case)
// evaluates the rheology only where p > 0 and gives such points no plastic
// strength. Both are offered (`cohesion_without_pressure`).
//
// At gamma_dot = 0 the plastic viscosity is undefined; the choice is
// explicit: the strain rate is floored at `minimum_strain_rate` (> 0) before
// eta_plastic is evaluated, which returns the cap eta_max whenever
// tau_c + mu P > 0.

#include <deal.II/base/parameter_handler.h>

#include <optional>

namespace slump
{
  /// Value of the effective viscosity and its partial derivatives, for a
  /// Newton linearisation of 2 eta(gamma_dot, p) D(u).
  struct ViscosityAndDerivatives
  {
    double viscosity                  = 0.;
    double derivative_wrt_strain_rate = 0.;    // d eta / d gamma_dot
    double derivative_wrt_pressure    = 0.;    // d eta / d p
    bool   capped                     = false; // hard cap active (rigid zone)
    bool   floored                    = false; // floor eta_min active
  };

  class MuIRheology
  {
  public:
    enum class Cap
    {
      minimum,  // eta = min(max(eta_plastic, eta_min), eta_max), Eq. 10
      harmonic, // eta = 1 / (1/(eta_plastic + eta_min) + 1/eta_max)
      smooth,   // eta = a / sqrt(1 + (a/eta_max)^2), a = max(eta_p, eta_min)
    };

    /// Parameters in the non-dimensional units of the caller (the paper's
    /// Table I for the continuum column: rho = g = R0 = 1).
    double static_friction     = 0.38;  // mu_s
    double friction_increment  = 0.26;  // dmu = mu_2 - mu_s
    double reference_inertial  = 0.279; // I0
    double grain_diameter      = 1. / 30.;
    double density             = 1.;
    double yield_stress        = 0.;    // tau_c
    double maximum_viscosity   = 100.;  // eta_max
    double minimum_viscosity   = 0.;    // eta_min (floor)
    double minimum_strain_rate = 1e-12; // floor of gamma_dot at 0
    Cap    cap                 = Cap::minimum;
    /// Where p <= 0 (P = 0): true keeps the cohesive strength,
    /// eta_plastic = tau_c / gamma_dot (Eq. 8 as written); false gives no
    /// plastic strength there (eta_plastic = 0, so the floor eta_min
    /// applies), as the reference code, which evaluates the rheology only
    /// where p > 0.
    bool cohesion_without_pressure = true;

    MuIRheology() = default;

    /// Check every parameter, throwing std::invalid_argument naming the
    /// offending one (mu_s < 0, eta_max <= 0, ...).
    void check() const;

    /// mu(I) of Eq. 7.
    double friction(double inertial_number) const;

    /// d mu / d I.
    double friction_derivative(double inertial_number) const;

    /// I = gamma_dot d / sqrt(P / rho), with P = max(p, 0); +infinity when
    /// P = 0 and gamma_dot > 0, 0 when gamma_dot = 0.
    double inertial_number(double strain_rate, double pressure) const;

    /// Unregularised stress invariant tau_c + mu(I) P (the yield criterion).
    double shear_stress(double strain_rate, double pressure) const;

    /// The effective viscosity of Eq. 10 and its derivatives.
    ViscosityAndDerivatives viscosity(double strain_rate,
                                      double pressure) const;

    /// The one schema of the law in every case: its entries in the current
    /// subsection of prm (the subsection "mu(I)" of "Material model").
    /// Besides the absolute grain diameter and yield stress, a case that
    /// knows the column's width R0 and height H0 accepts them as the paper
    /// gives them: "Grain diameter over R0" (d = (d/R0) R0) and "Cohesive
    /// length over H0" (tau_c = (l_c/H0) H0 rho |g|, Eq. 4); set, they
    /// replace "Grain diameter" and "Yield stress". "Minimum viscosity" is
    /// a number or sqrt(d^3), the reference code's floor.
    static void declare_parameters(dealii::ParameterHandler &prm);

    /// Read the entries (the density is the caller's, set before). Throws
    /// std::invalid_argument naming the entry for a bad value. Without
    /// relative entries the law is checked at once; with them, once
    /// resolve_relative_entries() has given the lengths.
    void parse_parameters(const dealii::ParameterHandler &prm);

    /// The relative entries as read (empty: not set).
    std::optional<double> grain_diameter_over_R0;
    std::optional<double> cohesive_length_over_H0;

    bool has_relative_entries() const
    {
      return grain_diameter_over_R0 || cohesive_length_over_H0;
    }

    /// Turn the relative entries into d and tau_c for a column of width
    /// @p R0 and height @p H0 under gravity @p g (and the floor sqrt(d^3)
    /// into a number), then check() the law.
    void resolve_relative_entries(double R0, double H0, double g);

  private:
    /// "Minimum viscosity = sqrt(d^3)".
    bool grain_scale_floor = false;
  };

  /// gamma_dot = sqrt(2 D:D) from the components of a symmetric tensor D
  /// given as D:D (helper for callers that already hold the contraction).
  double strain_rate_from_double_contraction(double D_colon_D);
} // namespace slump
