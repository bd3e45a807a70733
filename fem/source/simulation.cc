#include <deal.II/base/convergence_table.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <slump/common/application.h>
#include <slump/common/run_io.h>
#include <slump/common/summary_json.h>
#include <slump/fem/functions.h>
#include <slump/fem/simulation.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  unsigned int read_dimension(const std::string &parameter_file)
  {
    ParameterHandler prm;
    prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3));
    try
    {
      prm.parse_input(parameter_file, "", /*skip_undefined=*/true);
      return prm.get_integer("Dimension");
    }
    catch (...)
    {
      return 2;
    }
  }

  template <int dim>
  void Simulation<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Dimension",
                      "2",
                      Patterns::Integer(2, 3),
                      "Space dimension (2: the paper's plane flows; 3: the "
                      "same solver in 3-D). Function expressions use the "
                      "variables x,y,t in 2-D and x,y,z,t in 3-D.");
    prm.declare_entry("Case name",
                      "fem",
                      Patterns::Anything(),
                      "Name of the run, written as \"case\" to summary.json.");
    GeometryParameters::declare_parameters(prm);
    BoundaryConditions<dim>::declare_parameters(prm);
    MaterialModel<dim>::declare_parameters(prm);
    Equations<dim>::declare_parameters(prm);
    TimeSteppingParameters::declare_parameters(prm);
    NonlinearSolverParameters::declare_parameters(prm);
    LinearSolverParameters::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);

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
                      "and rates in convergence.csv).");
    prm.declare_entry("Stability velocity threshold",
                      "0.01",
                      Patterns::Double(0.),
                      "\"stable\" in summary.json: max |u| at the end below "
                      "this (the paper's 1e-2 sqrt(g R0); well above the "
                      "creep ~ stress / eta_max of the regularised law).");
    prm.leave_subsection();
  }

  template <int dim>
  Simulation<dim>::Simulation(ParameterHandler &prm)
      : comm(MPI_COMM_WORLD)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      // No communicator: TimerOutput would otherwise synchronise (and warn)
      // in its destructor while an error unwinds the stack; the statistics
      // over ranks are printed explicitly at the end of a run.
      , timer(pcout, TimerOutput::never, TimerOutput::wall_times)
      , initial_velocity(dim)
      , initial_pressure(1)
      , exact_velocity(dim)
      , exact_pressure(1)
      , triangulation(MPI_COMM_WORLD)
  {
    case_name = prm.get("Case name");
    geometry.parse_parameters(prm, dim);
    boundary.parse_parameters(prm);
    material = MaterialModel<dim>::create(prm);
    equations.parse_parameters(prm);
    time_stepping.parse_parameters(prm);
    nonlinear.parse_parameters(prm);
    linear.parse_parameters(prm);
    output.parse_parameters(prm, dim);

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

  template <int dim> void Simulation<dim>::run()
  {
    const Timer        wall;
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);

    // The output directory: checked on rank 0, the verdict shared so that
    // every rank stops together.
    prepare_output_directory_on_all_ranks(comm,
                                          output.directory,
                                          "Output/Directory");
    const std::string dir = output.directory + "/";

    geometry.create_coarse_mesh(triangulation);
    boundary.check_and_connect(triangulation);
    boundary.add_periodicity(triangulation);
    triangulation.refine_global(geometry.global_refinements);

    slump::CsvWriter series, iterations, convergence;
    if (rank == 0)
    {
      series.open(dir + "time_series.csv",
                  {"cycle",
                   "step",
                   "time",
                   "dt",
                   "nonlinear_iterations",
                   "linear_iterations",
                   "initial_residual",
                   "final_residual",
                   "max_velocity",
                   "kinetic_energy",
                   "assembly_s",
                   "solve_s",
                   "cells",
                   "dofs"});
      iterations.open(dir + "nonlinear.csv",
                      {"cycle",
                       "step",
                       "iteration",
                       "residual",
                       "newton",
                       "step_length",
                       "linear_iterations",
                       "linear_tolerance",
                       "preconditioner_rebuilt",
                       "linear_setup_s",
                       "linear_solve_s"});
      if (have_exact)
        convergence.open(dir + "convergence.csv",
                         {"cycle",
                          "cells",
                          "dofs",
                          "h",
                          "velocity_L2",
                          "velocity_H1",
                          "pressure_L2"});
    }
    slump::ProgressReporter progress(time_stepping.end_time,
                                     5.,
                                     rank == 0 ? &std::cout : nullptr);
    FieldWriter<dim>        fields(output.directory);
    ConvergenceTable        table;

    std::unique_ptr<NavierStokesSolver<dim>> solver;
    unsigned long total_steps = 0, total_nonlinear = 0, total_linear = 0;
    double        t = 0., total_assembly = 0., total_solve = 0.;
    double        final_residual = 0.;
    ErrorNorms    errors;
    bool          all_converged = true;

    for (unsigned int cycle = 0; cycle < refinement_cycles; ++cycle)
    {
      if (cycle > 0)
        triangulation.refine_global(1);
      solver = std::make_unique<NavierStokesSolver<dim>>(triangulation,
                                                         *material,
                                                         boundary,
                                                         equations,
                                                         nonlinear,
                                                         linear,
                                                         timer);
      solver->setup_dofs(0.);
      pcout << "cycle " << cycle << ": "
            << triangulation.n_global_active_cells() << " cells, "
            << solver->n_dofs() << " dofs, " << n_ranks << " MPI rank(s)"
            << std::endl;
      {
        VelocityPressureFunction<dim> initial(&initial_velocity,
                                              &initial_pressure,
                                              0.);
        solver->set_initial_state(initial);
      }

      auto record = [&](const unsigned long             step,
                        const NonlinearSolveStatistics &s,
                        const double                    time,
                        const double                    dt)
      {
        total_nonlinear += s.nonlinear_iterations;
        total_linear += s.linear_iterations;
        total_assembly += s.assembly_time;
        total_solve += s.solve_time;
        final_residual = s.final_residual;
        all_converged  = all_converged && s.converged;
        if (rank != 0)
          return;
        for (const auto &h : s.history)
          iterations.write_row({double(cycle),
                                double(step),
                                double(h.iteration),
                                h.residual,
                                h.newton ? 1. : 0.,
                                h.step_length,
                                double(h.linear_iterations),
                                h.linear_tolerance,
                                h.rebuilt ? 1. : 0.,
                                h.linear_setup_s,
                                h.linear_solve_s});
      };

      t                        = 0.;
      unsigned long step       = 0;
      const bool    last_cycle = cycle + 1 == refinement_cycles;
      if (time_stepping.mode == TimeSteppingParameters::Mode::steady)
      {
        const auto s = solver->solve(TimeDiscretisation::steady_state());
        solver->normalise_pressure();
        record(1, s, 0., 0.);
        step              = 1;
        const double umax = solver->max_velocity();
        const double ek   = solver->kinetic_energy();
        if (rank == 0)
          series.write_row({double(cycle),
                            1.,
                            0.,
                            0.,
                            double(s.nonlinear_iterations),
                            double(s.linear_iterations),
                            s.initial_residual,
                            s.final_residual,
                            umax,
                            ek,
                            s.assembly_time,
                            s.solve_time,
                            double(triangulation.n_global_active_cells()),
                            double(solver->n_dofs())});
      }
      else
      {
        if (last_cycle && output.write_fields)
          fields.write(*solver, 0., "initial");
        double dt_old = 0.;
        while (t < time_stepping.end_time * (1. - 1e-12)
               && step < time_stepping.maximum_steps)
        {
          double dt = time_stepping.initial_time_step;
          if (step > 0)
            dt = std::min({time_stepping.maximum_time_step,
                           solver->cfl_time_step(time_stepping.cfl),
                           time_stepping.maximum_growth * dt_old});
          dt = std::min(dt, time_stepping.end_time - t);
          const unsigned int order
            = (step == 0 || time_stepping.order == 1) ? 1 : 2;
          const auto td = TimeDiscretisation::bdf(order,
                                                  t + dt,
                                                  dt,
                                                  order == 2 ? dt_old : 0.);
          solver->extrapolate(dt, order == 2 ? dt_old : 0., t + dt);
          const auto s = solver->solve(td);
          solver->normalise_pressure();
          const double change = solver->max_velocity_change();
          solver->advance();
          t += dt;
          ++step;
          dt_old = dt;
          record(step, s, t, dt);
          const double umax = solver->max_velocity();
          const double ek   = solver->kinetic_energy();
          if (rank == 0)
            series.write_row({double(cycle),
                              double(step),
                              t,
                              dt,
                              double(s.nonlinear_iterations),
                              double(s.linear_iterations),
                              s.initial_residual,
                              s.final_residual,
                              umax,
                              ek,
                              s.assembly_time,
                              s.solve_time,
                              double(triangulation.n_global_active_cells()),
                              double(solver->n_dofs())});
          std::ostringstream extra;
          extra << "max|u| " << std::setprecision(4) << umax
                << ", nonlinear its " << s.nonlinear_iterations;
          progress.update(t, step, dt, false, extra.str());
          if (last_cycle && output.write_fields && output.interval > 0
              && step % output.interval == 0)
            fields.write(*solver, t, "step");
          if (time_stepping.steady_tolerance > 0.
              && change / (dt * std::max(umax, 1e-12))
                   < time_stepping.steady_tolerance)
          {
            pcout << "steady state reached at t = " << t << " (step " << step
                  << ")" << std::endl;
            break;
          }
        }
        progress.update(t, step, dt_old, true);
      }
      total_steps += step;

      if (have_exact)
      {
        VelocityPressureFunction<dim> exact(&exact_velocity,
                                            &exact_pressure,
                                            t);
        errors   = compute_errors(*solver, exact);
        double h = std::numeric_limits<double>::max();
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            h = std::min(h, cell->diameter());
        h = Utilities::MPI::min(h, comm);
        table.add_value("cycle", cycle);
        table.add_value("cells", triangulation.n_global_active_cells());
        table.add_value("dofs", solver->n_dofs());
        table.add_value("u_L2", errors.velocity_L2);
        table.add_value("u_H1", errors.velocity_H1);
        table.add_value("p_L2", errors.pressure_L2);
        if (rank == 0)
          convergence.write_row({double(cycle),
                                 double(triangulation.n_global_active_cells()),
                                 double(solver->n_dofs()),
                                 h,
                                 errors.velocity_L2,
                                 errors.velocity_H1,
                                 errors.pressure_L2});
      }
    }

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
      if (rank == 0)
        table.write_text(std::cout);
    }

    // Final state: fields, profile, summary.
    if (output.write_fields)
      fields.write(*solver, t, "final");
    if (!output.profile_start.empty())
    {
      Point<dim> a, b;
      for (unsigned int d = 0; d < dim; ++d)
        a[d] = output.profile_start[d], b[d] = output.profile_end[d];
      const auto samples = sample_line(*solver, a, b, output.profile_points, t);
      if (rank == 0)
      {
        VelocityPressureFunction<dim> exact(&exact_velocity,
                                            &exact_pressure,
                                            t);
        write_profile<dim>(dir + "profile.csv",
                           samples,
                           have_exact ? &exact : nullptr,
                           t);
      }
    }

    const double umax = solver->max_velocity();
    const double ek   = solver->kinetic_energy();
    if (rank == 0)
    {
      slump::Summary              summary;
      const std::optional<double> none;
      summary.set("case", case_name);
      summary.set("stable", umax < stability_threshold);
      summary.set("t_end", t);
      summary.set("wall_time_s", wall.wall_time());
      summary.set("n_steps", total_steps);
      // Column measures of design.md do not apply to these single-phase
      // runs: null.
      for (const char *key : {"runout_initial",
                              "runout_final",
                              "height_final",
                              "max_displacement",
                              "granular_area_initial",
                              "granular_area_final",
                              "rupture_angle_deg"})
        summary.set(key, none);
      summary.set("max_cells",
                  (unsigned long)triangulation.n_global_active_cells());
      summary.set("dimension", dim);
      summary.set("mpi_ranks", int(n_ranks));
      summary.set("n_dofs", (unsigned long)solver->n_dofs());
      summary.set("linear_solver",
                  linear.type == LinearSolverParameters::Type::direct
                    ? linear.direct_package
                    : std::string("fgmres"));
      summary.set("nonlinear_method",
                  nonlinear.method == NonlinearSolverParameters::Method::newton
                    ? "newton"
                    : "picard");
      summary.set("nonlinear_iterations", total_nonlinear);
      summary.set("linear_iterations", total_linear);
      summary.set("nonlinear_converged", all_converged);
      summary.set("final_residual", final_residual);
      summary.set("assembly_time_s", total_assembly);
      summary.set("solve_time_s", total_solve);
      summary.set("max_velocity", umax);
      summary.set("kinetic_energy", ek);
      if (have_exact)
      {
        summary.set("velocity_L2_error", errors.velocity_L2);
        summary.set("velocity_H1_error", errors.velocity_H1);
        summary.set("pressure_L2_error", errors.pressure_L2);
        summary.set("velocity_L2_norm", errors.velocity_L2_exact);
        summary.set("pressure_L2_norm", errors.pressure_L2_exact);
      }
      summary.write(dir + "summary.json");
    }
    pcout << "wall time " << wall.wall_time() << " s, " << total_steps
          << " steps, " << total_nonlinear << " nonlinear and " << total_linear
          << " linear iterations" << std::endl;
    timer.print_wall_time_statistics(comm);
  }

  template class Simulation<2>;
  template class Simulation<3>;
} // namespace slump::fem
