#include <slump/common/checks.h>

#include <slump/dem/rain_box.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace slump::dem
{
  void RainBoxParameters::check() const
  {
    require(n_disks >= 1, "Rain box/Number of disks", n_disks, "must be >= 1");
    require_positive("Rain box/Minimum diameter", min_diameter);
    require_positive("Rain box/Maximum diameter", max_diameter);
    require(max_diameter >= min_diameter,
            "Rain box/Maximum diameter",
            max_diameter,
            "must be >= the minimum diameter");
    require(width >= 1.2 * max_diameter,
            "Rain box/Width",
            width,
            "must hold at least one disk (>= 1.2 maximum diameter)");
    require_positive("Rain box/Density", density);
    require_non_negative("Rain box/Drop height", drop_height);
    require_non_negative("Rain box/Initial speed", initial_speed);
    require_non_negative("Rain box/Floor extension", floor_extension);
  }

  namespace
  {
    // The glued grains of a rough floor, left to right over [x0, x1], from
    // their own stream (seeded from the placement generator's state without
    // drawing from it, so the rain is the same over either floor).
    void add_floor_grains(System                  &s,
                          const RainBoxParameters &p,
                          const Rng               &placement)
    {
      Rng          rng(placement.state[0] ^ 0xf1002f1002f1002fULL);
      const double x0 = -p.floor_extension, x1 = p.width + p.floor_extension;
      double       right = x0; // right end of the last grain
      while (right < x1)
      {
        const double r = 0.5 * rng.uniform(p.min_diameter, p.max_diameter);
        s.walls.push_back(Wall::disk(right + r, -r, r, "floor grain"));
        right += 2. * r;
      }
    }
  } // namespace

  void set_floor_bonds(System &s, const bool floor_bonds)
  {
    for (auto &w : s.walls)
      if (w.name == "floor" || w.name == "floor grain")
        w.cohesive = floor_bonds;
  }

  System make_rain_box(const RainBoxParameters &p, Rng &rng)
  {
    p.check();
    System s;
    s.walls.push_back(Wall::half_plane(
      0., p.rough_floor ? -p.max_diameter : 0., 0., 1., "floor"));
    if (p.side_walls)
    {
      s.walls.push_back(Wall::half_plane(0., 0., 1., 0., "left"));
      s.walls.push_back(Wall::half_plane(p.width, 0., -1., 0., "right"));
    }
    if (p.rough_floor)
      add_floor_grains(s, p, rng);
    set_floor_bonds(s, p.floor_bonds);
    // Lattice of sites of size 1.1 d_max; each disk goes to a random free
    // site (random order of the sites) with a jitter that keeps it inside
    // its site, so no two disks overlap.
    const double   site    = 1.1 * p.max_diameter;
    const unsigned per_row = std::max(1u, unsigned(std::floor(p.width / site)));
    const unsigned rows    = (p.n_disks + per_row - 1) / per_row;
    const double   x_off   = 0.5 * (p.width - per_row * site);
    const double   y_off = p.drop_height > 0. ? p.drop_height : p.max_diameter;
    std::vector<unsigned> sites(per_row * rows);
    std::iota(sites.begin(), sites.end(), 0u);
    for (std::size_t k = sites.size(); k > 1; --k)
      std::swap(sites[k - 1], sites[rng.below(k)]);
    // The first n_disks sites of the random order (the last row is
    // partly filled, so some sites anywhere stay empty).
    for (unsigned k = 0; k < p.n_disks; ++k)
    {
      const unsigned    site_index = sites[k];
      const double      d  = rng.uniform(p.min_diameter, p.max_diameter);
      const double      r  = 0.5 * d;
      const double      jx = rng.uniform(-1., 1.) * 0.5 * (site - d);
      const double      jy = rng.uniform(-1., 1.) * 0.5 * (site - d);
      const double      x  = x_off + (site_index % per_row + 0.5) * site + jx;
      const double      y  = y_off + (site_index / per_row + 0.5) * site + jy;
      const std::size_t q  = s.disks.add(x, y, r, p.density);
      const double      a  = rng.uniform(0., 2. * M_PI);
      s.disks.vx[q]        = p.initial_speed * std::cos(a);
      s.disks.vy[q]        = p.initial_speed * std::sin(a);
    }
    return s;
  }
} // namespace slump::dem
