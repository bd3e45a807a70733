#pragma once

// The theory lines that bracket the continuum threshold of a column of the
// yield law |tau| = tau_c + mu_s P, for the two readings of that law as a
// Mohr-Coulomb material (column_stability.h: the paper's plane law
// tan(phi) = mu_s, c = tau_c, and the 2-D invariant law sin(phi) = mu_s,
// c = tau_c / cos(phi)), each with
//  - the planar wedge (column_stability.h), an upper bound of limit
//    analysis for the associated material, Eq. 3 for the plane law;
//  - the log-spiral mechanism (log_spiral_mechanism.h), a lower upper
//    bound;
//  - both again for Davis's reduced strength of a material dilating at psi
//    (non_associated_strength.h; psi = 0 for the incompressible continuum),
//    which turns the invariant law back into the plane law: its wedge is
//    Eq. 3 and its spiral the plane law's spiral.
// The associated upper bounds of the invariant law (the law slump solves)
// lie above the threshold of an associated material; the non-associated
// continuum may fail lower, and Davis's lines estimate by how much.

#include <slump/common/column_stability.h>

#include <limits>

namespace slump
{
  /// One reading of the law: its planar wedge and log-spiral thresholds.
  struct ThresholdPair
  {
    double wedge  = std::numeric_limits<double>::quiet_NaN();
    double spiral = std::numeric_limits<double>::quiet_NaN();
  };

  /// Every line for one column (heights in the unit of l_c).
  struct ThresholdLines
  {
    ThresholdPair plane_law;             // tan(phi) = mu_s, c = tau_c
    ThresholdPair invariant_law;         // sin(phi) = mu_s (NaN if mu_s >= 1)
    ThresholdPair plane_law_reduced;     // Davis (psi) of the plane law
    ThresholdPair invariant_law_reduced; // Davis (psi) of the invariant law
  };

  /// The lines for cohesive length l_c and static friction mu_s, for a
  /// column of the given width behind its free face bounded by `far_side`
  /// (width = +infinity: the vertical cut, whatever the far side), with
  /// Davis's reduction at dilatancy angle psi (radians, 0 <= psi <=
  /// atan(mu_s)).
  ThresholdLines threshold_lines(double  cohesive_length,
                                 double  static_friction,
                                 double  width,
                                 FarSide far_side,
                                 double  dilatancy_angle = 0.);

  /// The planar threshold of `material` in that column.
  double wedge_threshold(const MohrCoulombMaterial &material,
                         double                     width,
                         FarSide                    far_side);

  /// The log-spiral threshold of `material` in that column.
  double spiral_threshold(const MohrCoulombMaterial &material,
                          double                     width,
                          FarSide                    far_side);
} // namespace slump
