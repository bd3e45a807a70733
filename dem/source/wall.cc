#include <slump/dem/wall.h>

#include <cmath>
#include <stdexcept>

namespace slump::dem
{
  Wall Wall::half_plane(const double       px,
                        const double       py,
                        const double       nx,
                        const double       ny,
                        const std::string &name)
  {
    const double l = std::hypot(nx, ny);
    if (!(l > 0.))
      throw std::invalid_argument("wall '" + name + "': zero normal");
    Wall w;
    w.kind = Kind::half_plane;
    w.px = w.qx = px;
    w.py = w.qy = py;
    w.nx        = nx / l;
    w.ny        = ny / l;
    w.name      = name;
    return w;
  }

  Wall Wall::segment(const double       px,
                     const double       py,
                     const double       qx,
                     const double       qy,
                     const std::string &name)
  {
    const double l = std::hypot(qx - px, qy - py);
    if (!(l > 0.))
      throw std::invalid_argument("wall '" + name + "': segment of length 0");
    Wall w;
    w.kind = Kind::segment;
    w.px   = px;
    w.py   = py;
    w.qx   = qx;
    w.qy   = qy;
    // Left normal of p -> q (only used for output; both sides are solid).
    w.nx   = -(qy - py) / l;
    w.ny   = (qx - px) / l;
    w.name = name;
    return w;
  }

  Wall Wall::disk(const double       px,
                  const double       py,
                  const double       r,
                  const std::string &name)
  {
    if (!(r > 0.))
      throw std::invalid_argument("wall '" + name + "': radius must be > 0");
    Wall w;
    w.kind = Kind::disk;
    w.px = w.qx = px;
    w.py = w.qy = py;
    w.radius    = r;
    w.name      = name;
    return w;
  }

  WallGap
  wall_gap(const Wall &w, const double x, const double y, const double r)
  {
    if (w.kind == Wall::Kind::half_plane)
    {
      const double d = (x - w.px) * w.nx + (y - w.py) * w.ny;
      return {d - r, w.nx, w.ny, x - d * w.nx, y - d * w.ny};
    }
    if (w.kind == Wall::Kind::disk)
    {
      const double dx = x - w.px, dy = y - w.py;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d == 0.) // concentric: any normal
        return {-r - w.radius, 0., 1., w.px, w.py + w.radius};
      const double nx = dx / d, ny = dy / d;
      return {
        d - r - w.radius, nx, ny, w.px + w.radius * nx, w.py + w.radius * ny};
    }
    // Closest point of the segment to the centre.
    const double ex = w.qx - w.px, ey = w.qy - w.py;
    double       s  = ((x - w.px) * ex + (y - w.py) * ey) / (ex * ex + ey * ey);
    s               = s < 0. ? 0. : (s > 1. ? 1. : s);
    const double cx = w.px + s * ex, cy = w.py + s * ey;
    const double dx = x - cx, dy = y - cy;
    const double d = std::hypot(dx, dy);
    if (d == 0.) // centre on the segment: any normal, take the wall's
      return {-r, w.nx, w.ny, cx, cy};
    return {d - r, dx / d, dy / d, cx, cy};
  }
} // namespace slump::dem
