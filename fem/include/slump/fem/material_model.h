#pragma once

// The material model interface of the continuum solver: density and
// effective viscosity (with its derivatives for a Newton linearisation) at
// a batch of points, usually the quadrature points of one cell.
//
// The solver only sees this interface, so that a two-phase blend (granular
// material and air weighted by a level-set indicator, TwoPhaseMaterial)
// plugs in as another MaterialModel without touching the assembly. The
// inputs carry an optional phase indicator for that purpose.
//
// Models provided here:
//   newtonian  constant density and viscosity;
//   function   a viscosity eta(x, t) given as an expression (manufactured
//              solutions with variable viscosity);
//   mu(I)      the paper's regularised cohesive mu(I) law (slump::MuIRheology
//              from common): eta = min((tau_c + mu(I) P)/gamma_dot, eta_max),
//              P = max(p, 0), gamma_dot = sqrt(2 D:D).

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/parsed_function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <slump/common/mu_i_rheology.h>

#include <memory>
#include <vector>

namespace slump::fem
{
  template <int dim> struct MaterialInputs
  {
    explicit MaterialInputs(const unsigned int n_points = 0)
    {
      resize(n_points);
    }
    void resize(const unsigned int n)
    {
      position.resize(n);
      pressure.resize(n);
      strain_rate.resize(n);
      phase.assign(n, 1.);
    }
    unsigned int size() const
    {
      return position.size();
    }

    std::vector<dealii::Point<dim>>              position;
    std::vector<double>                          pressure; // total pressure p
    std::vector<dealii::SymmetricTensor<2, dim>> strain_rate; // D(u)
    std::vector<double> phase; // 1 = this material (for blends)
    double              time = 0.;
  };

  struct MaterialOutputs
  {
    explicit MaterialOutputs(const unsigned int n_points = 0)
    {
      resize(n_points);
    }
    void resize(const unsigned int n)
    {
      density.assign(n, 0.);
      viscosity.assign(n, 0.);
      viscosity_derivative_strain_rate.assign(n, 0.);
      viscosity_derivative_pressure.assign(n, 0.);
      inertial_number.assign(n, 0.);
    }

    std::vector<double> density;
    std::vector<double> viscosity;
    /// d eta / d gamma_dot with gamma_dot = sqrt(2 D:D).
    std::vector<double> viscosity_derivative_strain_rate;
    /// d eta / d p.
    std::vector<double> viscosity_derivative_pressure;
    /// I = gamma_dot d / sqrt(P/rho) for granular models, 0 otherwise
    /// (output only).
    std::vector<double> inertial_number;
  };

  template <int dim> class MaterialModel
  {
  public:
    virtual ~MaterialModel() = default;

    virtual void evaluate(const MaterialInputs<dim> &in,
                          MaterialOutputs           &out) const = 0;

    /// Whether the viscosity depends on the solution (a nonlinear problem).
    virtual bool is_nonlinear() const = 0;

    /// Declare the subsection "Material model" with every model's entries.
    static void declare_parameters(dealii::ParameterHandler &prm);

    /// Create the model selected in "Material model/Model". The mu(I) law
    /// must give its grain diameter and yield stress as absolute values
    /// here (its entries relative to a column need a column case).
    static std::unique_ptr<MaterialModel<dim>>
    create(dealii::ParameterHandler &prm);
  };

  /// The mu(I) law of "Material model/mu(I)" with "Material model/Density"
  /// (the one schema of the law, slump::MuIRheology's). Its entries
  /// relative to a column (d/R0, l_c/H0) are left for the caller to resolve
  /// (MuIRheology::resolve_relative_entries()). Throws BadInput naming the
  /// entry.
  slump::MuIRheology parse_mu_i_law(dealii::ParameterHandler &prm);

  template <int dim> class NewtonianMaterial : public MaterialModel<dim>
  {
  public:
    NewtonianMaterial(double density, double viscosity);
    void evaluate(const MaterialInputs<dim> &in,
                  MaterialOutputs           &out) const override;
    bool is_nonlinear() const override
    {
      return false;
    }

  private:
    double rho, eta;
  };

  /// Viscosity eta(x, t) from an expression; constant density.
  template <int dim> class FunctionViscosityMaterial : public MaterialModel<dim>
  {
  public:
    FunctionViscosityMaterial(double                                 density,
                              std::unique_ptr<dealii::Function<dim>> viscosity);
    void evaluate(const MaterialInputs<dim> &in,
                  MaterialOutputs           &out) const override;
    bool is_nonlinear() const override
    {
      return false;
    }

  private:
    double                                 rho;
    std::unique_ptr<dealii::Function<dim>> eta;
  };

  /// The regularised cohesive mu(I) law of common/.
  template <int dim> class MuIMaterial : public MaterialModel<dim>
  {
  public:
    explicit MuIMaterial(const slump::MuIRheology &rheology);
    void evaluate(const MaterialInputs<dim> &in,
                  MaterialOutputs           &out) const override;
    bool is_nonlinear() const override
    {
      return true;
    }
    const slump::MuIRheology &rheology() const
    {
      return law;
    }

  private:
    slump::MuIRheology law;
  };
} // namespace slump::fem
