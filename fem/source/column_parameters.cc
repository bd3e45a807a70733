#include <slump/common/checks.h>
#include <slump/common/errors.h>
#include <slump/fem/column_parameters.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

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
    slump::check_entries_of(
      "Column",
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
      "~0.005 H0 by t = 5 in a resolved run of the reference code, ten "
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
      "the velocity threshold over a window); the front then only creeps, "
      "at the regularised law's ~stress / eta_max (5e-4 sqrt(g R0) at "
      "eta_max = 100 for the paper's Fig. 4 case, doc/column.md).");
    prm.declare_entry(
      "Stop when collapsed",
      "false",
      Patterns::Bool(),
      "End the run as soon as the verdict 'collapse' is reached (the "
      "displacement above its threshold): that verdict is final, so a "
      "threshold study (bisection on the verdict) loses nothing by it and "
      "saves the rest of every collapse; the deposit, runout and rupture "
      "angle are then those of that moment, not of the final state.");
    prm.declare_entry(
      "Maximum time step when stopped",
      "0",
      Patterns::Double(0.),
      "Once a collapse has stopped (as for 'Stop when stopped'), the time "
      "step may grow (by 'Time stepping/Maximum step growth' a step, within "
      "the CFL limit) up to this cap instead of 'Time stepping/Maximum time "
      "step': the deposit only creeps, and the cap that resolves the "
      "collapse buys nothing there. 0: the driver's cap throughout.");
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
    stop_when_collapsed    = prm.get_bool("Stop when collapsed");
    stopped_time_step      = prm.get_double("Maximum time step when stopped");
    prm.leave_subsection();
    slump::check_entries_of("Stability",
                            [&]()
                            {
                              slump::require_positive("Displacement threshold",
                                                      displacement_threshold);
                              slump::require_positive("Velocity threshold",
                                                      velocity_threshold);
                            });
  }

  // ------------------------------------------------------------------
  void ColumnOutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Write PNG",
                      "false",
                      Patterns::Bool(),
                      "At the end, plot the final shape over the initial one "
                      "into final_shape.png (share/slump/plot_column.py, "
                      "installed next to slump-fem).");
    prm.declare_entry("Python",
                      "/usr/bin/python3",
                      Patterns::Anything(),
                      "Interpreter (with matplotlib) of the plot script.");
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
    write_png              = prm.get_bool("Write PNG");
    python                 = prm.get("Python");
    rupture_samples_x      = prm.get_integer("Rupture samples along x");
    rupture_samples_y      = prm.get_integer("Rupture samples along y");
    rupture_threshold      = prm.get_double("Rupture threshold");
    corner_margin          = prm.get_double("Corner margin");
    rupture_detection_time = prm.get_double("Rupture detection time");
    prm.leave_subsection();
  }
} // namespace slump::fem
