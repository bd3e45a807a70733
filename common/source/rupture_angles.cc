#include <slump/common/checks.h>
#include <slump/common/rupture_angles.h>

#include <cmath>

namespace slump
{
  namespace
  {
    void check_angle(const char *name, double angle)
    {
      require_in_range(name, angle, 0., 0.5 * M_PI);
    }
  } // namespace

  double coulomb_rupture_angle(double phi)
  {
    check_angle("friction angle phi", phi);
    return 0.25 * M_PI + 0.5 * phi;
  }

  double roscoe_rupture_angle(double psi)
  {
    check_angle("dilatancy angle psi", psi);
    return 0.25 * M_PI + 0.5 * psi;
  }

  double arthur_rupture_angle(double phi, double psi)
  {
    check_angle("friction angle phi", phi);
    check_angle("dilatancy angle psi", psi);
    return 0.25 * M_PI + 0.25 * (phi + psi);
  }
} // namespace slump
