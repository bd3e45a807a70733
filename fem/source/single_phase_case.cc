#include <deal.II/base/mpi.h>

#include <slump/fem/continuum_problem.h>
#include <slump/fem/functions.h>
#include <slump/fem/single_phase_case.h>

#include <cmath>
#include <iostream>
#include <limits>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  SinglePhaseCase<dim>::SinglePhaseCase()
      : initial_velocity(dim)
      , initial_pressure(1)
      , exact_velocity(dim)
      , exact_pressure(1)
  {
  }

  template <int dim>
  void SinglePhaseCase<dim>::declare_parameters(ParameterHandler &prm)
  {
    GeometryParameters::declare_parameters(prm);
    MaterialModel<dim>::declare_parameters(prm);
    ProfileParameters::declare_parameters(prm);

    prm.enter_subsection("Initial conditions");
    prm.enter_subsection("Velocity");
    Functions::ParsedFunction<dim>::declare_parameters(prm, dim);
    prm.leave_subsection();
    prm.enter_subsection("Pressure");
    Functions::ParsedFunction<dim>::declare_parameters(prm, 1);
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Exact solution");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Compare the solution with the exact velocity and "
                      "pressure below (L2 / H1 errors in summary.json and "
                      "convergence.csv, exact columns in profile.csv).");
    prm.enter_subsection("Velocity");
    Functions::ParsedFunction<dim>::declare_parameters(prm, dim);
    prm.leave_subsection();
    prm.enter_subsection("Pressure");
    Functions::ParsedFunction<dim>::declare_parameters(prm, 1);
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Verification");
    prm.declare_entry("Refinement cycles",
                      "1",
                      Patterns::Integer(1, 8),
                      "Solve on this many meshes, each refined globally once "
                      "more than the previous (a convergence study; errors "
                      "and rates in convergence.csv; no checkpoints).");
    prm.declare_entry("Stability velocity threshold",
                      "0.01",
                      Patterns::Double(0.),
                      "\"stable\" in summary.json: max |u| at the end below "
                      "this (the paper's 1e-2 sqrt(g R0); well above the "
                      "creep ~ stress / eta_max of the regularised law).");
    prm.leave_subsection();
  }

  template <int dim>
  void SinglePhaseCase<dim>::parse_parameters(ParameterHandler &prm)
  {
    geometry.parse_parameters(prm, dim);
    material = MaterialModel<dim>::create(prm);
    profile.parse_parameters(prm, dim);

    prm.enter_subsection("Initial conditions");
    prm.enter_subsection("Velocity");
    initial_velocity.parse_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Pressure");
    initial_pressure.parse_parameters(prm);
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Exact solution");
    have_exact = prm.get_bool("Enabled");
    prm.enter_subsection("Velocity");
    exact_velocity.parse_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Pressure");
    exact_pressure.parse_parameters(prm);
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Verification");
    refinement_cycles   = prm.get_integer("Refinement cycles");
    stability_threshold = prm.get_double("Stability velocity threshold");
    prm.leave_subsection();
  }

  template <int dim>
  void SinglePhaseCase<dim>::create_coarse_mesh(
    parallel::distributed::Triangulation<dim> &tria)
  {
    geometry.create_coarse_mesh(tria);
  }

  template <int dim> double SinglePhaseCase<dim>::estimated_cells() const
  {
    // The box, refined globally.
    double cells = 1.;
    for (const unsigned int r : geometry.repetitions)
      cells *= r;
    return cells * std::pow(2., double(dim * geometry.global_refinements));
  }

  template <int dim>
  std::string SinglePhaseCase<dim>::resolution_entries() const
  {
    return "Geometry/Global refinements = "
           + std::to_string(geometry.global_refinements);
  }

  template <int dim>
  void SinglePhaseCase<dim>::set_initial_state(const unsigned int cycle)
  {
    auto &tria = this->driver().get_triangulation();
    tria.refine_global(cycle == 0 ? geometry.global_refinements : 1);
    auto &flow = this->driver().get_flow();
    flow.setup_dofs(0.);
    VelocityPressureFunction<dim> initial(&initial_velocity,
                                          &initial_pressure,
                                          0.);
    flow.set_initial_state(initial);
  }

  template <int dim>
  void SinglePhaseCase<dim>::end_cycle(const unsigned int cycle)
  {
    if (!have_exact)
      return;
    const auto                   &flow = this->driver().get_flow();
    const auto                   &tria = this->driver().get_triangulation();
    const auto                   &run  = this->driver().run_context();
    const double                  t    = this->driver().time();
    VelocityPressureFunction<dim> exact(&exact_velocity, &exact_pressure, t);
    errors   = compute_errors(flow, exact);
    double h = std::numeric_limits<double>::max();
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        h = std::min(h, cell->diameter());
    h = Utilities::MPI::min(h, tria.get_communicator());
    table.add_value("cycle", cycle);
    table.add_value("cells", tria.n_global_active_cells());
    table.add_value("dofs", flow.n_dofs());
    table.add_value("u_L2", errors.velocity_L2);
    table.add_value("u_H1", errors.velocity_H1);
    table.add_value("p_L2", errors.pressure_L2);
    if (!run.is_root())
      return;
    if (cycle == 0)
      convergence.open(run.output_file("convergence.csv"),
                       {"cycle",
                        "cells",
                        "dofs",
                        "h",
                        "velocity_L2",
                        "velocity_H1",
                        "pressure_L2"});
    convergence.write_row({double(cycle),
                           double(tria.n_global_active_cells()),
                           double(flow.n_dofs()),
                           h,
                           errors.velocity_L2,
                           errors.velocity_H1,
                           errors.pressure_L2});
  }

  template <int dim> void SinglePhaseCase<dim>::finish()
  {
    const auto  &flow = this->driver().get_flow();
    const auto  &run  = this->driver().run_context();
    const double t    = this->driver().time();
    if (have_exact)
    {
      for (const char *c : {"u_L2", "u_H1", "p_L2"})
      {
        table.set_scientific(c, true);
        table.set_precision(c, 3);
        if (refinement_cycles > 1)
          table.evaluate_convergence_rates(
            c, ConvergenceTable::reduction_rate_log2);
      }
      if (run.is_root())
        table.write_text(std::cout);
    }
    if (!profile.start.empty())
    {
      Point<dim> a, b;
      for (unsigned int d = 0; d < dim; ++d)
        a[d] = profile.start[d], b[d] = profile.end[d];
      const auto samples = sample_line(flow, a, b, profile.points, t);
      if (run.is_root())
      {
        VelocityPressureFunction<dim> exact(&exact_velocity,
                                            &exact_pressure,
                                            t);
        write_profile<dim>(run.output_file("profile.csv"),
                           samples,
                           have_exact ? &exact : nullptr,
                           t);
      }
    }
    final_max_velocity = flow.max_velocity();
  }

  template <int dim> bool SinglePhaseCase<dim>::stable() const
  {
    return final_max_velocity < stability_threshold;
  }

  template <int dim>
  void SinglePhaseCase<dim>::fill_summary(slump::Summary &summary) const
  {
    if (!have_exact)
      return;
    summary.set("velocity_L2_error", errors.velocity_L2);
    summary.set("velocity_H1_error", errors.velocity_H1);
    summary.set("pressure_L2_error", errors.pressure_L2);
    summary.set("velocity_L2_norm", errors.velocity_L2_exact);
    summary.set("pressure_L2_norm", errors.pressure_L2_exact);
  }

  template class SinglePhaseCase<2>;
  template class SinglePhaseCase<3>;
} // namespace slump::fem
