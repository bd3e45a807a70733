#pragma once

// Stability of a vertical cohesive column (the paper's Section I, Fig. 1).
//
// A wedge above a plane through the toe of the free face, at angle alpha
// to the horizontal, slides when its weight overcomes cohesion and friction
// on the plane. For a Mohr-Coulomb material of cohesion c and friction angle
// phi, the limit height of a column whose wedge fits inside it is
//   H_0(alpha) = 2 c cos(phi) / (rho g cos(alpha) sin(alpha - phi)),
// minimal at alpha* = pi/4 + phi/2 (Eq. 5), where it equals
//   H_c = 4 (c / rho g) cos(phi) / (1 - sin(phi)).
//
// Two readings of the continuum law |tau| = tau_c + mu_s P lead to two
// Mohr-Coulomb materials:
//  - the paper's (Eq. 3): the law holds on the failure plane, tan(phi) =
//    mu_s and c = tau_c, so H_c = 4 l_c / (sqrt(mu_s^2 + 1) - mu_s);
//  - the 2-D stress invariants (|tau| the radius of Mohr's circle, P its
//    centre): sin(phi) = mu_s and c = tau_c / cos(phi), so
//    H_c = 4 l_c / (1 - mu_s) (needs mu_s < 1).
// Which one a regularised continuum column follows is measured by the
// continuum stability map.

#include <string>

namespace slump
{
  /// Eq. 4: l_c = tau_c / (rho g).
  double cohesive_length(double yield_stress, double density, double gravity);

  /// A rigid-plastic Mohr-Coulomb material, in units of rho g (its cohesion
  /// is given as a length c / (rho g)).
  struct MohrCoulombMaterial
  {
    double cohesion_length = 0.; // c / (rho g)
    double friction_angle  = 0.; // phi, radians

    /// The paper's reading (Eq. 3): tan(phi) = mu_s, c = tau_c.
    static MohrCoulombMaterial from_plane_law(double cohesive_length,
                                              double static_friction);

    /// The 2-D invariant reading: sin(phi) = mu_s, c = tau_c / cos(phi).
    static MohrCoulombMaterial from_invariant_law(double cohesive_length,
                                                  double static_friction);

    /// Eq. 5: alpha* = pi/4 + phi/2, the angle of the critical plane.
    double rupture_angle() const;

    /// H_0(alpha) of the untruncated wedge (alpha in (phi, pi/2)).
    double wedge_height(double alpha) const;

    /// H_c = min over alpha of wedge_height = wedge_height(rupture_angle()).
    double critical_height() const;
  };

  /// Eq. 3: H_c = 4 l_c / (sqrt(mu_s^2 + 1) - mu_s).
  double critical_height(double cohesive_length, double static_friction);

  /// H_c = 4 l_c / (1 - mu_s), the same wedge with the 2-D invariant law.
  double critical_height_invariant_law(double cohesive_length,
                                       double static_friction);

  /// Eq. 5: alpha = atan(mu_s)/2 + pi/4 (radians).
  double rupture_angle(double static_friction);

  /// The paper's wedge height H_0(alpha) for any alpha in (atan mu_s, pi/2):
  /// l_c / cos(alpha) * 2 cos(atan mu_s) / sin(alpha - atan mu_s).
  double
  wedge_height(double cohesive_length, double static_friction, double alpha);

  /// Verdict of the limit analysis of a finite column.
  struct ColumnStability
  {
    bool        stable         = true;
    double      critical_angle = 0.;    // alpha of the most dangerous plane
    double      safety_factor  = 0.;    // resisting / driving force on it
    bool        truncated      = false; // that plane exits the far face
    std::string mechanism;              // human-readable description
  };

  /// Limit analysis of a rectangular column of height H0 whose failure
  /// wedge can extend over a horizontal width `free_width` from the free
  /// face before it reaches the opposite free face (the full width of a
  /// column with both faces free).
  ///
  /// Planes through the toe of the free face are scanned over alpha in
  /// (phi, pi/2). A plane with H0 / tan(alpha) <= free_width cuts the top
  /// surface (the triangular wedge of Fig. 1); a flatter one would leave
  /// the column through the opposite face at height free_width tan(alpha)
  /// and carry the trapezoid above it: weight
  /// rho g (W H0 - W^2 tan(alpha) / 2), plane length W / cos(alpha). Planes
  /// above the toe carry less weight on the same length and are never more
  /// dangerous. The column is stable when, on every plane, cohesion c L
  /// plus friction tan(phi) N resists the driving weight component. For a
  /// wide column this reduces to H0 < H_c (Eq. 3). A narrower column
  /// cannot hold Eq. 3's wedge: flatter planes are truncated by the
  /// opposite face and carry the whole width above them, so the column is
  /// weaker than Eq. 3 says. This starts already somewhat above the width
  /// H_c / tan(alpha*) of the critical wedge (full_wedge_width() gives the
  /// exact width) and the threshold falls with the width, to H_c / 2 for a
  /// slender column (c cos(phi) / (cos(alpha) sin(alpha - phi)), minimal at
  /// Eq. 5's angle).
  ColumnStability analyse_column(const MohrCoulombMaterial &material,
                                 double                     height,
                                 double                     free_width);

  /// Smallest height H0 at which analyse_column() fails for the given free
  /// width (bisection to a relative tolerance); equals critical_height()
  /// for wide columns.
  double critical_height_of_finite_column(const MohrCoulombMaterial &material,
                                          double                     free_width,
                                          double relative_tolerance = 1e-10);

  /// What bounds a column of finite width on the side opposite its free
  /// face.
  enum class FarSide
  {
    /// A second free face (a column standing free on both sides, the width
    /// being its full width): a mechanism may leave through it.
    free_face,
    /// The mid-plane of a symmetric column (the paper's continuum runs
    /// solve the half column [0, R0] with u_x = 0 on x = 0): a smooth wall
    /// that no rotating or sliding rigid block may cross, so a mechanism
    /// must leave through the top within the width.
    symmetry_plane
  };

  /// Planar threshold of a half column whose symmetry plane lies at
  /// `half_width` from the free face: only wedges leaving through the top
  /// within the half width count, i.e. planes through the toe with
  /// H_0(alpha) / tan(alpha) <= half_width. That width,
  /// 2 c cos(phi) / (rho g sin(alpha) sin(alpha - phi)), falls with alpha,
  /// so the threshold is critical_height() when Eq. 5's wedge fits and
  /// H_0(alpha_W) above it otherwise, alpha_W the angle of the plane
  /// through the far top corner; no plane fits (+infinity) below
  /// half_width = 2 c / (rho g).
  double critical_height_of_half_column(const MohrCoulombMaterial &material,
                                        double                     half_width);

  /// The smallest free width at which a column's threshold is Eq. 3's H_c
  /// (every narrower column fails below H_c on a truncated plane).
  double full_wedge_width(const MohrCoulombMaterial &material,
                          double                     relative_tolerance = 1e-8);
} // namespace slump
