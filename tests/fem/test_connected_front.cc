// The front of the deposit proper (connected_front.h) on rasters of
// prescribed phases: a quarter-disc deposit of radius R on the axis and the
// base, with and without a small lens ahead of its toe. The contour points
// are exact points of the circles, so the front is known to round-off.

#include <slump/fem/connected_front.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using slump::fem::connected_front;
  using slump::fem::GranularRaster;
  using slump::fem::largest_connected_region;

  constexpr double pi = 3.14159265358979323846;

  struct Disc
  {
    double cx, cy, r;
    bool   inside(const double x, const double y) const
    {
      return std::hypot(x - cx, y - cy) < r;
    }
  };

  // The raster of spacing h over [0, 3] x [0, 1.5] of the union of discs.
  GranularRaster raster_of(const std::vector<Disc> &discs, const double h)
  {
    GranularRaster raster;
    raster.dx = raster.dy = h;
    raster.nx             = unsigned(std::lround(3. / h));
    raster.ny             = unsigned(std::lround(1.5 / h));
    raster.inside.assign(std::size_t(raster.nx) * raster.ny, 0);
    for (unsigned int j = 0; j < raster.ny; ++j)
      for (unsigned int i = 0; i < raster.nx; ++i)
        for (const auto &d : discs)
          if (d.inside((i + 0.5) * h, (j + 0.5) * h))
            raster.inside[i + j * raster.nx] = 1;
    return raster;
  }

  // Points of the circle of d in the first quadrant (y >= 0).
  void add_contour(std::vector<std::array<double, 2>> &contour, const Disc &d)
  {
    for (unsigned int k = 0; k <= 400; ++k)
    {
      const double t = 2. * pi * k / 400.;
      const double x = d.cx + d.r * std::cos(t), y = d.cy + d.r * std::sin(t);
      if (x >= 0. && y >= 0.)
        contour.push_back({{x, y}});
    }
  }
} // namespace

// Without a lens the front is the largest x of the contour: the radius.
TEST(ConnectedFront, QuarterDiscAloneGivesItsRadius)
{
  const Disc                         deposit{0., 0., 1.2};
  std::vector<std::array<double, 2>> contour;
  add_contour(contour, deposit);
  const double front
    = connected_front(raster_of({deposit}, 0.01), contour, -1.);
  EXPECT_NEAR(front, 1.2, 1e-12);
}

// A lens of radius 0.01 whose edge is 0.04 (four raster spacings) ahead of
// the toe is its own region: the front stays at the deposit's radius,
// while the largest x of the whole contour is the lens's far edge.
TEST(ConnectedFront, DetachedLensAheadOfTheToeIsLeftOut)
{
  const Disc deposit{0., 0., 1.2}, lens{1.26, 0.02, 0.01};
  std::vector<std::array<double, 2>> contour;
  add_contour(contour, deposit);
  add_contour(contour, lens);
  const auto raster = raster_of({deposit, lens}, 0.01);
  EXPECT_NEAR(connected_front(raster, contour, -1.), 1.2, 1e-12);

  // The regions: the deposit's quarter disc (area pi R^2 / 4 over h^2
  // points, to the perimeter's share) is the largest, the lens not in it.
  const auto   region = largest_connected_region(raster);
  const double area   = std::count(region.begin(), region.end(), true) * 1e-4;
  EXPECT_NEAR(area, pi * 1.2 * 1.2 / 4., 2. * 1.2 * pi / 2. * 0.01);
  EXPECT_FALSE(region[126 + 2 * raster.nx]); // the lens's centre
}

// The same lens joined to the deposit by a bridge wider than the raster
// spacing is part of it: the front is the lens's far edge.
TEST(ConnectedFront, LensJoinedByABridgeCounts)
{
  const Disc        deposit{0., 0., 1.2}, lens{1.26, 0.02, 0.01};
  std::vector<Disc> discs{deposit, lens};
  for (unsigned int k = 0; k <= 10; ++k) // a chain of overlapping discs
    discs.push_back({1.19 + 0.006 * k, 0.02, 0.012});
  std::vector<std::array<double, 2>> contour;
  add_contour(contour, deposit);
  add_contour(contour, lens);
  EXPECT_NEAR(connected_front(raster_of(discs, 0.01), contour, -1.),
              1.27,
              1e-12);
}

// An empty raster leaves the fallback.
TEST(ConnectedFront, NoGranularPointGivesTheFallback)
{
  const std::vector<std::array<double, 2>> contour{{{1., 0.}}};
  EXPECT_EQ(connected_front(raster_of({}, 0.05), contour, 7.), 7.);
}
