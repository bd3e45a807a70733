#pragma once

// The stability-theory report of `slump-theory`: every quantity of the
// common module for the values of a .prm file (or command-line flags), a
// table over a range of static friction coefficients, and the threshold
// lines of the stability map over a range of cohesive lengths.

#include <slump/common/column_stability.h>
#include <slump/common/summary_json.h>

#include <deal.II/base/parameter_handler.h>

#include <ostream>

namespace slump
{
  struct TheoryReport
  {
    // Material
    double static_friction = 0.38;
    double cohesive_length = 0.1; // l_c = tau_c / (rho g)
    double dilatancy_angle = 0.;  // psi, radians (Davis, Roscoe, Arthur)
    // Column
    double  height     = 1.;
    double  free_width = 2.;
    FarSide far_side   = FarSide::free_face;
    // Discrete bridge
    double discrete_slope        = 0.45; // H_c/d = k Bond
    double bond                  = 125.;
    double solid_fraction        = 0.82;
    double cohesive_coordination = 1.3;
    double bridge_friction       = 0.3; // mu_s assumed for the grains
    // Table
    double table_friction_min = 0.;
    double table_friction_max = 0.6;
    int    table_rows         = 7;
    // Map
    double map_max_cohesive_length = 0.5;
    int    map_rows                = 26;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);

    /// The report for the current values.
    void write(std::ostream &out) const;

    /// H_c/l_c, alpha and the bridge for mu_s over the table's range, as
    /// CSV (header line first).
    void write_table(std::ostream &out) const;

    /// Every quantity of write() as one JSON object (for scripts: the study
    /// report computes the bridge from measured k, phi and Z_c with it).
    void write_json(std::ostream &out) const;

    /// The threshold lines of the stability map (Fig. 6) for the column's
    /// width and far side: H_c of every line against l_c from 0 to the
    /// map's maximum, as CSV (header line first).
    void write_map(std::ostream &out) const;

  private:
    void write_threshold_lines(std::ostream &out) const;
    void write_rupture_angles(std::ostream &out) const;
    void write_table_lines(std::ostream &out, double static_friction) const;
    void write_json_lines(Summary &json) const;
  };
} // namespace slump
