#pragma once

// The rupture line of the paper's Fig. 4 from a lattice of points in the
// initial column, each marked as moved or not: per lattice row y_j the
// first moved point from the axis gives the boundary x_b(y_j) (the edge
// between it and its static neighbour); a least-squares line x = a + s y
// through the rows whose boundary lies inside the column gives the angle
// alpha = atan(-1/s) with the base. The lattice is cell-centred: point
// (i, j) at ((i + 1/2) dx, y_j), stored row by row.

#include <functional>
#include <vector>

namespace slump::fem
{
  struct RuptureLine
  {
    bool         measurable = false;
    double       angle_deg  = 0.;
    double       intercept  = 0.; // x of the line at y = 0
    double       slope      = 0.; // dx/dy
    unsigned int rows       = 0;  // lattice rows with a boundary
  };

  /// The line through the boundaries of the rows of heights @p row_heights
  /// (nx points each, spacing dx from the axis), moved(k) saying whether
  /// point k = j nx + i moved. Not measurable with fewer than 3 such rows,
  /// rows at one height only, or a line that does not rise towards the
  /// axis.
  RuptureLine fit_rupture_line(const std::vector<double> &row_heights,
                               unsigned int               nx,
                               double                     dx,
                               const std::function<bool(unsigned int)> &moved);
} // namespace slump::fem
