#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <slump/common/column_stability.h>
#include <slump/common/errors.h>
#include <slump/common/external_script.h>
#include <slump/fem/column_case.h>
#include <slump/fem/continuum_problem.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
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
  void ColumnCase<dim>::declare_parameters(ParameterHandler &prm)
  {
    ColumnGeometry::declare_parameters(prm);
    MaterialModel<dim>::declare_parameters(prm);
    LevelSetParameters::declare_parameters(prm);
    InterfaceRefinementParameters::declare_parameters(prm);
    StabilityParameters::declare_parameters(prm);
    ColumnOutputParameters::declare_parameters(prm);

    // Defaults of the reference case (the Basilisk example): the granular
    // phase follows the mu(I) law; symmetry plane and free-slip right wall,
    // no-slip base, open top; CFL 0.8, dt <= 0.025, t_end = 5.
    prm.set("Case name", "column");
    prm.enter_subsection("Material model");
    prm.set("Model", "mu(I)");
    prm.leave_subsection();
    prm.enter_subsection("Boundary conditions");
    prm.set("Free slip", "0, 1");
    prm.set("No-slip", "2");
    prm.set("Open", "3");
    prm.leave_subsection();
    prm.enter_subsection("Time stepping");
    prm.set("Mode", "transient");
    prm.set("End time", "5");
    prm.set("Maximum time step", "0.025");
    prm.set("CFL number", "0.8");
    prm.leave_subsection();
    prm.enter_subsection("Checkpoint");
    prm.set("Interval", "50");
    prm.leave_subsection();
    prm.enter_subsection("Output");
    prm.set("Directory", "output-column");
    prm.set("Field interval", "0.5");
    prm.leave_subsection();
  }

  template <int dim>
  void ColumnCase<dim>::parse_parameters(ParameterHandler &prm)
  {
    geometry.parse_parameters(prm);
    const double R0 = geometry.column_width, H0 = geometry.column_height;
    gravity = this->driver().get_equations().gravity.norm();
    if (!(gravity > 0.))
      throw slump::BadInput("Equations/Gravity vector: the column collapse "
                            "needs gravity");
    U = std::sqrt(gravity * R0);
    T = std::sqrt(R0 / gravity);

    prm.enter_subsection("Material model");
    const std::string model = prm.get("Model");
    prm.leave_subsection();
    if (model != "mu(I)")
      throw slump::BadInput("Material model/Model: the granular phase of the "
                            "column collapse follows the mu(I) law, not '"
                            + model + "'");
    law = parse_mu_i_law(prm);
    slump::check_entries_of("Material model/mu(I)",
                            [&]()
                            { law.resolve_relative_entries(R0, H0, gravity); });

    if (this->driver().get_time_stepping().mode
        != TimeSteppingParameters::Mode::transient)
      throw slump::BadInput("Time stepping/Mode: the column collapse needs "
                            "'transient'");
    slump::check_entries_of("Level set",
                            [&]()
                            { level_set_parameters.parse_parameters(prm); });
    slump::check_entries_of("Mesh refinement",
                            [&]()
                            {
                              refinement.parse_parameters(prm);
                              refinement.check_band_width(
                                this->driver().get_time_stepping().cfl);
                            });
    stability.parse_parameters(prm);
    output.parse_parameters(prm);
    // The case reinitialises the level set itself on the driver's step
    // count; the level set's own counter is switched off.
    reinitialization_interval = level_set_parameters.reinitialization_interval;
    level_set_parameters.reinitialization_interval = 0;
    // The phases: the level set's "Air density ratio" and "Air viscosity"
    // with the granular density of "Material model".
    material
      = std::make_unique<TwoPhaseMaterial<dim>>(law,
                                                level_set_parameters.phase);
  }

  template <int dim>
  std::vector<std::string> ColumnCase<dim>::entries_outside_fingerprint() const
  {
    return {"Output/Write PNG", "Output/Python"};
  }

  template <int dim>
  void ColumnCase<dim>::create_coarse_mesh(
    parallel::distributed::Triangulation<dim> &tria)
  {
    // Boundary ids 0 (x = 0, symmetry), 1 (x = L_D), 2 (base), 3 (top).
    GridGenerator::subdivided_hyper_rectangle(
      tria,
      {geometry.repetitions_x, geometry.repetitions_y},
      Point<dim>(0., 0.),
      Point<dim>(geometry.domain_length, geometry.domain_height),
      true);
  }

  template <int dim> double ColumnCase<dim>::estimated_cells() const
  {
    // The finest cells (side h) cover the granular phase (its area R0 H0
    // is conserved) and a band of Band width cells on the air side of an
    // interface no longer than L_D + H0 (the slumped deposit's free
    // surface); the rest of the air is at the minimum level. A third more
    // for the cells of the transitions between levels (2:1 balance).
    const double L = geometry.domain_length, H = geometry.domain_height;
    const double h
      = L / (geometry.repetitions_x * std::pow(2., refinement.maximum_level));
    const double coarse
      = double(geometry.repetitions_x) * geometry.repetitions_y;
    const double granular
      = refinement.refine_granular_phase
          ? geometry.column_width * geometry.column_height / (h * h)
          : 0.;
    const double band
      = (L + geometry.column_height) / h * (2. * refinement.band_width + 2.);
    const double air = coarse * std::pow(4., refinement.minimum_level);
    return std::min(4. / 3. * (granular + band + air),
                    L * H / (h * h) * 4. / 3.);
  }

  template <int dim> std::string ColumnCase<dim>::resolution_entries() const
  {
    return "Mesh refinement/Maximum level = "
           + std::to_string(refinement.maximum_level);
  }

  template <int dim> void ColumnCase<dim>::attach_fields()
  {
    auto &flow = this->driver().get_flow();
    level_set
      = std::make_unique<LevelSet<dim>>(this->driver().get_triangulation(),
                                        level_set_parameters);
    phase = std::make_unique<LevelSetPhase<dim>>(*level_set);
    flow.set_phase_evaluator(
      [p = phase.get()](
        const typename DoFHandler<dim>::active_cell_iterator &cell,
        const Quadrature<dim>                                &q,
        std::vector<double> &H) { (*p)(cell, q, H); });
    transport
      = std::make_unique<TransportVelocity<dim>>(flow,
                                                 2,
                                                 geometry.contact_line_slip);
  }

  template <int dim> void ColumnCase<dim>::set_initial_state(const unsigned int)
  {
    const double R0 = geometry.column_width, H0 = geometry.column_height;
    // Signed distance to the column [0, R0] x [0, H0]; the box is extended
    // beyond the symmetry plane and the base so that only the free faces
    // x = R0 and y = H0 are interfaces.
    const SignedDistanceBox<dim> phi0(Point<dim>(-R0 - geometry.domain_length,
                                                 -H0 - geometry.domain_height),
                                      Point<dim>(R0, H0));
    initial_interface_refinement(
      this->driver().get_triangulation(), *level_set, phi0, refinement, false);
    auto &flow = this->driver().get_flow();
    flow.setup_dofs(0.);
    const HydrostaticState<dim> initial(geometry,
                                        law.density,
                                        level_set_parameters.phase.density_ratio
                                          * law.density,
                                        gravity);
    flow.set_initial_state(initial);
    area_initial = level_set->granular_area();
  }

  template <int dim> void ColumnCase<dim>::start_measurements()
  {
    auto        &problem = this->driver();
    const double R0 = geometry.column_width, H0 = geometry.column_height;
    measurements
      = std::make_unique<ColumnMeasurements<dim>>(problem.get_triangulation(),
                                                  geometry,
                                                  output,
                                                  *level_set,
                                                  problem.get_flow(),
                                                  U);
    monitor = std::make_unique<StabilityMonitor>(
      R0,
      H0,
      stability.displacement_threshold,
      stability.velocity_threshold * U,
      stability.minimum_decision_time * T,
      stability.window * T,
      problem.get_time_stepping().end_time);
    if (!problem.resumed())
    {
      const auto surface = measurements->free_surface();
      if (problem.run_context().is_root())
        write_polyline<dim>(
          problem.run_context().output_file("initial_surface.csv"), surface);
    }
    problem.log() << "column collapse: "
                  << level_set->get_dof_handler().n_dofs()
                  << " level-set DoFs; l_c/H0 = "
                  << law.yield_stress / (law.density * gravity * H0)
                  << ", H_c/H0 (Eq. 3) = "
                  << slump::critical_height(law.yield_stress
                                              / (law.density * gravity),
                                            law.static_friction)
                       / H0
                  << std::endl;
  }

  template <int dim> void ColumnCase<dim>::advance_fields(const double dt)
  {
    TimerOutput::Scope scope(this->driver().get_timer(), "level set");
    level_set_iterations = level_set->advance(
      dt,
      typename LevelSet<dim>::VelocityEvaluator(
        [t = transport.get()](const auto &cell, const auto &points, auto &u)
        { (*t)(cell, points, u); }));
  }

  template <int dim> void ColumnCase<dim>::end_time_step()
  {
    auto &problem = this->driver();
    if (reinitialization_interval > 0
        && problem.step_number() % reinitialization_interval == 0)
    {
      TimerOutput::Scope scope(problem.get_timer(), "level set");
      level_set->reinitialize();
    }
    TimerOutput::Scope scope(problem.get_timer(), "measurements");
    measurements->update(problem.time(), problem.time_step());
  }

  template <int dim>
  std::vector<std::string> ColumnCase<dim>::series_columns() const
  {
    return {"runout",
            "base_front",
            "height",
            "granular_max_velocity",
            "granular_area",
            "area_drift",
            "level_set_dofs",
            "level_set_iterations"};
  }

  template <int dim> std::vector<double> ColumnCase<dim>::measure()
  {
    runout         = measurements->runout();
    height         = measurements->height();
    area           = level_set->granular_area();
    granular_speed = measurements->granular_max_speed();
    base_front     = measurements->base_front();
    monitor->update(this->driver().time(),
                    runout,
                    height,
                    granular_speed,
                    measurements->max_tracer_displacement());
    return {runout,
            base_front,
            height,
            granular_speed,
            area,
            (area - area_initial) / area_initial,
            double(level_set->get_dof_handler().n_dofs()),
            double(level_set_iterations)};
  }

  template <int dim> std::string ColumnCase<dim>::progress_note() const
  {
    std::ostringstream note;
    note << "front " << std::setprecision(5) << runout << ", granular max|u| "
         << std::setprecision(3) << granular_speed << ", "
         << StabilityMonitor::name(monitor->get_verdict());
    return note.str();
  }

  template <int dim>
  std::optional<std::string> ColumnCase<dim>::stop_reason() const
  {
    if (monitor->get_verdict() == StabilityMonitor::Verdict::stable
        && stability.stop_when_stable)
      return std::string("stable verdict");
    if (monitor->get_verdict() == StabilityMonitor::Verdict::collapse
        && stability.stop_when_collapsed)
      return std::string("collapse verdict");
    if (stability.stop_when_stopped && monitor->stopped(this->driver().time()))
      return std::string("flow stopped");
    return std::nullopt;
  }

  template <int dim>
  double ColumnCase<dim>::maximum_time_step(const double cap) const
  {
    if (stability.stopped_time_step > 0.
        && monitor->stopped(this->driver().time()))
      return std::max(cap, stability.stopped_time_step);
    return cap;
  }

  template <int dim> bool ColumnCase<dim>::mark_cells_for_adaptation()
  {
    // The static bulk coarsens only once the failure surface has formed:
    // before "Static bulk start" the whole phase stays at the finest level.
    std::vector<bool> flowing;
    if (refinement.has_static_bulk()
        && this->driver().time() >= refinement.static_bulk_start)
    {
      const auto &flow = this->driver().get_flow();
      flowing          = flowing_cells(flow.get_dof_handler(),
                              flow.solution(),
                              refinement.flowing_strain_rate);
    }
    return mark_interface_cells(this->driver().get_triangulation(),
                                *level_set,
                                refinement,
                                flowing.empty() ? nullptr : &flowing)
           != 0;
  }

  template <int dim> void ColumnCase<dim>::prepare_fields_for_mesh_change()
  {
    level_set->prepare_for_coarsening_and_refinement();
  }

  template <int dim> void ColumnCase<dim>::finish_fields_after_mesh_change()
  {
    level_set->finish_coarsening_and_refinement();
  }

  template <int dim>
  std::vector<OutputField<dim>> ColumnCase<dim>::output_fields() const
  {
    return {
      {&level_set->get_dof_handler(), &level_set->solution(), "level_set"}};
  }

  template <int dim> PhaseAtPoints<dim> ColumnCase<dim>::phase_at_points() const
  {
    return [p = phase.get(), ls = level_set.get()](
             const typename DoFHandler<dim>::active_cell_iterator &cell,
             const std::vector<Point<dim>>                        &points,
             std::vector<double>                                  &H)
    {
      std::vector<double> phi;
      p->level_set_values_at(cell, points, phi);
      H.resize(points.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        H[q] = ls->heaviside(phi[q]);
    };
  }

  template <int dim>
  void ColumnCase<dim>::prepare_fields_for_serialization() const
  {
    level_set->prepare_for_serialization();
  }

  template <int dim> void ColumnCase<dim>::deserialize_fields()
  {
    level_set->deserialize();
  }

  template <int dim>
  void ColumnCase<dim>::save_state(slump::CheckpointRecord &record) const
  {
    const auto ls = level_set->get_time_state();
    record.set("column/level set time state",
               std::vector<double>(ls.begin(), ls.end()));
    record.set("column/initial granular area", area_initial);
    record.set("column/measurements", measurements->state());
    record.set("column/stability monitor", monitor->state());
  }

  template <int dim>
  void ColumnCase<dim>::load_state(const slump::CheckpointRecord &record)
  {
    const auto &ls = record.reals("column/level set time state");
    if (ls.size() != 4)
      throw slump::BadInput("checkpoint: the level set's time state has "
                            + std::to_string(ls.size())
                            + " values instead of 4");
    level_set->set_time_state({{ls[0], ls[1], ls[2], ls[3]}});
    area_initial = record.real("column/initial granular area");
    measurements->set_state(record.reals("column/measurements"));
    monitor->set_state(record.reals("column/stability monitor"));
  }

  template <int dim> void ColumnCase<dim>::finish()
  {
    const auto &run     = this->driver().run_context();
    const auto  surface = measurements->free_surface();
    line                = measurements->rupture_line();
    rupture_table       = measurements->rupture_table();
    finest_cell         = level_set->minimal_cell_edge();
    runout_connected    = measurements->connected_runout();
    corner              = measurements->corner_deformation(line,
                                              output.corner_margin
                                                * geometry.column_height,
                                              level_set->smoothing_width());
    if (run.is_root())
      write_polyline<dim>(run.output_file("free_surface.csv"), surface);
    measurements->write_moving_region(run.output_file("moving_region.csv"));
  }

  template <int dim> bool ColumnCase<dim>::stable() const
  {
    return monitor->get_verdict() != StabilityMonitor::Verdict::collapse;
  }

  template <int dim>
  void ColumnCase<dim>::fill_summary(slump::Summary &summary) const
  {
    const std::optional<double> none;
    const double R0 = geometry.column_width, H0 = geometry.column_height;
    auto         measured = [&](const bool ok, const double v)
    { return ok ? std::optional<double>(v) : none; };
    summary.set("verdict", StabilityMonitor::name(monitor->get_verdict()));
    summary.set("runout_initial", R0);
    summary.set("runout_final", runout);
    summary.set("runout_connected_final", runout_connected);
    summary.set("base_front_final", base_front);
    summary.set("height_initial", H0);
    summary.set("height_final", height);
    summary.set("max_displacement", monitor->max_displacement());
    summary.set("granular_area_initial", area_initial);
    summary.set("granular_area_final", area);
    summary.set("area_drift", (area - area_initial) / area_initial);
    summary.set("rupture_angle_deg", measured(line.measurable, line.angle_deg));
    summary.set("rupture_angle_eq5_deg",
                slump::rupture_angle(law.static_friction) * 180. / numbers::PI);
    summary.set("rupture_line_base_x",
                measured(line.measurable, line.intercept));
    summary.set("rupture_rows", (unsigned long)line.rows);
    for (const auto &entry : rupture_table)
    {
      std::ostringstream key;
      key << "rupture_angle_deg_thr" << entry.threshold_factor << "_win";
      if (entry.window > 0.)
        key << entry.window;
      else
        key << "run";
      summary.set(key.str(),
                  measured(entry.line.measurable, entry.line.angle_deg));
    }
    summary.set("corner_tracers", (unsigned long)corner.tracers);
    summary.set("corner_rms_deformation",
                measured(corner.measurable, corner.rms_residual));
    summary.set("corner_rms_size",
                measured(corner.measurable, corner.rms_size));
    summary.set("corner_translation",
                measured(corner.measurable, corner.translation));
    summary.set("corner_rotation_deg",
                measured(corner.measurable, corner.rotation_deg));
    summary.set("cohesive_length_over_H0",
                law.cohesive_length_over_H0
                  ? *law.cohesive_length_over_H0
                  : law.yield_stress / (law.density * gravity * H0));
    summary.set("critical_height_eq3",
                slump::critical_height(law.yield_stress
                                         / (law.density * gravity),
                                       law.static_friction));
    summary.set("finest_cell", finest_cell);
  }

  template <int dim> void ColumnCase<dim>::after_summary() const
  {
    if (output.write_png)
      slump::run_plot_script("slump-fem",
                             output.python,
                             "plot_column.py",
                             this->driver().run_context().output_directory());
  }

  template <int dim> std::string ColumnCase<dim>::result_line() const
  {
    std::ostringstream s;
    s << "column " << StabilityMonitor::name(monitor->get_verdict())
      << ": t = " << this->driver().time() << ", runout " << runout
      << " (R0 = " << geometry.column_width << "), height " << height
      << ", area drift " << (area - area_initial) / area_initial
      << ", rupture angle "
      << (line.measurable ? std::to_string(line.angle_deg) : "n/a") << " deg";
    return s.str();
  }

  template class ColumnCase<2>;
} // namespace slump::fem
