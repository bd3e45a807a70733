#pragma once

// A box of three half-plane walls (floor y = 0, sides x = 0 and x = width)
// and disks "rained" into it: diameters uniform in [d_min, d_max], placed
// without overlap at random (seeded) on a jittered lattice above the floor
// in random order, with a small random initial velocity, so that they fall
// under gravity and pile up. The column experiments start from
// this preparation.
//
// The floor is flat (the half-plane y = 0) or rough: a row of glued grains
// (fixed disk walls "floor grain", diameters uniform in [d_min, d_max] from
// their own random stream, side by side, their tops at y = 0) from
// -floor_extension to width + floor_extension, above a flat "floor" at
// y = -d_max that catches grains rolling past its ends.

#include <slump/dem/rng.h>
#include <slump/dem/system.h>

namespace slump::dem
{
  struct RainBoxParameters
  {
    unsigned n_disks         = 400;
    double   min_diameter    = 0.004; // m
    double   max_diameter    = 0.006; // m
    double   width           = 0.1;   // m, inner width of the box
    double   density         = 2600.; // kg/m^3 per unit thickness
    double   drop_height     = 0.;    // m, bottom of the rain; 0: one d_max
    double   initial_speed   = 0.05;  // m/s, random initial velocities
    bool     side_walls      = true;
    bool     rough_floor     = false; // glued grains instead of a flat floor
    double   floor_extension = 0.;    // m, rough floor beyond each side wall
    bool     floor_bonds     = true;  // grains may bond to the floor

    /// Throws std::invalid_argument naming the first bad value.
    void check() const;
  };

  /// The walls are named "floor", "left", "right" (indices 0, 1, 2), then
  /// the glued grains of a rough floor, "floor grain".
  System make_rain_box(const RainBoxParameters &p, Rng &rng);

  /// Whether grains bond to the floor ("floor" and every "floor grain"):
  /// Rain box/Floor bonds. The prepared column of a file is the same for
  /// either (the preparation is cohesionless), so the flag is set again on
  /// the walls read from it.
  void set_floor_bonds(System &system, bool floor_bonds);
} // namespace slump::dem
