#pragma once

// Small builders shared by the dem tests.

#include <slump/dem/simulation.h>

#include <cmath>

namespace slump::dem::testing
{
  /// Parameters with a tight solver tolerance for the exact solutions.
  inline SimulationParameters
  exact_parameters(double h, NormalLaw law = NormalLaw::inelastic)
  {
    SimulationParameters p;
    p.time_step             = h;
    p.law.normal_law        = law;
    p.solver.tolerance      = 1e-12;
    p.solver.max_sweeps     = 10000;
    p.solver.first_check    = 1;
    p.solver.check_interval = 1;
    return p;
  }

  /// Disk of radius r on a half-plane through the origin inclined at alpha
  /// (normal (-sin a, cos a)), touching it.
  inline System disk_on_incline(double alpha, double r, bool lock_rotation)
  {
    System       s;
    const double nx = -std::sin(alpha), ny = std::cos(alpha);
    s.walls.push_back(Wall::half_plane(0., 0., nx, ny, "incline"));
    s.disks.add(r * nx, r * ny, r, 2600., lock_rotation);
    return s;
  }
} // namespace slump::dem::testing
