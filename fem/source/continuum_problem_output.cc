// The outputs of the continuum driver: the series (time_series.csv,
// nonlinear.csv), the fields, the final outputs and summary.json.

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <slump/fem/continuum_problem.h>

#include <iomanip>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  template <int dim> void ContinuumProblem<dim>::open_series()
  {
    if (!context->is_root())
      return;
    std::vector<std::string> columns = {"cycle",
                                        "step",
                                        "time",
                                        "dt",
                                        "cells",
                                        "dofs",
                                        "nonlinear_iterations",
                                        "linear_iterations",
                                        "nonlinear_converged",
                                        "initial_residual",
                                        "final_residual",
                                        "assembly_s",
                                        "solve_s",
                                        "max_velocity",
                                        "kinetic_energy",
                                        "wall_time_s"};
    for (const auto &c : problem_case->series_columns())
      columns.push_back(c);
    const std::string series_file     = context->output_file("time_series.csv");
    const std::string iterations_file = context->output_file("nonlinear.csv");
    if (resumed_run)
    {
      // The rows written after the checkpoint go: the series continues
      // from the state the run resumes.
      slump::truncate_csv(series_file, "step", state.step);
      slump::truncate_csv(iterations_file, "step", state.step);
    }
    series.open(series_file, columns, resumed_run);
    iterations.open(iterations_file,
                    {"cycle",
                     "step",
                     "iteration",
                     "residual",
                     "momentum_residual",
                     "continuity_residual",
                     "scaled_residual",
                     "newton",
                     "step_length",
                     "linear_iterations",
                     "linear_tolerance",
                     "preconditioner_rebuilt",
                     "linear_setup_s",
                     "linear_solve_s"},
                    resumed_run);
  }

  template <int dim>
  void
  ContinuumProblem<dim>::record_measurements(const NonlinearSolveStatistics *s)
  {
    TimerOutput::Scope scope(timer, "measurements");
    const auto         values = problem_case->measure();
    last_max_velocity         = flow->max_velocity();
    const double energy       = flow->kinetic_energy();
    const auto   cells        = triangulation.n_global_active_cells();
    state.max_cells           = std::max<std::uint64_t>(state.max_cells, cells);
    if (context->is_root())
    {
      std::vector<double> row = {double(cycle),
                                 double(state.step),
                                 state.time,
                                 s ? state.dt_old : 0.,
                                 double(cells),
                                 double(flow->n_dofs()),
                                 s ? double(s->nonlinear_iterations) : 0.,
                                 s ? double(s->linear_iterations) : 0.,
                                 s ? (s->converged ? 1. : 0.) : 1.,
                                 s ? s->initial_residual : 0.,
                                 s ? s->final_residual : 0.,
                                 s ? s->assembly_time : 0.,
                                 s ? s->solve_time : 0.,
                                 last_max_velocity,
                                 energy,
                                 state.wall_time + wall.wall_time()};
      row.insert(row.end(), values.begin(), values.end());
      series.write_row(row);
      if (s)
        for (const auto &h : s->history)
          iterations.write_row({double(cycle),
                                double(state.step),
                                double(h.iteration),
                                h.residual,
                                h.momentum_residual,
                                h.continuity_residual,
                                h.scaled_residual,
                                h.newton ? 1. : 0.,
                                h.step_length,
                                double(h.linear_iterations),
                                h.linear_tolerance,
                                h.rebuilt ? 1. : 0.,
                                h.linear_setup_s,
                                h.linear_solve_s});
    }
    if (s && time_stepping.mode == TimeSteppingParameters::Mode::transient)
    {
      std::ostringstream note;
      note << "max|u| " << std::setprecision(4) << last_max_velocity
           << ", nonlinear its " << s->nonlinear_iterations;
      const std::string own = problem_case->progress_note();
      if (!own.empty())
        note << ", " << own;
      progress->update(state.time, state.step, state.dt_old, false, note.str());
    }
  }

  template <int dim> void ContinuumProblem<dim>::write_fields()
  {
    // A refinement study writes the fields of its last mesh only.
    if (!output.write_fields || cycle + 1 < problem_case->n_cycles())
      return;
    TimerOutput::Scope scope(timer, "output");
    fields->write(*flow,
                  state.time,
                  problem_case->output_fields(),
                  problem_case->phase_at_points());
    state.field_times = fields->times();
  }

  template <int dim> void ContinuumProblem<dim>::write_fields_if_due()
  {
    if (output.write_fields && output.field_interval > 0.
        && state.time >= state.next_field_time * (1. - 1e-12))
    {
      write_fields();
      while (state.next_field_time <= state.time * (1. + 1e-12))
        state.next_field_time += output.field_interval;
    }
  }

  template <int dim> void ContinuumProblem<dim>::finish()
  {
    problem_case->finish();
    write_fields();
    final_max_velocity = flow->max_velocity();
    final_energy       = flow->kinetic_energy();
    final_wall_time    = state.wall_time + wall.wall_time();
    slump::Summary summary;
    fill_summary(summary);
    context->write_summary(summary);
    // The run is complete: running the file again starts afresh instead of
    // resuming from the last periodic checkpoint.
    checkpoint->retire(comm);
    if (context->is_root())
      problem_case->after_summary();
    const std::string result = problem_case->result_line();
    if (!result.empty())
      pcout << result << std::endl;
    pcout << "wall time " << final_wall_time << " s, "
          << steps_of_earlier_cycles << " steps, " << state.nonlinear_iterations
          << " nonlinear and " << state.linear_iterations
          << " linear iterations, max " << state.max_cells << " cells ("
          << end_reason << ")" << std::endl;
    timer.print_wall_time_statistics(comm);
  }

  template <int dim>
  void ContinuumProblem<dim>::fill_summary(slump::Summary &summary) const
  {
    const std::optional<double> none;
    summary.set("case", case_name);
    summary.set("stable", problem_case->stable());
    summary.set("stop_reason", end_reason);
    summary.set("t_end", state.time);
    summary.set("wall_time_s", final_wall_time);
    summary.set("n_steps", (unsigned long)steps_of_earlier_cycles);
    // The continuum figures of every run; the cases that measure them
    // replace these nulls.
    for (const char *key : {"runout_initial",
                            "runout_final",
                            "runout_connected_final",
                            "height_final",
                            "max_displacement",
                            "granular_area_initial",
                            "granular_area_final",
                            "rupture_angle_deg"})
      summary.set(key, none);
    summary.set("max_cells", (unsigned long)state.max_cells);
    summary.set("final_cells",
                (unsigned long)triangulation.n_global_active_cells());
    summary.set("final_dofs", (unsigned long)flow->n_dofs());
    summary.set("n_dofs", (unsigned long)flow->n_dofs());
    summary.set("dimension", dim);
    summary.set("mpi_ranks", int(Utilities::MPI::n_mpi_processes(comm)));
    summary.set("threads_per_rank",
                static_cast<unsigned long>(MultithreadInfo::n_threads()));
    // deal.II's vectorised kernels (VectorizedArray) of this build.
    summary.set("vectorization_bits", DEAL_II_VECTORIZATION_WIDTH_IN_BITS);
    summary.set("resumed", resumed_run);
    summary.set("linear_solver",
                linear.type == LinearSolverParameters::Type::direct
                  ? linear.direct_package
                  : std::string("fgmres"));
    summary.set("nonlinear_method",
                nonlinear.method == NonlinearSolverParameters::Method::newton
                  ? "newton"
                : nonlinear.method
                    == NonlinearSolverParameters::Method::primal_dual
                  ? "primal-dual"
                  : "picard");
    summary.set("nonlinear_iterations",
                (unsigned long)state.nonlinear_iterations);
    summary.set("linear_iterations", (unsigned long)state.linear_iterations);
    summary.set("steps_not_converged",
                (unsigned long)state.steps_not_converged);
    summary.set("nonlinear_converged", state.steps_not_converged == 0);
    summary.set("final_residual", state.final_residual);
    // The direct solver's work (this process's solver, since the start or
    // the resume of the last cycle).
    const auto direct = flow->direct_statistics();
    summary.set("direct_analyses", (unsigned long)direct.analyses);
    summary.set("factorisations", (unsigned long)direct.factorisations);
    summary.set("direct_factorisation_time_s", direct.factorise_time);
    summary.set("direct_solves", (unsigned long)direct.solves);
    summary.set("direct_solve_time_s", direct.solve_time);
    summary.set("assembly_time_s", state.assembly_time);
    summary.set("solve_time_s", state.solve_time);
    summary.set("max_velocity", final_max_velocity);
    summary.set("kinetic_energy", final_energy);
    problem_case->fill_summary(summary);
  }

  // The members of this file (the class is instantiated in
  // continuum_problem.cc).
#define SLUMP_INSTANTIATE(dim)                                \
  template void ContinuumProblem<dim>::open_series();         \
  template void ContinuumProblem<dim>::record_measurements(   \
    const NonlinearSolveStatistics *);                        \
  template void ContinuumProblem<dim>::write_fields();        \
  template void ContinuumProblem<dim>::write_fields_if_due(); \
  template void ContinuumProblem<dim>::finish();              \
  template void ContinuumProblem<dim>::fill_summary(slump::Summary &) const;
  SLUMP_INSTANTIATE(2)
  SLUMP_INSTANTIATE(3)
#undef SLUMP_INSTANTIATE
} // namespace slump::fem
