// Unit tests of the theory lines that bracket the continuum threshold.

#include <slump/common/threshold_lines.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
  constexpr double wide = std::numeric_limits<double>::infinity();
}

// For the vertical cut: the planar wedges are Eq. 3 and 4 l_c / (1 - mu_s)
// (targets, four digits: 5e-4); each spiral lies below its wedge; Davis's
// non-dilatant reduction turns the invariant law into the plane law
// exactly; and the lines are ordered from the reduced plane law's spiral
// (lowest) to the invariant law's wedge (highest).
TEST(ThresholdLines, VerticalCut)
{
  const double eq3[] = {5.376, 5.799, 6.472}, inv[] = {5.714, 6.452, 8.000};
  int          i = 0;
  for (const double mu : {0.3, 0.38, 0.5})
  {
    const auto l
      = slump::threshold_lines(1., mu, wide, slump::FarSide::free_face);
    EXPECT_NEAR(l.plane_law.wedge, eq3[i], 5e-4);
    EXPECT_NEAR(l.invariant_law.wedge, inv[i++], 5e-4);
    EXPECT_NEAR(l.invariant_law_reduced.wedge, l.plane_law.wedge, 1e-12);
    EXPECT_NEAR(l.invariant_law_reduced.spiral, l.plane_law.spiral, 1e-9);
    for (const auto &pair : {l.plane_law,
                             l.invariant_law,
                             l.plane_law_reduced,
                             l.invariant_law_reduced})
      EXPECT_LT(pair.spiral, pair.wedge);
    EXPECT_LT(l.plane_law_reduced.spiral, l.plane_law_reduced.wedge);
    EXPECT_LT(l.plane_law_reduced.wedge, l.plane_law.spiral);
    EXPECT_LT(l.plane_law.wedge, l.invariant_law.spiral);
    EXPECT_LT(l.invariant_law.spiral, l.invariant_law.wedge);
  }
  // The invariant law needs mu_s < 1.
  const auto steep
    = slump::threshold_lines(1., 1.2, wide, slump::FarSide::free_face);
  EXPECT_TRUE(std::isnan(steep.invariant_law.wedge));
  EXPECT_TRUE(std::isfinite(steep.plane_law.spiral));
}

// The lines scale with l_c, and a column's lines use its width: the
// paper's half column (R0 = 2, symmetry plane) with l_c = 0.2 is wide
// enough for every line to be the vertical cut's.
TEST(ThresholdLines, FiniteColumn)
{
  const auto cut
    = slump::threshold_lines(1., 0.38, wide, slump::FarSide::free_face);
  const auto col
    = slump::threshold_lines(0.2, 0.38, 2., slump::FarSide::symmetry_plane);
  EXPECT_NEAR(col.invariant_law.spiral, 0.2 * cut.invariant_law.spiral, 1e-9);
  EXPECT_NEAR(col.plane_law.wedge, 0.2 * cut.plane_law.wedge, 1e-12);
  // A narrow free-standing column is weaker on every line.
  const auto narrow
    = slump::threshold_lines(1., 0.38, 3., slump::FarSide::free_face);
  EXPECT_LT(narrow.invariant_law.spiral, cut.invariant_law.spiral);
  EXPECT_LT(narrow.plane_law.wedge, cut.plane_law.wedge);
}
