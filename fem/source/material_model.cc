#include <deal.II/base/parsed_function.h>

#include <slump/common/checks.h>
#include <slump/common/errors.h>
#include <slump/fem/material_model.h>

#include <cctype>
#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  void MaterialModel<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Material model");
    {
      prm.declare_entry(
        "Model",
        "newtonian",
        Patterns::Selection("newtonian|function|mu(I)"),
        "newtonian: constant viscosity; function: viscosity eta(x, t) given "
        "by the expression in the subsection 'Function'; mu(I): the paper's "
        "regularised cohesive mu(I) law (subsection 'mu(I)').");
      prm.declare_entry("Density",
                        "1",
                        Patterns::Double(0.),
                        "Density rho (> 0), in the units of the run (the "
                        "paper's Table I: rho = 1).");
      prm.enter_subsection("Newtonian");
      prm.declare_entry("Viscosity",
                        "1",
                        Patterns::Double(0.),
                        "Dynamic viscosity eta (> 0).");
      prm.leave_subsection();
      prm.enter_subsection("Function");
      Functions::ParsedFunction<dim>::declare_parameters(prm, 1);
      prm.set("Function expression", "1");
      prm.leave_subsection();
      prm.enter_subsection("mu(I)");
      slump::MuIRheology::declare_parameters(prm);
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }

  template <int dim>
  std::unique_ptr<MaterialModel<dim>>
  MaterialModel<dim>::create(ParameterHandler &prm)
  {
    std::unique_ptr<MaterialModel<dim>> model;
    prm.enter_subsection("Material model");
    const std::string name    = prm.get("Model");
    const double      density = prm.get_double("Density");
    try
    {
      slump::require_positive("Material model/Density", density);
      if (name == "newtonian")
      {
        prm.enter_subsection("Newtonian");
        const double eta = prm.get_double("Viscosity");
        prm.leave_subsection();
        slump::require_positive("Material model/Newtonian/Viscosity", eta);
        model = std::make_unique<NewtonianMaterial<dim>>(density, eta);
      }
      else if (name == "function")
      {
        prm.enter_subsection("Function");
        auto f = std::make_unique<Functions::ParsedFunction<dim>>(1);
        f->parse_parameters(prm);
        prm.leave_subsection();
        model = std::make_unique<FunctionViscosityMaterial<dim>>(density,
                                                                 std::move(f));
      }
      else
      {
        prm.leave_subsection();
        slump::MuIRheology law = parse_mu_i_law(prm);
        prm.enter_subsection("Material model");
        if (law.has_relative_entries())
          throw slump::BadInput(
            std::string("Material model/mu(I)/")
            + (law.grain_diameter_over_R0 ? "Grain diameter over R0"
                                          : "Cohesive length over H0")
            + ": only a case with a column (Problem = column collapse) "
              "knows R0 and H0; give Grain diameter and Yield stress");
        model = std::make_unique<MuIMaterial<dim>>(law);
      }
    }
    catch (const std::invalid_argument &e)
    {
      throw slump::BadInput(e.what());
    }
    prm.leave_subsection();
    return model;
  }

  slump::MuIRheology parse_mu_i_law(ParameterHandler &prm)
  {
    slump::MuIRheology law;
    prm.enter_subsection("Material model");
    law.density = prm.get_double("Density");
    prm.enter_subsection("mu(I)");
    try
    {
      law.parse_parameters(prm);
    }
    catch (const std::invalid_argument &e)
    {
      // Messages about one entry start with its name ("Minimum viscosity
      // = -1: ..."), those of MuIRheology::check() with the quantity.
      const std::string what = e.what();
      throw slump::BadInput("Material model/mu(I)"
                            + std::string(std::isupper(what[0]) ? "/" : ": ")
                            + what);
    }
    prm.leave_subsection();
    prm.leave_subsection();
    return law;
  }

  template <int dim>
  NewtonianMaterial<dim>::NewtonianMaterial(const double density,
                                            const double viscosity)
      : rho(density)
      , eta(viscosity)
  {
  }

  template <int dim>
  void NewtonianMaterial<dim>::evaluate(const MaterialInputs<dim> &in,
                                        MaterialOutputs           &out) const
  {
    for (unsigned int q = 0; q < in.size(); ++q)
    {
      out.density[q]                          = rho;
      out.viscosity[q]                        = eta;
      out.viscosity_derivative_strain_rate[q] = 0.;
      out.viscosity_derivative_pressure[q]    = 0.;
      out.inertial_number[q]                  = 0.;
    }
  }

  template <int dim>
  FunctionViscosityMaterial<dim>::FunctionViscosityMaterial(
    const double                           density,
    std::unique_ptr<dealii::Function<dim>> viscosity)
      : rho(density)
      , eta(std::move(viscosity))
  {
  }

  template <int dim>
  void FunctionViscosityMaterial<dim>::evaluate(const MaterialInputs<dim> &in,
                                                MaterialOutputs &out) const
  {
    eta->set_time(in.time);
    for (unsigned int q = 0; q < in.size(); ++q)
    {
      out.density[q]   = rho;
      out.viscosity[q] = eta->value(in.position[q]);
      if (!(out.viscosity[q] > 0.))
        throw slump::BadInput(
          "Material model/Function/Function expression: the viscosity "
          "must be positive, got "
          + std::to_string(out.viscosity[q]));
      out.viscosity_derivative_strain_rate[q] = 0.;
      out.viscosity_derivative_pressure[q]    = 0.;
      out.inertial_number[q]                  = 0.;
    }
  }

  template <int dim>
  MuIMaterial<dim>::MuIMaterial(const slump::MuIRheology &rheology)
      : law(rheology)
  {
  }

  template <int dim>
  void MuIMaterial<dim>::evaluate(const MaterialInputs<dim> &in,
                                  MaterialOutputs           &out) const
  {
    for (unsigned int q = 0; q < in.size(); ++q)
    {
      // gamma_dot = sqrt(2 D:D): du/dy in simple shear.
      const double gamma_dot = slump::strain_rate_from_double_contraction(
        in.strain_rate[q] * in.strain_rate[q]);
      const auto v     = law.viscosity(gamma_dot, in.pressure[q]);
      out.density[q]   = law.density;
      out.viscosity[q] = v.viscosity;
      out.viscosity_derivative_strain_rate[q] = v.derivative_wrt_strain_rate;
      out.viscosity_derivative_pressure[q]    = v.derivative_wrt_pressure;
      const double I         = law.inertial_number(gamma_dot, in.pressure[q]);
      out.inertial_number[q] = std::isfinite(I) ? I : 0.;
    }
  }

  template class MaterialModel<2>;
  template class MaterialModel<3>;
  template class NewtonianMaterial<2>;
  template class NewtonianMaterial<3>;
  template class FunctionViscosityMaterial<2>;
  template class FunctionViscosityMaterial<3>;
  template class MuIMaterial<2>;
  template class MuIMaterial<3>;
} // namespace slump::fem
