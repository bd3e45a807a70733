#include <slump/common/checks.h>
#include <slump/common/non_associated_strength.h>

#include <cmath>

namespace slump
{
  double davis_reduction_factor(double phi, double psi)
  {
    require_in_range("friction angle phi", phi, 0., 0.5 * M_PI);
    require(std::isfinite(psi) && psi >= 0. && psi <= phi,
            "dilatancy angle psi",
            psi,
            "must lie between 0 and the friction angle " + std::to_string(phi)
              + " (radians)");
    return std::cos(psi) * std::cos(phi) / (1. - std::sin(psi) * std::sin(phi));
  }

  MohrCoulombMaterial davis_reduced_material(const MohrCoulombMaterial &m,
                                             double                     psi)
  {
    const double beta = davis_reduction_factor(m.friction_angle, psi);
    return {beta * m.cohesion_length,
            std::atan(beta * std::tan(m.friction_angle))};
  }
} // namespace slump
