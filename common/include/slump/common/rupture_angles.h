#pragma once

// Angle with the horizontal of the shear band behind a vertical free face,
// where the major principal stress is vertical and the minor horizontal
// (Fig. 1 and Fig. 5 of the paper). Three classical predictions:
//  - Coulomb (Eq. 5): pi/4 + phi/2, the planes on which the Mohr-Coulomb
//    criterion is met (the stress characteristics);
//  - Roscoe (Geotechnique 20, 129-170, 1970): pi/4 + psi/2, the velocity
//    characteristics (lines of zero extension) of a material dilating at
//    psi; pi/4 for a non-dilatant material such as the incompressible
//    continuum;
//  - Arthur et al. (Geotechnique 27, 53-74, 1977): pi/4 + (phi + psi)/4,
//    between the two, observed in sand.
// With the paper's plane law phi = atan(mu_s), with the 2-D invariant law
// phi = asin(mu_s) (MohrCoulombMaterial's two constructors).

namespace slump
{
  /// pi/4 + phi/2 (radians).
  double coulomb_rupture_angle(double friction_angle);

  /// pi/4 + psi/2; pi/4 for psi = 0.
  double roscoe_rupture_angle(double dilatancy_angle);

  /// pi/4 + (phi + psi)/4.
  double arthur_rupture_angle(double friction_angle, double dilatancy_angle);
} // namespace slump
