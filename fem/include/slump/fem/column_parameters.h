#pragma once

// Parameters of the two-phase granular column collapse (the paper's
// Section II) besides those of the driver and of the level set: the
// geometry of the domain and of the column, the stability verdict, and the
// measurements and the PNG of the output. The granular phase's law is the
// mu(I) schema of "Material model" (material_model.h), its grain size and
// cohesion given relative to the column (d/R0, l_c/H0) as the paper does.
//
// Units: the paper's Table I (rho = g = 1); lengths in the units of the
// .prm (the paper's case: L_D = 10, H0 = 1, R0 = 2), the velocity scale
// sqrt(g R0) and the time scale sqrt(R0 / g) are used for the thresholds.

#include <deal.II/base/parameter_handler.h>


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
    bool   stop_when_collapsed    = false;
    double stopped_time_step      = 0.; // 0: the driver's cap throughout

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Subsection "Output": the column's measurements and its PNG (the
  /// output directory and the fields are the driver's).
  struct ColumnOutputParameters
  {
    bool         write_png              = false;
    std::string  python                 = "/usr/bin/python3";
    unsigned int rupture_samples_x      = 80; // lattice in the initial column
    unsigned int rupture_samples_y      = 40;
    double       rupture_threshold      = 0.01; // in sqrt(g R0)
    double       corner_margin          = 0.4;  // in H0
    double       rupture_detection_time = 0.;   // 0: the whole run

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace slump::fem
