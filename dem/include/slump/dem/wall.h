#pragma once

// Walls: rigid obstacles of infinite mass, either half-planes (a floor, the
// side of a container), segments (a two-sided finite plate) or disks (a
// grain glued in place, as in a rough floor). A wall can be fixed or driven
// at a prescribed constant velocity, can be removed during a run (the
// column release: a removed wall keeps its index but takes no part in
// detection any more), and can be excluded from cohesion (no grain bonds to
// it).

#include <string>

namespace slump::dem
{
  struct Wall
  {
    enum class Kind
    {
      half_plane, // the region (x - p).n >= 0 is free, n the unit normal
      segment,    // the segment [p, q], both sides
      disk        // the disk of centre p and radius `radius`
    };

    Kind        kind = Kind::half_plane;
    double      px = 0., py = 0.; // a point of the boundary / first end
    double      qx = 0., qy = 0.; // second end (segment)
    double      nx = 0., ny = 1.; // unit normal into the free side
    double      vx = 0., vy = 0.; // prescribed velocity (driven wall)
    double      radius   = 0.;    // disk
    bool        active   = true;
    bool        cohesive = true; // grains may bond to it
    std::string name;

    /// A half-plane through (px, py) whose free side is along (nx, ny)
    /// (normalised here).
    static Wall half_plane(double             px,
                           double             py,
                           double             nx,
                           double             ny,
                           const std::string &name = "");

    /// A segment from (px, py) to (qx, qy).
    static Wall segment(double             px,
                        double             py,
                        double             qx,
                        double             qy,
                        const std::string &name = "");

    /// A fixed disk of centre (px, py) and radius r > 0.
    static Wall
    disk(double px, double py, double r, const std::string &name = "");
  };

  /// Gap between a wall and a disk of centre (x, y) and radius r, the unit
  /// normal from the wall to the disk, and the contact point on the wall.
  struct WallGap
  {
    double gap, nx, ny, cx, cy;
  };

  WallGap wall_gap(const Wall &wall, double x, double y, double r);
} // namespace slump::dem
