#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <slump/common/column_stability.h>
#include <slump/common/run_io.h>
#include <slump/common/summary_json.h>
#include <slump/fem/column_checkpoint.h>
#include <slump/fem/column_collapse.h>
#include <slump/fem/column_measurements.h>
#include <slump/fem/column_stability_monitor.h>
#include <slump/fem/column_two_phase_material.h>
#include <slump/fem/interface_refinement.h>
#include <slump/fem/navier_stokes.h>
#include <slump/fem/output.h>
#include <slump/fem/solution_transfer_helper.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    volatile std::sig_atomic_t received_signal = 0;
    extern "C" void            on_signal(int s)
    {
      received_signal = s;
    }

    /// Initial state: at rest, hydrostatic pressure of the two layers
    /// (open top at y = Hd with p = 0): p = rho_a g (Hd - y) in the air
    /// above, p = rho_a g (Hd - H0) + rho g (H0 - y) in the column.
    template <int dim> class HydrostaticState : public Function<dim>
    {
    public:
      HydrostaticState(const ColumnGeometry &geometry,
                       const double          rho,
                       const double          rho_air,
                       const double          g)
          : Function<dim>(dim + 1)
          , geometry(geometry)
          , rho(rho)
          , rho_air(rho_air)
          , g(g)
      {
      }
      double value(const Point<dim> &p, const unsigned int c) const override
      {
        if (c < dim)
          return 0.;
        const double y     = p[dim - 1];
        const double Hd    = geometry.domain_height;
        const double H0    = geometry.column_height;
        const bool   below = p[0] <= geometry.column_width && y <= H0;
        return below ? rho_air * g * (Hd - H0) + rho * g * (H0 - y)
                     : rho_air * g * (Hd - y);
      }

    private:
      const ColumnGeometry geometry;
      const double         rho, rho_air, g;
    };

    /// Strain rate, viscosity, inertial number and phase H of the
    /// two-phase material for the VTU output.
    template <int dim>
    class ColumnDerivedQuantities : public DataPostprocessor<dim>
    {
    public:
      ColumnDerivedQuantities(const TwoPhaseMaterial<dim> &material,
                              const LevelSetPhase<dim>    &phase,
                              const LevelSet<dim>         &level_set,
                              const DoFHandler<dim>       &flow_dofs,
                              const double                 time)
          : material(material)
          , phase(phase)
          , level_set(level_set)
          , flow_dofs(flow_dofs)
          , time(time)
      {
      }

      void evaluate_vector_field(
        const DataPostprocessorInputs::Vector<dim> &inputs,
        std::vector<Vector<double>>                &computed) const override
      {
        const unsigned int  n = inputs.solution_values.size();
        MaterialInputs<dim> in(n);
        MaterialOutputs     out(n);
        in.time         = time;
        const auto cell = inputs.template get_cell<dim>();
        const typename DoFHandler<dim>::active_cell_iterator active(
          &flow_dofs.get_triangulation(),
          cell->level(),
          cell->index(),
          &flow_dofs);
        std::vector<double> phi;
        phase.level_set_values_at(active, inputs.evaluation_points, phi);
        for (unsigned int q = 0; q < n; ++q)
        {
          in.position[q] = inputs.evaluation_points[q];
          in.pressure[q] = inputs.solution_values[q][dim];
          Tensor<2, dim> grad;
          for (unsigned int d = 0; d < dim; ++d)
            grad[d] = inputs.solution_gradients[q][d];
          in.strain_rate[q] = symmetrize(grad);
          in.phase[q]       = level_set.heaviside(phi[q]);
        }
        material.evaluate(in, out);
        for (unsigned int q = 0; q < n; ++q)
        {
          computed[q](0)
            = std::sqrt(2. * (in.strain_rate[q] * in.strain_rate[q]));
          computed[q](1) = out.viscosity[q];
          computed[q](2) = out.inertial_number[q];
          computed[q](3) = in.phase[q];
          computed[q](4) = out.density[q];
        }
      }
      std::vector<std::string> get_names() const override
      {
        return {
          "strain_rate", "viscosity", "inertial_number", "phase", "density"};
      }
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        return std::vector<
          DataComponentInterpretation::DataComponentInterpretation>(
          5, DataComponentInterpretation::component_is_scalar);
      }
      UpdateFlags get_needed_update_flags() const override
      {
        return update_values | update_gradients | update_quadrature_points;
      }

    private:
      const TwoPhaseMaterial<dim> &material;
      const LevelSetPhase<dim>    &phase;
      const LevelSet<dim>         &level_set;
      const DoFHandler<dim>       &flow_dofs;
      const double                 time;
    };

    /// The velocity that transports the level set. In the bulk it is the
    /// flow's velocity. On the no-slip base every velocity node is at rest,
    /// so the interface would never move along the base: the granular
    /// front would ride on a film of air trapped at the wall (it did, and
    /// slid on it like on a lubricant). A finite-volume VOF scheme (the
    /// reference Basilisk code) advects the volume fraction with
    /// cell-centred velocities, i.e. with a numerical slip of half a cell.
    /// The same is done here: in the cells on the base, the points of the
    /// lower half take the velocity at mid-height of the cell (same x), so
    /// the contact line moves with the material half a cell above the
    /// wall. Elsewhere (and with "Contact line slip = false") the flow's
    /// velocity itself.
    template <int dim> class TransportVelocity
    {
    public:
      TransportVelocity(const NavierStokesSolver<dim> &flow,
                        const types::boundary_id       base,
                        const bool                     slip)
          : flow(flow)
          , base(base)
          , slip(slip)
          , local(flow.get_fe().n_dofs_per_cell())
      {
      }

      void operator()(const typename DoFHandler<dim>::active_cell_iterator &ls,
                      const std::vector<Point<dim>> &points,
                      std::vector<Tensor<1, dim>>   &u) const
      {
        const auto                                          &fe = flow.get_fe();
        const typename DoFHandler<dim>::active_cell_iterator cell(
          &ls->get_triangulation(),
          ls->level(),
          ls->index(),
          &flow.get_dof_handler());
        bool on_base = false;
        if (slip && cell->at_boundary())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary()
                && cell->face(f)->boundary_id() == base)
              on_base = true;
        const Point<dim> lo = cell->vertex(0);
        const Point<dim> hi
          = cell->vertex(GeometryInfo<dim>::vertices_per_cell - 1);
        std::vector<Point<dim>> unit(points.size());
        for (unsigned int q = 0; q < points.size(); ++q)
          for (unsigned int d = 0; d < dim; ++d)
          {
            unit[q][d] = (points[q][d] - lo[d]) / (hi[d] - lo[d]);
            if (on_base && d == dim - 1)
              unit[q][d] = std::max(unit[q][d], 0.5);
          }
        const auto &table = shape_table(unit);
        cell->get_dof_values(flow.solution(), local);
        u.assign(points.size(), Tensor<1, dim>());
        for (unsigned int q = 0; q < points.size(); ++q)
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            if (c < dim)
              u[q][c] += local[i] * table[q][i];
          }
      }

    private:
      // Shape values of the velocity components at unit points, cached per
      // point set (the cells are affine: two sets, bulk and base cells).
      const std::vector<std::vector<double>> &
      shape_table(const std::vector<Point<dim>> &unit) const
      {
        for (const auto &entry : cache)
          if (entry.first.size() == unit.size()
              && std::equal(unit.begin(),
                            unit.end(),
                            entry.first.begin(),
                            [](const Point<dim> &a, const Point<dim> &b)
                            { return a.distance(b) < 1e-12; }))
            return entry.second;
        const auto                      &fe = flow.get_fe();
        std::vector<std::vector<double>> table(
          unit.size(), std::vector<double>(fe.n_dofs_per_cell(), 0.));
        for (unsigned int q = 0; q < unit.size(); ++q)
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const unsigned int c = fe.system_to_component_index(i).first;
            if (c < dim)
              table[q][i] = fe.shape_value_component(i, unit[q], c);
          }
        if (cache.size() > 8)
          cache.clear();
        cache.emplace_back(unit, std::move(table));
        return cache.back().second;
      }

      const NavierStokesSolver<dim> &flow;
      const types::boundary_id       base;
      const bool                     slip;
      mutable Vector<double>         local;
      mutable std::vector<
        std::pair<std::vector<Point<dim>>, std::vector<std::vector<double>>>>
        cache;
    };

    /// Keep the header and the rows of a CSV whose column `time_column`
    /// is <= t (a resumed run continues the series of the checkpoint).
    void truncate_csv(const std::string &file,
                      const unsigned int time_column,
                      const double       t)
    {
      std::ifstream in(file);
      if (!in)
        return;
      std::string line, kept;
      bool        header = true;
      while (std::getline(in, line))
      {
        if (header)
        {
          kept += line + "\n", header = false;
          continue;
        }
        std::stringstream s(line);
        std::string       cell;
        for (unsigned int c = 0; c <= time_column; ++c)
          std::getline(s, cell, ',');
        if (std::strtod(cell.c_str(), nullptr) <= t * (1. + 1e-14) + 1e-300)
          kept += line + "\n";
      }
      in.close();
      std::ofstream out(file);
      out << kept;
    }

    template <int dim>
    void write_polyline(const std::string             &file,
                        const std::vector<Point<dim>> &points)
    {
      std::ofstream f(file);
      f << "x,y\n" << std::setprecision(10);
      for (const auto &p : points)
        f << p[0] << "," << p[1] << "\n";
    }
  } // namespace

  template <int dim>
  ColumnCollapse<dim>::ColumnCollapse(ColumnParameters<dim> &parameters)
      : parameters(parameters)
  {
  }

  template <int dim> int ColumnCollapse<dim>::run()
  {
    const Timer        wall;
    MPI_Comm           comm    = MPI_COMM_WORLD;
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    ConditionalOStream pcout(std::cout, rank == 0);
    TimerOutput timer(comm, pcout, TimerOutput::never, TimerOutput::cpu_and_wall_times);

    const auto  &P  = parameters;
    const auto  &G  = P.geometry;
    const double R0 = G.column_width, H0 = G.column_height;
    const double g = P.equations.gravity.norm();
    AssertThrow(g > 0., ExcMessage("Equations: gravity must not be zero"));
    const double U     = std::sqrt(g * R0); // velocity scale of Table I
    const double T     = std::sqrt(R0 / g); // time scale
    const double t_end = P.time_stepping.end_time;

    // Output directory (checked on rank 0, verdict shared).
    prepare_output_directory_on_all_ranks(comm,
                                          P.output.directory,
                                          "Output/Directory");
    const std::string dir = P.output.directory + "/";

    // The box, boundary ids 0 (x = 0, symmetry), 1 (x = L_D), 2 (base),
    // 3 (top).
    parallel::distributed::Triangulation<dim> triangulation(comm);
    GridGenerator::subdivided_hyper_rectangle(
      triangulation,
      {G.repetitions_x, G.repetitions_y},
      Point<dim>(0., 0.),
      Point<dim>(G.domain_length, G.domain_height),
      true);
    BoundaryConditions<dim> &boundary = parameters.boundary;
    boundary.check_and_connect(triangulation);

    const slump::MuIRheology    law = P.rheology.law(R0, H0);
    const TwoPhaseMaterial<dim> material(law, P.level_set.phase);
    NavierStokesSolver<dim>     flow(triangulation,
                                 material,
                                 boundary,
                                 P.equations,
                                 P.nonlinear,
                                 P.linear,
                                 timer);
    LevelSet<dim>               level_set(triangulation, P.level_set);
    const LevelSetPhase<dim>    phase(level_set);
    flow.set_phase_evaluator(
      [&phase](const typename DoFHandler<dim>::active_cell_iterator &cell,
               const Quadrature<dim>                                &q,
               std::vector<double> &H) { phase(cell, q, H); });

    const ColumnCheckpoint<dim> checkpoint(P.output.directory);
    const bool resumed = P.checkpoint.resume && checkpoint.exists(comm);

    double              t = 0., dt_old = 0., area_initial = 0.;
    unsigned long       step = 0, total_nonlinear = 0, total_linear = 0;
    unsigned long       max_cells = 0, not_converged = 0;
    double              next_field_time = 0.;
    std::vector<double> field_times;
    double              previous_wall = 0.;

    CheckpointData restored;
    if (resumed)
    {
      TimerOutput::Scope ts(timer, "checkpoint");
      restored        = checkpoint.read(triangulation, flow, level_set);
      t               = restored.at("time").at(0);
      dt_old          = restored.at("dt_old").at(0);
      step            = (unsigned long)restored.at("step").at(0);
      area_initial    = restored.at("area_initial").at(0);
      total_nonlinear = (unsigned long)restored.at("iterations").at(0);
      total_linear    = (unsigned long)restored.at("iterations").at(1);
      max_cells       = (unsigned long)restored.at("iterations").at(2);
      not_converged   = (unsigned long)restored.at("iterations").at(3);
      next_field_time = restored.at("fields").at(0);
      field_times.assign(restored.at("fields").begin() + 1,
                         restored.at("fields").end());
      previous_wall = restored.at("wall").at(0);
      pcout << "resumed from the checkpoint at t = " << t << " (step " << step
            << ")" << std::endl;
    }
    else
    {
      // Signed distance to the column [0, R0] x [0, H0]; the box is
      // extended beyond the symmetry plane and the base so that only the
      // free faces x = R0 and y = H0 are interfaces.
      const SignedDistanceBox<dim> phi0(Point<dim>(-R0 - G.domain_length,
                                                   -H0 - G.domain_height),
                                        Point<dim>(R0, H0));
      initial_interface_refinement(
        triangulation, level_set, phi0, P.refinement, false);
      flow.setup_dofs(0.);
      const HydrostaticState<dim> initial(
        G, law.density, P.level_set.phase.density_ratio * law.density, g);
      flow.set_initial_state(initial);
      area_initial = level_set.granular_area();
    }

    ColumnMeasurements<dim> measure(
      triangulation, G, P.output, level_set, flow, U);
    StabilityMonitor monitor(R0,
                             H0,
                             P.stability.displacement_threshold,
                             P.stability.velocity_threshold * U,
                             P.stability.minimum_decision_time * T,
                             P.stability.window * T,
                             t_end);
    if (resumed)
    {
      measure.set_state(restored.at("measurements"));
      monitor.set_state(restored.at("monitor"));
    }

    // Fields.
    unsigned int field_counter = field_times.size();
    std::vector<std::pair<double, std::string>> records;
    for (unsigned int i = 0; i < field_times.size(); ++i)
      records.emplace_back(field_times[i],
                           "solution_" + Utilities::int_to_string(i, 4)
                             + ".pvtu");
    auto write_fields = [&](const double time)
    {
      TimerOutput::Scope ts(timer, "output");
      DataOut<dim>       data_out;
      data_out.attach_triangulation(triangulation);
      std::vector<std::string> names(dim, "velocity");
      names.emplace_back("pressure");
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
        interpretation(
          dim, DataComponentInterpretation::component_is_part_of_vector);
      interpretation.push_back(
        DataComponentInterpretation::component_is_scalar);
      data_out.add_data_vector(flow.get_dof_handler(),
                               flow.solution(),
                               names,
                               interpretation);
      data_out.add_data_vector(level_set.get_dof_handler(),
                               level_set.solution(),
                               "level_set");
      const ColumnDerivedQuantities<dim> derived(
        material, phase, level_set, flow.get_dof_handler(), time);
      data_out.add_data_vector(flow.get_dof_handler(),
                               flow.solution(),
                               derived);
      Vector<float> partition(triangulation.n_active_cells());
      for (unsigned int i = 0; i < partition.size(); ++i)
        partition(i) = triangulation.locally_owned_subdomain();
      data_out.add_data_vector(partition, "partition");
      data_out.build_patches(flow.get_mapping(), 2);
      const std::string pvtu = data_out.write_vtu_with_pvtu_record(
        dir, "solution", field_counter++, comm, 4, 0);
      records.emplace_back(time, pvtu);
      field_times.push_back(time);
      if (rank == 0)
      {
        std::ofstream pvd(dir + "solution.pvd");
        DataOutBase::write_pvd_record(pvd, records);
      }
    };

    // Time series.
    const std::vector<std::string> columns = {"step",
                                              "time",
                                              "dt",
                                              "runout",
                                              "base_front",
                                              "height",
                                              "kinetic_energy",
                                              "max_velocity",
                                              "granular_max_velocity",
                                              "granular_area",
                                              "area_drift",
                                              "cells",
                                              "dofs",
                                              "level_set_dofs",
                                              "nonlinear_iterations",
                                              "linear_iterations",
                                              "nonlinear_converged",
                                              "level_set_iterations",
                                              "wall_time_s"};
    slump::CsvWriter               series;
    if (rank == 0)
    {
      if (resumed)
        truncate_csv(dir + "time_series.csv", 1, t);
      series.open(dir + "time_series.csv", columns, resumed);
    }

    double runout = 0., base_front = 0., height = 0., area = 0.;
    auto   measure_and_record = [&](const NonlinearSolveStatistics *s,
                                  const double                    dt,
                                  const unsigned int              ls_its)
    {
      TimerOutput::Scope ts(timer, "measurements");
      runout             = measure.runout();
      height             = measure.height();
      area               = level_set.granular_area();
      const double ek    = flow.kinetic_energy();
      const double umax  = flow.max_velocity();
      const double ugmax = measure.granular_max_speed();
      const auto   cells = triangulation.n_global_active_cells();
      max_cells          = std::max<unsigned long>(max_cells, cells);
      base_front         = measure.base_front();
      monitor.update(
        t, runout, height, ugmax, measure.max_tracer_displacement());
      if (rank == 0)
        series.write_row({double(step),
                          t,
                          dt,
                          runout,
                          base_front,
                          height,
                          ek,
                          umax,
                          ugmax,
                          area,
                          (area - area_initial) / area_initial,
                          double(cells),
                          double(flow.n_dofs()),
                          double(level_set.get_dof_handler().n_dofs()),
                          s ? double(s->nonlinear_iterations) : 0.,
                          s ? double(s->linear_iterations) : 0.,
                          s ? (s->converged ? 1. : 0.) : 1.,
                          double(ls_its),
                          previous_wall + wall.wall_time()});
      return ugmax;
    };

    const std::vector<Point<dim>> initial_surface = measure.free_surface();
    if (!resumed)
    {
      if (rank == 0)
        write_polyline<dim>(dir + "initial_surface.csv", initial_surface);
      measure_and_record(nullptr, 0., 0);
      if (P.output.write_fields)
        write_fields(0.);
      next_field_time = P.output.field_interval;
    }
    pcout << "column collapse: " << triangulation.n_global_active_cells()
          << " cells, " << flow.n_dofs() << " flow + "
          << level_set.get_dof_handler().n_dofs() << " level-set DoFs, "
          << n_ranks
          << " MPI rank(s); l_c/H0 = " << P.rheology.cohesive_length_over_H0
          << ", H_c/H0 (Eq. 3) = "
          << slump::critical_height(law.yield_stress / (law.density * g),
                                    law.static_friction)
               / H0
          << std::endl;

    // Mesh adaptation with every vector transferred.
    auto adapt = [&]()
    {
      TimerOutput::Scope ts(timer, "adaptation");
      if (mark_interface_cells(triangulation, level_set, P.refinement) == 0)
        return;
      triangulation.prepare_coarsening_and_refinement();
      level_set.prepare_for_coarsening_and_refinement();
      VectorTransfer<dim, VectorType> flow_transfer(flow.get_dof_handler());
      std::vector<const VectorType *> in;
      for (auto *v : flow.history_vectors())
        in.push_back(v);
      flow_transfer.prepare_for_coarsening_and_refinement(in);
      triangulation.execute_coarsening_and_refinement();
      level_set.finish_coarsening_and_refinement();
      flow.setup_dofs(t);
      AffineConstraints<double> hanging;
      hanging.reinit(
        DoFTools::extract_locally_relevant_dofs(flow.get_dof_handler()));
      DoFTools::make_hanging_node_constraints(flow.get_dof_handler(), hanging);
      hanging.close();
      flow_transfer.interpolate(flow.history_vectors(), hanging);
    };

    auto save = [&]()
    {
      TimerOutput::Scope ts(timer, "checkpoint");
      CheckpointData     data;
      data["time"]         = {t};
      data["dt_old"]       = {dt_old};
      data["step"]         = {double(step)};
      data["area_initial"] = {area_initial};
      data["iterations"]   = {double(total_nonlinear),
                              double(total_linear),
                              double(max_cells),
                              double(not_converged)};
      data["fields"]       = {next_field_time};
      data["fields"].insert(data["fields"].end(),
                            field_times.begin(),
                            field_times.end());
      data["wall"]         = {previous_wall + wall.wall_time()};
      data["measurements"] = measure.state();
      data["monitor"]      = monitor.state();
      checkpoint.write(triangulation, flow, level_set, data);
    };

    received_signal     = 0;
    const auto old_int  = std::signal(SIGINT, on_signal);
    const auto old_term = std::signal(SIGTERM, on_signal);
    struct RestoreSignals
    {
      decltype(old_int) i, t;
      ~RestoreSignals()
      {
        std::signal(SIGINT, i);
        std::signal(SIGTERM, t);
      }
    } restore_signals{old_int, old_term};

    const TransportVelocity<dim> transport(flow, 2, G.contact_line_slip);
    slump::ProgressReporter      progress(t_end,
                                     5.,
                                     rank == 0 ? &std::cout : nullptr);
    const auto                  &ts_prm      = P.time_stepping;
    bool                         interrupted = false;
    std::string                  stop_reason = "end time";
    while (t < t_end * (1. - 1e-12) && step < ts_prm.maximum_steps)
    {
      double dt = ts_prm.initial_time_step;
      if (step > 0)
        dt = std::min({ts_prm.maximum_time_step,
                       flow.cfl_time_step(ts_prm.cfl),
                       ts_prm.maximum_growth * dt_old});
      dt                         = std::min(dt, t_end - t);
      const unsigned int order   = (step == 0 || ts_prm.order == 1) ? 1 : 2;
      const double       dt_prev = order == 2 ? dt_old : 0.;
      const auto td = TimeDiscretisation::bdf(order, t + dt, dt, dt_prev);
      flow.extrapolate(dt, dt_prev, t + dt);
      const NonlinearSolveStatistics s = flow.solve(td);
      flow.advance();
      total_nonlinear += s.nonlinear_iterations;
      total_linear += s.linear_iterations;
      not_converged += s.converged ? 0 : 1;

      unsigned int ls_its = 0;
      {
        TimerOutput::Scope ts(timer, "level set");
        ls_its = level_set.advance(
          dt,
          typename LevelSet<dim>::VelocityEvaluator(
            [&transport](const auto &cell, const auto &points, auto &u)
            { transport(cell, points, u); }));
      }
      t += dt;
      ++step;
      dt_old = dt;
      if (P.reinitialization_interval > 0
          && step % P.reinitialization_interval == 0)
      {
        TimerOutput::Scope ts(timer, "level set");
        level_set.reinitialize();
      }
      {
        TimerOutput::Scope ts(timer, "measurements");
        measure.update(t, dt);
      }
      const double       ugmax = measure_and_record(&s, dt, ls_its);
      std::ostringstream extra;
      extra << "front " << std::setprecision(5) << runout << ", max|u| "
            << std::setprecision(3) << ugmax << ", "
            << StabilityMonitor::name(monitor.get_verdict());
      progress.update(t, step, dt, false, extra.str());

      if (P.output.write_fields && P.output.field_interval > 0.
          && t >= next_field_time * (1. - 1e-12))
      {
        write_fields(t);
        while (next_field_time <= t * (1. + 1e-12))
          next_field_time += P.output.field_interval;
      }
      if (step % P.refinement.interval == 0)
        adapt();
      if (P.checkpoint.interval > 0 && step % P.checkpoint.interval == 0)
      {
        save();
      }
      const int signal_received
        = Utilities::MPI::max(int(received_signal), comm);
      if (signal_received != 0)
      {
        save();
        pcout << "signal " << signal_received
              << ": checkpoint written at t = " << t << " (step " << step
              << "); resume by running the same file again" << std::endl;
        interrupted = true;
        break;
      }
      if (monitor.get_verdict() == StabilityMonitor::Verdict::stable
          && P.stability.stop_when_stable)
      {
        stop_reason = "stable verdict";
        break;
      }
      if (P.stability.stop_when_stopped && monitor.stopped(t))
      {
        stop_reason = "flow stopped";
        break;
      }
    }
    progress.update(t, step, dt_old, true);
    if (interrupted)
    {
      timer.print_wall_time_statistics(comm);
      return slump::exit_interrupted;
    }

    // Final measurements.
    const auto   surface = measure.free_surface();
    const auto   line    = measure.rupture_line();
    const double h_min   = level_set.minimal_cell_edge();
    const auto   corner  = measure.corner_deformation(line,
                                                   P.output.corner_margin * H0,
                                                   level_set.smoothing_width());
    if (rank == 0)
      write_polyline<dim>(dir + "free_surface.csv", surface);
    measure.write_moving_region(dir + "moving_region.csv");
    if (P.output.write_fields)
      write_fields(t);

    const double wall_time = previous_wall + wall.wall_time();
    const auto   verdict   = monitor.get_verdict();
    if (rank == 0)
    {
      slump::Summary              summary;
      const std::optional<double> none;
      summary.set("case", P.case_name);
      summary.set("stable", verdict != StabilityMonitor::Verdict::collapse);
      summary.set("verdict", StabilityMonitor::name(verdict));
      summary.set("stop_reason", stop_reason);
      summary.set("t_end", t);
      summary.set("wall_time_s", wall_time);
      summary.set("n_steps", step);
      summary.set("runout_initial", R0);
      summary.set("runout_final", runout);
      summary.set("base_front_final", base_front);
      summary.set("height_initial", H0);
      summary.set("height_final", height);
      summary.set("max_displacement", monitor.max_displacement());
      summary.set("granular_area_initial", area_initial);
      summary.set("granular_area_final", area);
      summary.set("area_drift", (area - area_initial) / area_initial);
      summary.set("max_cells", max_cells);
      summary.set("rupture_angle_deg",
                  line.measurable ? std::optional<double>(line.angle_deg)
                                  : none);
      summary.set("rupture_angle_eq5_deg",
                  slump::rupture_angle(law.static_friction) * 180.
                    / numbers::PI);
      summary.set("rupture_line_base_x",
                  line.measurable ? std::optional<double>(line.intercept)
                                  : none);
      summary.set("rupture_rows", (unsigned long)line.rows);
      summary.set("corner_tracers", (unsigned long)corner.tracers);
      summary.set("corner_rms_deformation",
                  corner.measurable ? std::optional<double>(corner.rms_residual)
                                    : none);
      summary.set("corner_rms_size",
                  corner.measurable ? std::optional<double>(corner.rms_size)
                                    : none);
      summary.set("corner_translation",
                  corner.measurable ? std::optional<double>(corner.translation)
                                    : none);
      summary.set("corner_rotation_deg",
                  corner.measurable ? std::optional<double>(corner.rotation_deg)
                                    : none);
      summary.set("cohesive_length_over_H0",
                  P.rheology.cohesive_length_over_H0);
      summary.set("critical_height_eq3",
                  slump::critical_height(law.yield_stress / (law.density * g),
                                         law.static_friction));
      summary.set("finest_cell", h_min);
      summary.set("final_cells",
                  (unsigned long)triangulation.n_global_active_cells());
      summary.set("final_dofs", (unsigned long)flow.n_dofs());
      summary.set("mpi_ranks", int(n_ranks));
      summary.set("resumed", resumed);
      summary.set("nonlinear_iterations", total_nonlinear);
      summary.set("linear_iterations", total_linear);
      summary.set("steps_not_converged", not_converged);
      summary.write(dir + "summary.json");
      // The run is complete: running the file again starts afresh instead
      // of resuming from the last periodic checkpoint.
      std::error_code ignored;
      std::filesystem::remove(dir + "checkpoint/last", ignored);

      if (P.output.write_png && !P.output.plot_script.empty())
      {
        // A relative script path is relative to the parameter file.
        std::filesystem::path script(P.output.plot_script);
        if (script.is_relative() && !P.parameter_file.empty())
          script
            = std::filesystem::path(P.parameter_file).parent_path() / script;
        const std::string command = P.output.python + " " + script.string()
                                    + " " + P.output.directory + " > /dev/null";
        if (std::system(command.c_str()) != 0)
          std::cerr << "slump-fem: warning: the plot script failed (" << command
                    << ")" << std::endl;
      }
    }
    pcout << "column " << StabilityMonitor::name(verdict) << " (" << stop_reason
          << "): t = " << t << ", " << step << " steps, runout " << runout
          << " (R0 = " << R0 << "), height " << height << ", area drift "
          << (area - area_initial) / area_initial << ", rupture angle "
          << (line.measurable ? std::to_string(line.angle_deg) : "n/a")
          << " deg, wall " << wall_time << " s, " << total_nonlinear
          << " nonlinear / " << total_linear << " linear iterations, max "
          << max_cells << " cells" << std::endl;
    timer.print_wall_time_statistics(comm); timer.print_summary(); std::cout << "CPU total " << wall.cpu_time() << std::endl;
    return 0;
  }

  int run_column_collapse(const slump::CommandLine &command_line)
  {
    const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    ParameterHandler prm;
    ColumnParameters<2>::declare_parameters(prm);
    if (!command_line.print_format.empty())
    {
      if (root)
        slump::print_parameters(prm, command_line.print_format, std::cout);
      return 0;
    }
    slump::parse_parameter_file(prm, command_line.parameter_file);
    ColumnParameters<2> parameters;
    parameters.parse_parameters(prm);
    parameters.parameter_file = command_line.parameter_file;
    ColumnCollapse<2> column(parameters);
    return column.run();
  }

  template class ColumnCollapse<2>;
} // namespace slump::fem
