#pragma once

// Parameters of the two-phase granular column collapse (issue 6, the
// paper's Section II): geometry of the domain and of the column, the
// rheology of the granular phase, the measurements, the stability verdict,
// checkpoints and output. The flow solver's own parameter classes (time
// stepping, nonlinear and linear solvers, boundary conditions, gravity) and
// the level set's (level set, mesh refinement) are declared next to these
// in the same ParameterHandler, so one .prm file configures the whole run.
//
// Units: the paper's Table I (rho = g = 1); lengths in the units of the
// .prm (the paper's case: L_D = 10, H0 = 1, R0 = 2), the velocity scale
// sqrt(g R0) and the time scale sqrt(R0 / g) are used for the thresholds.

#include <deal.II/base/parameter_handler.h>

#include <slump/common/mu_i_rheology.h>
#include <slump/fem/boundary_conditions.h>
#include <slump/fem/equations.h>
#include <slump/fem/interface_refinement.h>
#include <slump/fem/level_set.h>
#include <slump/fem/linear_solver.h>
#include <slump/fem/nonlinear_solver_parameters.h>
#include <slump/fem/time_stepping.h>

#include <string>

namespace slump::fem
{
  /// Subsection "Column": domain, column and coarse mesh.
  struct ColumnGeometry
  {
    double       domain_length     = 10.;  // L_D (x from 0, symmetry plane)
    double       domain_height     = 2.5;  // open top at y = domain_height
    unsigned int repetitions_x     = 4;    // coarse cells along x
    unsigned int repetitions_y     = 1;    // coarse cells along y
    double       column_width      = 2.;   // R0 (half width, symmetry at x = 0)
    double       column_height     = 1.;   // H0
    bool         contact_line_slip = true; // level-set transport on the base

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Subsection "Rheology": the granular phase's regularised cohesive
  /// mu(I) law, with the grain size and the cohesion given as the paper
  /// gives them (d / R0 and l_c / H0).
  struct ColumnRheology
  {
    double      density                 = 1.;
    double      gravity                 = 1.; // |g|, for tau_c = l_c rho g
    double      static_friction         = 0.38;
    double      friction_increment      = 0.26;
    double      reference_inertial      = 0.279;
    double      grain_diameter_over_R0  = 1. / 30.;
    double      cohesive_length_over_H0 = 0.1;
    double      maximum_viscosity       = 100.;
    double      minimum_viscosity       = -1.; // < 0: sqrt(d^3)
    double      minimum_strain_rate     = 1e-12;
    std::string cap                     = "minimum";

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);

    /// The common/ law for a column of width R0 and height H0.
    slump::MuIRheology law(double R0, double H0) const;
  };

  /// Subsection "Stability": the verdict collapse / stable and the early
  /// stop (see column_stability_monitor.h for the criterion).
  struct StabilityParameters
  {
    double displacement_threshold = 0.05; // in H0
    double velocity_threshold     = 0.01; // in sqrt(g R0)
    double minimum_decision_time  = 0.5;  // in sqrt(R0 / g)
    double window                 = 0.25; // in sqrt(R0 / g)
    bool   stop_when_stable       = true;
    bool   stop_when_stopped      = false;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Subsection "Checkpoint".
  struct CheckpointParameters
  {
    unsigned int interval = 0; // steps; 0: only on SIGINT/SIGTERM
    bool         resume   = true;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Subsection "Output".
  struct ColumnOutputParameters
  {
    std::string  directory              = "output-column";
    double       field_interval         = 0.5; // simulated time; 0: none
    bool         write_fields           = true;
    bool         write_png              = false;
    std::string  python                 = "/usr/bin/python3";
    std::string  plot_script            = "";
    unsigned int rupture_samples_x      = 80; // lattice in the initial column
    unsigned int rupture_samples_y      = 40;
    double       rupture_threshold      = 0.01; // in sqrt(g R0)
    double       corner_margin          = 0.4;  // in H0
    double       rupture_detection_time = 0.;   // 0: the whole run

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Everything a column run reads.
  template <int dim> struct ColumnParameters
  {
    std::string                   case_name = "column";
    ColumnGeometry                geometry;
    ColumnRheology                rheology;
    Equations<dim>                equations;
    BoundaryConditions<dim>       boundary;
    TimeSteppingParameters        time_stepping;
    NonlinearSolverParameters     nonlinear;
    LinearSolverParameters        linear;
    LevelSetParameters            level_set;
    InterfaceRefinementParameters refinement;
    StabilityParameters           stability;
    CheckpointParameters          checkpoint;
    ColumnOutputParameters        output;
    /// The parameter file (relative paths of the plot script are taken
    /// from its directory).
    std::string parameter_file;
    /// "Level set/Reinitialization interval", applied by the driver.
    unsigned int reinitialization_interval = 10;

    /// The whole parameter set of a column run, including the top-level
    /// entries "Problem" and "Dimension".
    static void declare_parameters(dealii::ParameterHandler &prm);
    /// Throws slump::BadInput naming the entry on a bad value.
    void parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Whether @p parameter_file has the top-level entry
  /// "set Problem = column collapse" (false if it cannot be read).
  bool is_column_parameter_file(const std::string &parameter_file);
} // namespace slump::fem
