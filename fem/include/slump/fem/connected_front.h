#pragma once

// The front of the deposit proper: the largest x of the zero contour where
// it bounds the largest connected granular region.
//
// The level set can leave sub-cell lenses of negative phi detached ahead of
// the toe (on the no-slip base the contour's foot is not advected, and the
// reinitialisation redraws what the flow left). A lens a fraction of a
// cell thick is no deposit, yet the largest x of the contour jumps onto it
// (by about a quarter of a cell at level 6). Here the granular phase is
// sampled on a raster of cell-centred points (i + 1/2) dx, (j + 1/2) dy;
// its 4-connected regions are labelled and the largest one (by points) is
// the deposit. A contour point belongs to the deposit when a raster point
// of the deposit lies in the 3 x 3 block of raster cells around it. So a
// lens farther than about one and a half raster spacings from the deposit
// is left out, and one joined to it by a bridge the raster sees is kept.

#include <array>
#include <vector>

namespace slump::fem
{
  /// A row-major raster (index i + nx j) of the granular phase: inside[k]
  /// is 1 where phi < 0 at the point.
  struct GranularRaster
  {
    unsigned int     nx = 0, ny = 0;
    double           dx = 0., dy = 0.;
    std::vector<int> inside;
  };

  /// Membership of the largest 4-connected region of inside points (the
  /// region with the smallest first index on a tie); all false when no
  /// point is inside.
  std::vector<bool> largest_connected_region(const GranularRaster &raster);

  /// The largest x of the contour points that touch the largest connected
  /// region (3 x 3 raster cells around the point), or @p fallback when none
  /// does (no granular point on the raster).
  double connected_front(const GranularRaster                     &raster,
                         const std::vector<std::array<double, 2>> &contour,
                         double                                    fallback);
} // namespace slump::fem
