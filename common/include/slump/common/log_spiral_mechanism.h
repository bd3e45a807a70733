#pragma once

// The rotational (log-spiral) mechanism of limit analysis for a vertical
// face of a rigid-plastic Mohr-Coulomb material with the associated flow
// rule (Drucker & Prager, Q. Appl. Math. 10, 157-165, 1952; Chen, Limit
// Analysis and Soil Plasticity, Elsevier 1975, the vertical cut).
//
// A rigid block above a curve through the toe rotates about a pole O at
// angular velocity Omega; the material below the curve stays at rest. The
// associated flow rule requires the velocity jump to make the angle phi
// with the curve, away from the material at rest, which makes the curve a
// log spiral r(theta) = r_h exp(-(theta_h - theta) tan(phi)) about O (a
// circle at phi = 0). The jump |v| = Omega r dissipates c cos(phi) |v| per
// unit length and ds = r dtheta / cos(phi), so the plastic work rate is
// D = c Omega int r^2 dtheta; the weight works at rho g Omega M, M the
// moment of the block's area about the vertical through O. By the upper
// bound theorem a column whose block has rho g M >= D collapses, so the
// smallest height at which some spiral balances is an upper bound on the
// critical height. Planes are the limit of spirals of vanishing sweep about
// a distant pole, so the bound never lies above the planar wedge
// (column_stability.h); for the vertical cut it is 3.83 c/(rho g) at
// phi = 0 against the wedge's 4 (Drucker & Prager 1952), and close to
// 3.83 (c/(rho g)) tan(pi/4 + phi/2) for phi > 0 (Chen 1975).

#include <slump/common/column_stability.h>

#include <array>
#include <limits>
#include <string>

namespace slump
{
  /// The shape of a log spiral through the toe, independent of its size.
  /// Polar angles are measured at the pole from the downward vertical,
  /// positive toward the free face; the spiral runs from the toe, at
  /// theta_h, back into the column to theta_0 = theta_h - sweep.
  struct LogSpiralShape
  {
    double toe_angle = 0.; // theta_h
    double sweep     = 0.; // theta_h - theta_0 > 0
  };

  /// A log spiral through the toe of a vertical free face, in the column's
  /// frame: toe at the origin, free face x = 0, the column at x < 0 on a
  /// rigid base y = 0, in units of the pole-to-toe distance r_h.
  class LogSpiral
  {
  public:
    LogSpiral(double                friction_angle,
              const LogSpiralShape &shape,
              double                toe_radius);

    std::array<double, 2> pole() const;
    std::array<double, 2> point(double theta) const;
    double                radius(double theta) const;
    double                exit_angle() const; // theta_0

    /// The spiral rises from the toe into the column and crosses every
    /// height once: theta_h in (phi - pi/2, phi] (below phi it would first
    /// dip under the base, which is rigid) and theta_0 >= phi - pi. Every
    /// other member function assumes this.
    bool rises_from_toe() const;

    /// Height of the spiral's far end theta_0 above the toe.
    double exit_height() const;

    /// Horizontal distance from the face to the far end.
    double exit_distance() const;

    /// Largest horizontal distance from the face along the spiral (the
    /// far end, or the spiral's leftmost point theta = phi - pi/2).
    double reach() const;

    /// D / (c Omega) = int r^2 dtheta over the spiral.
    double dissipation() const;

    /// M = int int (x_O - x) dA over the region between the spiral and the
    /// face, up to the exit height; rho g Omega M is the power of its
    /// weight.
    double weight_moment() const;

  private:
    double         friction_angle;
    LogSpiralShape shape;
    double         toe_radius;
  };

  /// The most dangerous rotational mechanism and the height at which it
  /// balances (the upper bound), with the geometry of its spiral.
  struct LogSpiralBound
  {
    double         critical_height = std::numeric_limits<double>::infinity();
    LogSpiralShape shape;
    double         toe_radius    = 0.;    // pole-to-toe distance r_h
    double         exit_distance = 0.;    // face to where the spiral leaves
    double         exit_height   = 0.;    // that point's height
    double         reach         = 0.;    // widest extent of the block
    bool           truncated     = false; // leaves through the far face

    /// Angle of the chord from the toe to the exit point with the
    /// horizontal (radians), the rupture line the mechanism draws.
    double chord_angle() const;

    /// One-line description.
    std::string describe() const;
  };

  /// The spiral of `shape` at the size at which its block, reaching the
  /// top, balances (rho g s^3 M = c s^2 D fixes the size s); infinite
  /// critical height where the shape is no mechanism (it does not rise
  /// from the toe, leaves in front of the face, or its weight does no
  /// work).
  LogSpiralBound log_spiral_top_exit(const MohrCoulombMaterial &material,
                                     const LogSpiralShape      &shape);

  /// The spiral of `shape` sized to leave through a free far face at
  /// distance `width` from the free face, while still moving away from it:
  /// the block above it carries the column's whole width, its moment grows
  /// linearly with the column height, and the critical height is where it
  /// balances (never below the exit point).
  LogSpiralBound
  log_spiral_through_far_face(const MohrCoulombMaterial &material,
                              const LogSpiralShape      &shape,
                              double                     width);

  /// Vertical cut (a face of unlimited width behind it): the minimum over
  /// every spiral through the toe that leaves through the top.
  LogSpiralBound log_spiral_vertical_cut(const MohrCoulombMaterial &material);

  /// A column of finite width behind its free face: spirals that leave
  /// through the top must do so within the width (their whole block inside
  /// the column); with a free far face, spirals may also leave through it
  /// and carry the whole width above them, the rotational counterpart of
  /// analyse_column()'s truncated planes. Equals the vertical cut for wide
  /// columns, never lies above the planar threshold of the same column
  /// (critical_height_of_finite_column() or
  /// critical_height_of_half_column()), and is infinite when no spiral
  /// fits a half column.
  LogSpiralBound log_spiral_column(const MohrCoulombMaterial &material,
                                   double                     width,
                                   FarSide                    far_side);
} // namespace slump
