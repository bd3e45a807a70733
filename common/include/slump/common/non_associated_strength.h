#pragma once

// Davis's reduced strength for a non-associated Mohr-Coulomb material
// (Davis, "Theories of plasticity and the failure of soil masses", in Soil
// Mechanics: Selected Topics, ed. I. K. Lee, Butterworths 1968,
// pp. 341-380).
//
// Limit analysis assumes the associated flow rule (dilatancy angle psi equal
// to the friction angle phi). A material that dilates less, down to an
// incompressible one (psi = 0, as the regularised continuum of slump and of
// the paper is), shears along its velocity characteristics, the lines of
// zero extension, at pi/4 - psi/2 from the major principal stress. On such
// a line the stress of a Mohr circle of centre p and radius R
// (compression positive) is sigma = p - R sin(psi), tau = R cos(psi); at
// yield R = c cos(phi) + p sin(phi), and eliminating p gives
//   tau = c* + sigma tan(phi*),
//   c* = beta c, tan(phi*) = beta tan(phi),
//   beta = cos(psi) cos(phi) / (1 - sin(psi) sin(phi)),
// a Coulomb law on the band with reduced strength. Davis proposed to apply
// the associated analyses to (c*, phi*): justified for translational
// (planar block) mechanisms (Drescher & Detournay, Geotechnique 43,
// 443-456, 1993), an estimate, not a bound, for rotational ones. psi = phi
// gives beta = 1; psi = 0 gives c* = c cos(phi), tan(phi*) = sin(phi).
//
// For the 2-D invariant law |tau| = tau_c + mu_s P (sin(phi) = mu_s,
// c = tau_c / cos(phi)) at psi = 0 this is c* = tau_c and tan(phi*) = mu_s:
// the band carries exactly the Coulomb law the paper writes on its failure
// plane, so Davis's planar wedge of the invariant law is Eq. 3.

#include <slump/common/column_stability.h>

namespace slump
{
  /// beta = cos(psi) cos(phi) / (1 - sin(psi) sin(phi)), psi in [0, phi].
  double davis_reduction_factor(double friction_angle, double dilatancy_angle);

  /// The associated material (c*, phi*) of Davis's procedure for
  /// `material` with dilatancy angle psi in [0, phi] (radians).
  MohrCoulombMaterial
  davis_reduced_material(const MohrCoulombMaterial &material,
                         double                     dilatancy_angle);
} // namespace slump
