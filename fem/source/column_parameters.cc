#include <slump/common/application.h>
#include <slump/common/checks.h>
#include <slump/fem/column_parameters.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    // std::invalid_argument from the checks becomes BadInput (exit 2) with
    // the subsection in front of the entry name.
    template <typename F> void checked(const std::string &section, F &&f)
    {
      try
      {
        f();
      }
      catch (const slump::BadInput &)
      {
        throw;
      }
      catch (const std::exception &e)
      {
        throw slump::BadInput(section + "/" + e.what());
      }
    }
  } // namespace

  // ------------------------------------------------------------------
  void ColumnGeometry::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Column");
    prm.declare_entry("Domain length",
                      "10",
                      Patterns::Double(0.),
                      "L_D: the domain is [0, L_D] x [0, Domain height], the "
                      "symmetry plane of the half column at x = 0 (boundary "
                      "id 0), the right wall at x = L_D (id 1), the base at "
                      "y = 0 (id 2), the open top (id 3). The paper: 10.");
    prm.declare_entry(
      "Domain height",
      "2.5",
      Patterns::Double(0.),
      "Height of the domain. The air above the column only has to keep "
      "the open top away from the granular phase: 2.5 H0 leaves 1.5 H0 of "
      "air above the initial column (whose height only decreases), where "
      "the air, 1000 times lighter, carries no stress that matters.");
    prm.declare_entry("Coarse cells along x",
                      "4",
                      Patterns::Integer(1),
                      "Coarse mesh subdivisions along x (cells should be "
                      "square: L_D / this = Domain height / Coarse cells "
                      "along y).");
    prm.declare_entry("Coarse cells along y",
                      "1",
                      Patterns::Integer(1),
                      "Coarse mesh subdivisions along y.");
    prm.declare_entry("Column width",
                      "2",
                      Patterns::Double(0.),
                      "R0: the half width of the column against the symmetry "
                      "plane (the paper's length unit of Table I).");
    prm.declare_entry("Column height",
                      "1",
                      Patterns::Double(0.),
                      "H0: the initial height of the column.");
    prm.declare_entry(
      "Contact line slip",
      "true",
      Patterns::Bool(),
      "Transport the level set, in the cells on the no-slip base, with the "
      "velocity at mid-height of the cell (the numerical slip of half a "
      "cell of a cell-centred VOF scheme), so that the granular front can "
      "advance along the base. false: the flow's velocity, zero on the "
      "base, which pins the contact line and leaves a film of air under "
      "the flowing grains.");
    prm.leave_subsection();
  }

  void ColumnGeometry::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Column");
    domain_length     = prm.get_double("Domain length");
    domain_height     = prm.get_double("Domain height");
    repetitions_x     = prm.get_integer("Coarse cells along x");
    repetitions_y     = prm.get_integer("Coarse cells along y");
    column_width      = prm.get_double("Column width");
    column_height     = prm.get_double("Column height");
    contact_line_slip = prm.get_bool("Contact line slip");
    prm.leave_subsection();
    checked("Column",
            [&]()
            {
              slump::require_positive("Domain length", domain_length);
              slump::require_positive("Domain height", domain_height);
              slump::require_positive("Column width", column_width);
              slump::require_positive("Column height", column_height);
              slump::require(column_width < domain_length,
                             "Column width",
                             column_width,
                             "must be smaller than the Domain length");
              slump::require(column_height < domain_height,
                             "Column height",
                             column_height,
                             "must be smaller than the Domain height");
            });
  }

  // ------------------------------------------------------------------
  void ColumnRheology::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Rheology");
    prm.declare_entry("Density",
                      "1",
                      Patterns::Double(0.),
                      "rho of the granular phase (Table I: 1).");
    prm.declare_entry("Static friction",
                      "0.38",
                      Patterns::Double(0.),
                      "mu_s of Eq. 7 (Jop et al.: 0.38).");
    prm.declare_entry("Friction increment",
                      "0.26",
                      Patterns::Double(0.),
                      "dmu of Eq. 7 (0.26).");
    prm.declare_entry("Reference inertial number",
                      "0.279",
                      Patterns::Double(0.),
                      "I0 of Eq. 7 (0.279).");
    prm.declare_entry("Grain diameter over R0",
                      "0.0333333333333333",
                      Patterns::Double(0.),
                      "d / R0 (the paper: 30 grains across R0, 1/30).");
    prm.declare_entry(
      "Cohesive length over H0",
      "0.1",
      Patterns::Double(0.),
      "l_c / H0 with l_c = tau_c / (rho g) (Eq. 4): the yield stress is "
      "tau_c = (l_c/H0) H0 rho |g|. The paper's Fig. 4: 0.1; 0 is the dry "
      "column. Eq. 3 puts the threshold at H_c = 4 l_c / (sqrt(mu_s^2 + 1) "
      "- mu_s), i.e. l_c / H0 = 0.172 for mu_s = 0.38.");
    prm.declare_entry("Maximum viscosity",
                      "100",
                      Patterns::Double(0.),
                      "eta_max of Eq. 10 (the paper: 100).");
    prm.declare_entry("Minimum viscosity",
                      "-1",
                      Patterns::Double(),
                      "Floor of the granular viscosity; a negative value "
                      "selects the reference code's sqrt(d^3).");
    prm.declare_entry("Minimum strain rate",
                      "1e-12",
                      Patterns::Double(0.),
                      "gamma_dot floor before (tau_c + mu P)/gamma_dot: at "
                      "rest the viscosity is eta_max.");
    prm.declare_entry("Viscosity cap",
                      "minimum",
                      Patterns::Selection("minimum|harmonic"),
                      "minimum: the paper's min(eta_p, eta_max); harmonic: "
                      "1/(1/(eta_p + eta_min) + 1/eta_max).");
    prm.leave_subsection();
  }

  void ColumnRheology::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Rheology");
    density                 = prm.get_double("Density");
    static_friction         = prm.get_double("Static friction");
    friction_increment      = prm.get_double("Friction increment");
    reference_inertial      = prm.get_double("Reference inertial number");
    grain_diameter_over_R0  = prm.get_double("Grain diameter over R0");
    cohesive_length_over_H0 = prm.get_double("Cohesive length over H0");
    maximum_viscosity       = prm.get_double("Maximum viscosity");
    minimum_viscosity       = prm.get_double("Minimum viscosity");
    minimum_strain_rate     = prm.get_double("Minimum strain rate");
    cap                     = prm.get("Viscosity cap");
    prm.leave_subsection();
    checked("Rheology",
            [&]()
            {
              slump::require_positive("Density", density);
              slump::require_positive("Reference inertial number",
                                      reference_inertial);
              slump::require_positive("Grain diameter over R0",
                                      grain_diameter_over_R0);
              slump::require_positive("Maximum viscosity", maximum_viscosity);
              slump::require_positive("Minimum strain rate",
                                      minimum_strain_rate);
            });
  }

  slump::MuIRheology ColumnRheology::law(const double R0, const double H0) const
  {
    slump::MuIRheology r;
    r.static_friction    = static_friction;
    r.friction_increment = friction_increment;
    r.reference_inertial = reference_inertial;
    r.grain_diameter     = grain_diameter_over_R0 * R0;
    r.density            = density;
    r.yield_stress       = cohesive_length_over_H0 * H0 * density * gravity;
    r.maximum_viscosity  = maximum_viscosity;
    // The reference code's floor sqrt(d^3) ~ rho d sqrt(g d) in Table I.
    r.minimum_viscosity   = minimum_viscosity < 0.
                              ? std::sqrt(std::pow(r.grain_diameter, 3))
                              : minimum_viscosity;
    r.minimum_strain_rate = minimum_strain_rate;
    r.cap = cap == "harmonic" ? slump::MuIRheology::Cap::harmonic
                              : slump::MuIRheology::Cap::minimum;
    checked("Rheology", [&]() { r.check(); });
    return r;
  }

  // ------------------------------------------------------------------
  void StabilityParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Stability");
    prm.declare_entry(
      "Displacement threshold",
      "0.05",
      Patterns::Double(0.),
      "A column has collapsed once its front (runout at the base) or its "
      "top has moved by more than this fraction of H0. The creep allowed "
      "by eta_max moves a stable column by ~ stress/eta_max * t * H0: "
      "~0.005 H0 by t = 5 in the resolved reference run (numerics.md), ten "
      "times below; a collapse moves the front by O(R0).");
    prm.declare_entry(
      "Velocity threshold",
      "0.01",
      Patterns::Double(0.),
      "In sqrt(g R0): the paper's 1e-2 sqrt(g R0). A column whose "
      "granular max |u| stays below it (and decays) is creeping, not "
      "flowing.");
    prm.declare_entry("Minimum decision time",
                      "0.5",
                      Patterns::Double(0.),
                      "In sqrt(R0/g): no 'stable' verdict before this time "
                      "(the initial hydrostatic state needs a few "
                      "gravitational times sqrt(H0/g) to load the wedge).");
    prm.declare_entry("Window",
                      "0.25",
                      Patterns::Double(0.),
                      "In sqrt(R0/g): the granular max |u| must not have "
                      "grown over this window for a 'stable' verdict.");
    prm.declare_entry("Stop when stable",
                      "true",
                      Patterns::Bool(),
                      "End the run as soon as the verdict 'stable' is "
                      "certain (creep below the thresholds, decaying, and "
                      "the creep extrapolated to the end time still below "
                      "the displacement threshold).");
    prm.declare_entry(
      "Stop when stopped",
      "false",
      Patterns::Bool(),
      "End a collapse once the flow has stopped (granular max |u| below "
      "the velocity threshold over a window); the front then creeps by "
      "~1e-5 R0 only (the paper's Fig. 3).");
    prm.leave_subsection();
  }

  void StabilityParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Stability");
    displacement_threshold = prm.get_double("Displacement threshold");
    velocity_threshold     = prm.get_double("Velocity threshold");
    minimum_decision_time  = prm.get_double("Minimum decision time");
    window                 = prm.get_double("Window");
    stop_when_stable       = prm.get_bool("Stop when stable");
    stop_when_stopped      = prm.get_bool("Stop when stopped");
    prm.leave_subsection();
    checked("Stability",
            [&]()
            {
              slump::require_positive("Displacement threshold",
                                      displacement_threshold);
              slump::require_positive("Velocity threshold", velocity_threshold);
            });
  }

  // ------------------------------------------------------------------
  void CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    prm.declare_entry("Interval",
                      "50",
                      Patterns::Integer(0),
                      "Write a checkpoint (mesh by p4est, every solution and "
                      "history vector, the time-step state) every N steps "
                      "into OUTPUT/checkpoint (two alternating slots, the "
                      "last complete one named in checkpoint/last). 0: only "
                      "on SIGINT/SIGTERM.");
    prm.declare_entry("Resume",
                      "true",
                      Patterns::Bool(),
                      "Resume from the last checkpoint of the output "
                      "directory when there is one.");
    prm.leave_subsection();
  }

  void CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    interval = prm.get_integer("Interval");
    resume   = prm.get_bool("Resume");
    prm.leave_subsection();
  }

  // ------------------------------------------------------------------
  void ColumnOutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Directory",
                      "output-column",
                      Patterns::Anything(),
                      "Output directory (created if absent): time_series.csv, "
                      "free_surface.csv, initial_surface.csv, "
                      "moving_region.csv, solution-*.pvtu + solution.pvd, "
                      "summary.json, checkpoint/.");
    prm.declare_entry("Field interval",
                      "0.5",
                      Patterns::Double(0.),
                      "Write the fields (velocity, pressure, level set, "
                      "phase, inertial number, viscosity, strain rate, MPI "
                      "partition) every this much simulated time (0: only "
                      "the initial and final fields).");
    prm.declare_entry("Write fields",
                      "true",
                      Patterns::Bool(),
                      "false: no VTU at all (tests, benchmarks).");
    prm.declare_entry("Write PNG",
                      "false",
                      Patterns::Bool(),
                      "Run the plot script at the end (final shape over the "
                      "initial one, final_shape.png).");
    prm.declare_entry("Python",
                      "/usr/bin/python3",
                      Patterns::Anything(),
                      "Interpreter of the plot script.");
    prm.declare_entry("Plot script",
                      "",
                      Patterns::Anything(),
                      "Path of scripts/plot_column.py, relative to the "
                      "directory of the parameter file unless absolute "
                      "(empty: the PNG is not made).");
    prm.declare_entry(
      "Rupture samples along x",
      "80",
      Patterns::Integer(2),
      "Lattice of fixed points in the initial column [0, R0] x [0, H0] "
      "where the maximum speed over the run is recorded: the region that "
      "moved faster than the rupture threshold and the rupture line.");
    prm.declare_entry("Rupture samples along y",
                      "40",
                      Patterns::Integer(2),
                      "Rows of that lattice.");
    prm.declare_entry("Rupture threshold",
                      "0.01",
                      Patterns::Double(0.),
                      "In sqrt(g R0): the paper's 1e-2 (Fig. 4 dashed line).");
    prm.declare_entry(
      "Rupture detection time",
      "0",
      Patterns::Double(0.),
      "Simulated time up to which the lattice records the speeds that "
      "define the moved region and the rupture line (0: the whole run). "
      "A dry column keeps failing behind its first rupture surface, so the "
      "region moved over the whole run ends at a lower angle than the "
      "incipient failure; a time early in the collapse measures the first "
      "surface (doc/column.md, the rupture angle against the detection "
      "time).");
    prm.declare_entry(
      "Corner margin",
      "0.4",
      Patterns::Double(0.),
      "In H0: the corner whose deformation is measured is made of the "
      "material points above the rupture line farther than this from it "
      "(and farther than the interface half-width from the free faces). "
      "The regularised law spreads the shear over a band ~0.3-0.4 H0 wide "
      "at the reference resolution (doc/column.md, the tracers' "
      "deformation against this margin).");
    prm.leave_subsection();
  }

  void ColumnOutputParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    directory              = prm.get("Directory");
    field_interval         = prm.get_double("Field interval");
    write_fields           = prm.get_bool("Write fields");
    write_png              = prm.get_bool("Write PNG");
    python                 = prm.get("Python");
    plot_script            = prm.get("Plot script");
    rupture_samples_x      = prm.get_integer("Rupture samples along x");
    rupture_samples_y      = prm.get_integer("Rupture samples along y");
    rupture_threshold      = prm.get_double("Rupture threshold");
    corner_margin          = prm.get_double("Corner margin");
    rupture_detection_time = prm.get_double("Rupture detection time");
    prm.leave_subsection();
    if (directory.empty())
      throw slump::BadInput("Output/Directory: must not be empty");
  }

  // ------------------------------------------------------------------
  template <int dim>
  void ColumnParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Problem",
                      "column collapse",
                      Patterns::Selection("column collapse"),
                      "Selects the two-phase column collapse of slump-fem "
                      "(files without this entry run the single-phase "
                      "driver).");
    prm.declare_entry("Dimension",
                      "2",
                      Patterns::Integer(2, 2),
                      "Space dimension of the column (2: the paper's plane "
                      "column; the measurements are written for 2-D).");
    prm.declare_entry("Case name",
                      "column",
                      Patterns::Anything(),
                      "\"case\" of summary.json.");
    ColumnGeometry::declare_parameters(prm);
    ColumnRheology::declare_parameters(prm);
    Equations<dim>::declare_parameters(prm);
    BoundaryConditions<dim>::declare_parameters(prm);
    TimeSteppingParameters::declare_parameters(prm);
    NonlinearSolverParameters::declare_parameters(prm);
    LinearSolverParameters::declare_parameters(prm);
    LevelSetParameters::declare_parameters(prm);
    InterfaceRefinementParameters::declare_parameters(prm);
    StabilityParameters::declare_parameters(prm);
    CheckpointParameters::declare_parameters(prm);
    ColumnOutputParameters::declare_parameters(prm);

    // Defaults of the reference case (the Basilisk example): symmetry
    // plane and free-slip right wall, no-slip base, open top; CFL 0.8,
    // dt <= 0.025, t_end = 5.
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
  }

  template <int dim>
  void ColumnParameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    case_name = prm.get("Case name");
    geometry.parse_parameters(prm);
    equations.parse_parameters(prm);
    rheology.parse_parameters(prm);
    rheology.gravity = equations.gravity.norm();
    boundary.parse_parameters(prm);
    time_stepping.parse_parameters(prm);
    if (time_stepping.mode != TimeSteppingParameters::Mode::transient)
      throw slump::BadInput("Time stepping/Mode: the column collapse needs "
                            "'transient'");
    nonlinear.parse_parameters(prm);
    linear.parse_parameters(prm);
    checked("Level set", [&]() { level_set.parse_parameters(prm); });
    checked("Mesh refinement",
            [&]()
            {
              refinement.parse_parameters(prm);
              refinement.check_band_width(time_stepping.cfl);
            });
    stability.parse_parameters(prm);
    checkpoint.parse_parameters(prm);
    output.parse_parameters(prm);
    // The driver reinitialises the level set itself on its own step count
    // (so that a resumed run reinitialises at the same steps as an
    // uninterrupted one); the level set's own counter is switched off.
    reinitialization_interval           = level_set.reinitialization_interval;
    level_set.reinitialization_interval = 0;
    // The column's phases: the level set blends the air properties of
    // "Level set" with the granular density of "Rheology".
  }

  bool is_column_parameter_file(const std::string &parameter_file)
  {
    ParameterHandler prm;
    prm.declare_entry("Problem", "", Patterns::Anything());
    try
    {
      prm.parse_input(parameter_file, "", /*skip_undefined=*/true);
      return prm.get("Problem") == "column collapse";
    }
    catch (...)
    {
      return false;
    }
  }

  template struct ColumnParameters<2>;
} // namespace slump::fem
