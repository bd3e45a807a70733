#include <slump/fem/connected_front.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slump::fem
{
  std::vector<bool> largest_connected_region(const GranularRaster &raster)
  {
    const unsigned int  nx = raster.nx, ny = raster.ny;
    const std::size_t   n = std::size_t(nx) * ny;
    std::vector<int>    label(n, -1);
    std::vector<size_t> stack;
    int                 best = -1, n_labels = 0;
    std::size_t         best_size = 0;
    for (std::size_t start = 0; start < n; ++start)
    {
      if (!raster.inside[start] || label[start] >= 0)
        continue;
      // Depth-first fill of the region of start over the 4 neighbours.
      const int   current = n_labels++;
      std::size_t size    = 0;
      label[start]        = current;
      stack.assign(1, start);
      while (!stack.empty())
      {
        const std::size_t k = stack.back();
        stack.pop_back();
        ++size;
        const unsigned int i = k % nx, j = k / nx;
        const auto         visit = [&](const std::size_t m)
        {
          if (raster.inside[m] && label[m] < 0)
          {
            label[m] = current;
            stack.push_back(m);
          }
        };
        if (i > 0)
          visit(k - 1);
        if (i + 1 < nx)
          visit(k + 1);
        if (j > 0)
          visit(k - nx);
        if (j + 1 < ny)
          visit(k + nx);
      }
      if (size > best_size)
        best = current, best_size = size;
    }
    std::vector<bool> region(n, false);
    for (std::size_t k = 0; k < n; ++k)
      region[k] = best >= 0 && label[k] == best;
    return region;
  }

  double connected_front(const GranularRaster                     &raster,
                         const std::vector<std::array<double, 2>> &contour,
                         const double                              fallback)
  {
    const std::vector<bool> region  = largest_connected_region(raster);
    const auto              touches = [&](const std::array<double, 2> &p)
    {
      // The raster cell [i dx, (i + 1) dx) x [j dy, (j + 1) dy) holding p.
      const long i = long(std::floor(p[0] / raster.dx)),
                 j = long(std::floor(p[1] / raster.dy));
      for (long b = j - 1; b <= j + 1; ++b)
        for (long a = i - 1; a <= i + 1; ++a)
          if (a >= 0 && b >= 0 && a < long(raster.nx) && b < long(raster.ny)
              && region[std::size_t(a) + std::size_t(b) * raster.nx])
            return true;
      return false;
    };
    double front = -std::numeric_limits<double>::infinity();
    for (const auto &p : contour)
      if (p[0] > front && touches(p))
        front = p[0];
    return front == -std::numeric_limits<double>::infinity() ? fallback : front;
  }
} // namespace slump::fem
