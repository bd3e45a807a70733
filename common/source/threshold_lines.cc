#include <slump/common/checks.h>
#include <slump/common/log_spiral_mechanism.h>
#include <slump/common/non_associated_strength.h>
#include <slump/common/threshold_lines.h>

#include <cmath>

namespace slump
{
  double
  wedge_threshold(const MohrCoulombMaterial &m, double width, FarSide far_side)
  {
    if (std::isinf(width))
      return m.critical_height();
    return far_side == FarSide::free_face
             ? critical_height_of_finite_column(m, width)
             : critical_height_of_half_column(m, width);
  }

  double
  spiral_threshold(const MohrCoulombMaterial &m, double width, FarSide far_side)
  {
    return (std::isinf(width) ? log_spiral_vertical_cut(m)
                              : log_spiral_column(m, width, far_side))
      .critical_height;
  }

  ThresholdLines threshold_lines(double  l_c,
                                 double  mu_s,
                                 double  width,
                                 FarSide far_side,
                                 double  psi)
  {
    require(width > 0., "column free width", width, "must be > 0");
    auto pair = [&](const MohrCoulombMaterial &m)
    {
      return ThresholdPair{wedge_threshold(m, width, far_side),
                           spiral_threshold(m, width, far_side)};
    };
    ThresholdLines lines;
    const auto     plane    = MohrCoulombMaterial::from_plane_law(l_c, mu_s);
    lines.plane_law         = pair(plane);
    lines.plane_law_reduced = pair(davis_reduced_material(plane, psi));
    if (mu_s < 1.)
    {
      const auto invariant = MohrCoulombMaterial::from_invariant_law(l_c, mu_s);
      lines.invariant_law  = pair(invariant);
      lines.invariant_law_reduced
        = pair(davis_reduced_material(invariant, psi));
    }
    return lines;
  }
} // namespace slump
