#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/affine_constraints.h>

#include <slump/common/errors.h>
#include <slump/fem/continuum_problem.h>
#include <slump/fem/solution_transfer_helper.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  ProblemSelection ProblemSelection::read(const std::string &parameter_file)
  {
    ProblemSelection selection;
    ParameterHandler prm;
    prm.declare_entry("Problem", selection.problem, Patterns::Anything());
    prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3));
    try
    {
      prm.parse_input(parameter_file, "", /*skip_undefined=*/true);
      selection.problem   = prm.get("Problem");
      selection.dimension = prm.get_integer("Dimension");
    }
    catch (...)
    {
    }
    return selection;
  }

  void RunOutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "output-fem",
                      Patterns::Anything(),
                      "Output directory of the run (created if absent): "
                      "time_series.csv (a row per step), nonlinear.csv (a row "
                      "per nonlinear iteration), the fields (solution_*.pvtu, "
                      "solution.pvd), summary.json, checkpoint/, and the "
                      "case's own files.");
    prm.declare_entry("Write fields",
                      "true",
                      Patterns::Bool(),
                      "Write VTU/PVD fields at all (false: tests, "
                      "benchmarks).");
    prm.declare_entry("Field interval",
                      "0",
                      Patterns::Double(0.),
                      "Write the fields every this much simulated time "
                      "(0: only the initial and the final state).");
    slump::RunContext::declare_overwrite(prm);
    prm.leave_subsection();
  }

  void RunOutputParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    directory      = prm.get("Directory");
    write_fields   = prm.get_bool("Write fields");
    field_interval = prm.get_double("Field interval");
    prm.leave_subsection();
    if (directory.empty())
      throw slump::BadInput("Output/Directory: must not be empty");
  }

  template <int dim>
  void ContinuumProblem<dim>::declare_parameters(ParameterHandler  &prm,
                                                 const std::string &case_name)
  {
    const CaseEntry<dim> &entry = find_case<dim>(case_name);
    std::string           names, manual;
    for (const auto &c : registered_cases<dim>())
    {
      names += (names.empty() ? "" : "|") + c.name;
      manual += " '" + c.name + "': " + c.description;
    }
    prm.declare_entry("Problem",
                      "single phase",
                      Patterns::Selection(names),
                      "The case to run; the other entries are those of this "
                      "case (slump-fem --print-parameters prm FILE.prm lists "
                      "them). Cases:"
                        + manual);
    prm.declare_entry("Dimension",
                      "2",
                      Patterns::Integer(2, 3),
                      "Space dimension (2: the paper's plane flows; 3: the "
                      "same solver in 3-D, for the cases written for it). "
                      "Function expressions use the variables x,y,t in 2-D "
                      "and x,y,z,t in 3-D.");
    prm.declare_entry("Case name",
                      "fem",
                      Patterns::Anything(),
                      "Name of the run, written as \"case\" to summary.json.");
    Equations<dim>::declare_parameters(prm);
    BoundaryConditions<dim>::declare_parameters(prm);
    TimeSteppingParameters::declare_parameters(prm);
    NonlinearSolverParameters::declare_parameters(prm);
    LinearSolverParameters::declare_parameters(prm);
    CheckpointParameters::declare_parameters(prm);
    RunOutputParameters::declare_parameters(prm);
    slump::ResourceLimits::declare_parameters(prm);
    entry.declare_parameters(prm);
    prm.set("Problem", case_name);
  }

  template <int dim>
  const slump::RemovedEntries &ContinuumProblem<dim>::removed_entries()
  {
    const std::string law = "write it in the subsection mu(I) of Material "
                            "model (the one schema of the mu(I) law): ";
    static const slump::RemovedEntries removed
      = {{"Rheology/Density",
          "write Material model/Density (with Material model/Model = mu(I))"},
         {"Rheology/Static friction",
          law + "Material model/mu(I)/Static friction"},
         {"Rheology/Friction increment",
          law + "Material model/mu(I)/Friction increment"},
         {"Rheology/Reference inertial number",
          law + "Material model/mu(I)/Reference inertial number"},
         {"Rheology/Grain diameter over R0",
          law + "Material model/mu(I)/Grain diameter over R0"},
         {"Rheology/Cohesive length over H0",
          law + "Material model/mu(I)/Cohesive length over H0"},
         {"Rheology/Maximum viscosity",
          law + "Material model/mu(I)/Maximum viscosity"},
         {"Rheology/Minimum viscosity",
          law
            + "Material model/mu(I)/Minimum viscosity (sqrt(d^3) for the "
              "reference code's floor, which -1 selected)"},
         {"Rheology/Minimum strain rate",
          law + "Material model/mu(I)/Minimum strain rate"},
         {"Rheology/Viscosity cap", law + "Material model/mu(I)/Viscosity cap"},
         {"Output/Plot script",
          "the plot script is found next to slump-fem (share/slump/"
          "plot_column.py); Output/Write PNG and Output/Python remain"},
         {"Output/Field output interval",
          "write Output/Field interval, in simulated time"}};
    return removed;
  }

  template <int dim>
  ContinuumProblem<dim>::ContinuumProblem(ParameterHandler &prm)
      : comm(MPI_COMM_WORLD)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
      // No communicator: TimerOutput would otherwise synchronise (and warn)
      // in its destructor while an error unwinds the stack; the statistics
      // over ranks are printed explicitly at the end of a run.
      , timer(pcout, TimerOutput::never, TimerOutput::wall_times)
      // p4est keeps the mesh 2:1 balanced across faces and vertices, and
      // undoes a coarsening that would break that balance; the same rule
      // in the triangulation's own smoothing drops such coarsening flags
      // before the mesh is rebuilt, so that an adaptation that would change
      // nothing is recognised as such.
      , triangulation(comm,
                      Triangulation<dim>::limit_level_difference_at_vertices)
  {
    case_name = prm.get("Case name");
    equations.parse_parameters(prm);
    boundary.parse_parameters(prm);
    time_stepping.parse_parameters(prm);
    nonlinear.parse_parameters(prm);
    linear.parse_parameters(prm);
    checkpoint_parameters.parse_parameters(prm);
    output.parse_parameters(prm);
    limits.parse_parameters(prm);
    problem_case = find_case<dim>(prm.get("Problem")).create();
    problem_case->initialize(*this);
    problem_case->parse_parameters(prm);
    // The run-control entries: they do not change what a checkpoint holds.
    outside_fingerprint = {"Case name",
                           "Checkpoint/",
                           "Output/Directory",
                           "Output/Overwrite",
                           "Resources/",
                           "Output/Write fields",
                           "Output/Field interval",
                           "Nonlinear solver/Verbose"};
    for (const auto &e : problem_case->entries_outside_fingerprint())
      outside_fingerprint.push_back(e);
  }

  template <int dim> ContinuumProblem<dim>::~ContinuumProblem() = default;

  template <int dim> int ContinuumProblem<dim>::run(const RunContext &run)
  {
    context = &run;
    set_up();
    for (cycle = 0; cycle < problem_case->n_cycles(); ++cycle)
    {
      initialise_or_resume(cycle);
      if (time_stepping.mode == TimeSteppingParameters::Mode::steady)
        solve_steady();
      else
      {
        while (!at_end())
        {
          do_time_step();
          record_measurements(&last_step);
          write_fields_if_due();
          adapt_mesh_if_due();
          checkpoint_if_due();
          if (interrupted())
            return slump::exit_interrupted;
          if (const auto why = stop_reason())
          {
            end_reason = *why;
            break;
          }
        }
        progress->update(state.time, state.step, state.dt_old, true);
      }
      problem_case->end_cycle(cycle);
      steps_of_earlier_cycles += state.step;
    }
    finish();
    return 0;
  }

  template <int dim> void ContinuumProblem<dim>::set_up()
  {
    problem_case->create_coarse_mesh(triangulation);
    boundary.check_and_connect(triangulation);
    boundary.add_periodicity(triangulation);
    fields     = std::make_unique<FieldWriter<dim>>(output.directory);
    checkpoint = std::make_unique<ContinuumCheckpoint<dim>>(output.directory);
    signals    = std::make_unique<slump::SignalGuard>();
    progress   = std::make_unique<slump::ProgressReporter>(
      time_stepping.end_time,
      5.,
      Utilities::MPI::this_mpi_process(comm) == 0 ? &std::cout : nullptr);
  }

  template <int dim>
  void ContinuumProblem<dim>::initialise_or_resume(const unsigned int c)
  {
    flow = std::make_unique<NavierStokesSolver<dim>>(
      triangulation,
      problem_case->material_model(),
      boundary,
      equations,
      nonlinear,
      linear,
      timer);
    problem_case->attach_fields();
    state.time = state.dt_old = state.next_field_time = 0.;
    state.step                                        = 0;
    resumed_run
      = c == 0 && problem_case->n_cycles() == 1 && checkpoint_parameters.resume
        && !context->replaced_other_results() && checkpoint->exists(comm);
    if (resumed_run)
    {
      TimerOutput::Scope scope(timer, "checkpoint");
      const auto         record = checkpoint->read(triangulation,
                                           *flow,
                                           *problem_case,
                                           state,
                                           fingerprint(),
                                           checkpoint_parameters.policy);
      fields->set_times(state.field_times);
      problem_case->start_measurements();
      problem_case->load_state(record);
      pcout << "resumed from the checkpoint at t = " << state.time << " (step "
            << state.step << ")" << std::endl;
    }
    else
    {
      problem_case->set_initial_state(c);
      problem_case->start_measurements();
    }
    if (c == 0)
      open_series();
    pcout << "cycle " << c << ": " << triangulation.n_global_active_cells()
          << " cells, " << flow->n_dofs() << " flow DoFs, "
          << Utilities::MPI::n_mpi_processes(comm) << " MPI rank(s)"
          << std::endl;
    if (!resumed_run
        && time_stepping.mode == TimeSteppingParameters::Mode::transient)
    {
      record_measurements(nullptr);
      write_fields();
      state.next_field_time = output.field_interval;
    }
  }

  template <int dim> void ContinuumProblem<dim>::solve_steady()
  {
    last_step = flow->solve(TimeDiscretisation::steady_state());
    flow->normalise_pressure();
    account(last_step);
    state.step = 1;
    end_reason = "steady solve";
    record_measurements(&last_step);
  }

  template <int dim> bool ContinuumProblem<dim>::at_end() const
  {
    return state.time >= time_stepping.end_time * (1. - 1e-12)
           || state.step >= time_stepping.maximum_steps;
  }

  template <int dim> void ContinuumProblem<dim>::do_time_step()
  {
    const auto &ts = time_stepping;
    double      dt = ts.initial_time_step;
    if (state.step > 0)
      dt = std::min({problem_case->maximum_time_step(ts.maximum_time_step),
                     flow->cfl_time_step(ts.cfl),
                     ts.maximum_growth * state.dt_old});
    dt                         = std::min(dt, ts.end_time - state.time);
    const unsigned int order   = (state.step == 0 || ts.order == 1) ? 1 : 2;
    const double       dt_prev = order == 2 ? state.dt_old : 0.;
    const auto         td
      = TimeDiscretisation::bdf(order, state.time + dt, dt, dt_prev);
    flow->extrapolate(dt, dt_prev, state.time + dt);
    last_step = flow->solve(td);
    flow->normalise_pressure();
    last_velocity_change = flow->max_velocity_change();
    flow->advance();
    account(last_step);
    problem_case->advance_fields(dt);
    state.time += dt;
    ++state.step;
    state.dt_old = dt;
    problem_case->end_time_step();
  }

  template <int dim>
  void ContinuumProblem<dim>::account(const NonlinearSolveStatistics &s)
  {
    state.nonlinear_iterations += s.nonlinear_iterations;
    state.linear_iterations += s.linear_iterations;
    state.steps_not_converged += s.converged ? 0 : 1;
    state.assembly_time += s.assembly_time;
    state.solve_time += s.solve_time;
    state.final_residual = s.final_residual;
  }

  template <int dim> void ContinuumProblem<dim>::adapt_mesh_if_due()
  {
    const unsigned int interval = problem_case->adaptation_interval();
    if (interval == 0 || state.step % interval != 0)
      return;
    TimerOutput::Scope scope(timer, "adaptation");
    if (!problem_case->mark_cells_for_adaptation())
      return;
    triangulation.prepare_coarsening_and_refinement();
    problem_case->prepare_fields_for_mesh_change();
    VectorTransfer<dim, VectorType> flow_transfer(flow->get_dof_handler());
    std::vector<const VectorType *> in;
    for (auto *v : flow->history_vectors())
      in.push_back(v);
    flow_transfer.prepare_for_coarsening_and_refinement(in);
    triangulation.execute_coarsening_and_refinement();
    problem_case->finish_fields_after_mesh_change();
    flow->setup_dofs(state.time);
    AffineConstraints<double> hanging;
    hanging.reinit(
      DoFTools::extract_locally_relevant_dofs(flow->get_dof_handler()));
    DoFTools::make_hanging_node_constraints(flow->get_dof_handler(), hanging);
    hanging.close();
    flow_transfer.interpolate(flow->history_vectors(), hanging);
  }

  template <int dim>
  slump::Fingerprint ContinuumProblem<dim>::fingerprint() const
  {
    return fingerprint(context->parameters());
  }

  template <int dim>
  slump::Fingerprint
  ContinuumProblem<dim>::fingerprint(const ParameterHandler &prm) const
  {
    return slump::Fingerprint::of(prm, outside_fingerprint);
  }

  template <int dim>
  slump::ResourceEstimate ContinuumProblem<dim>::estimate_resources() const
  {
    // Per cell: Taylor-Hood Q2-Q1 has about (2^dim dim + 1) velocity and
    // pressure unknowns per cell on a fine mesh (Q2 has 2^dim nodes per
    // cell, Q1 one), the case's fields (a Q2 level set) 2^dim more. Per
    // unknown: the sparse rows of the coupled matrix (about 30 (2-D) or 80
    // (3-D) entries of 12 bytes), the vectors of BDF2 and the nonlinear
    // loop, and the direct solver's factors (fill of a nested-dissection
    // ordering: about 5 times the matrix in 2-D, 20 in 3-D); with the mesh
    // (about 1 KiB a cell for p4est, deal.II's cells and DoF indices).
    const double cells    = problem_case->estimated_cells();
    const double unknowns = cells * ((1 << dim) * (dim + 1) + 1);
    const double per_unknown
      = dim == 2 ? 30. * 12. * 6. + 200. : 80. * 12. * 21. + 400.;
    slump::ResourceEstimate e;
    e.counts = {{"cells", cells}, {"unknowns (degrees of freedom)", unknowns}};
    e.bytes  = unknowns * per_unknown + cells * 1024. + 200e6;
    e.driven_by = problem_case->resolution_entries();
    return e;
  }

  template <int dim> void ContinuumProblem<dim>::check_resources() const
  {
    limits.check(estimate_resources());
  }

  template <int dim> bool ContinuumProblem<dim>::can_checkpoint() const
  {
    return problem_case->n_cycles() == 1
           && time_stepping.mode == TimeSteppingParameters::Mode::transient;
  }

  template <int dim> void ContinuumProblem<dim>::write_checkpoint()
  {
    TimerOutput::Scope scope(timer, "checkpoint");
    RunState           saved = state;
    saved.wall_time          = state.wall_time + wall.wall_time();
    checkpoint->write(
      triangulation, *flow, *problem_case, saved, fingerprint());
  }

  template <int dim> void ContinuumProblem<dim>::checkpoint_if_due()
  {
    if (can_checkpoint() && checkpoint_parameters.interval > 0
        && state.step % checkpoint_parameters.interval == 0)
      write_checkpoint();
  }

  template <int dim> bool ContinuumProblem<dim>::interrupted()
  {
    const int signal = Utilities::MPI::max(signals->received(), comm);
    if (signal == 0)
      return false;
    if (can_checkpoint())
    {
      write_checkpoint();
      pcout << "signal " << signal
            << ": checkpoint written at t = " << state.time << " (step "
            << state.step << "); resume by running the same file again"
            << std::endl;
    }
    else
      pcout << "signal " << signal << ": stopped at t = " << state.time
            << " (no checkpoint in a refinement study)" << std::endl;
    progress->update(state.time, state.step, state.dt_old, true);
    timer.print_wall_time_statistics(comm);
    return true;
  }

  template <int dim>
  std::optional<std::string> ContinuumProblem<dim>::stop_reason() const
  {
    if (time_stepping.steady_tolerance > 0.
        && last_velocity_change
               / (state.dt_old * std::max(last_max_velocity, 1e-12))
             < time_stepping.steady_tolerance)
    {
      pcout << "steady state reached at t = " << state.time << " (step "
            << state.step << ")" << std::endl;
      return std::string("steady state");
    }
    return problem_case->stop_reason();
  }

  template class ContinuumProblem<2>;
  template class ContinuumProblem<3>;
} // namespace slump::fem
