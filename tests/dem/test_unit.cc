// Unit tests of the pieces: the local Signorini-Coulomb solve, wall gaps,
// the rough list (against brute force) and its colouring, the solid
// fraction, the generator.

#include <gtest/gtest.h>

#include <slump/common/discrete_bridge.h>

#include <slump/dem/contact_graph.h>
#include <slump/dem/contact_law.h>
#include <slump/dem/measures.h>
#include <slump/dem/nsgs.h>
#include <slump/dem/nsgs_kernels.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/rng.h>
#include <slump/dem/simulation.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

using namespace slump::dem;

// Approaching contact, no friction load: the normal impulse cancels the
// approach exactly, r_n = -u_n / W_nn (Signorini, W_nn = 2 for two unit
// masses).
TEST(DemLocalSolver, SignoriniClosesApproach)
{
  double r_n = 0., r_t = 0.;
  signorini_coulomb(-3., 0., r_n, r_t, 0.5, 1. / 6., 0., 0., 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_n, 1.5);
  EXPECT_DOUBLE_EQ(r_t, 0.);
}

// Separating contact: no impulse; and an existing impulse is released.
TEST(DemLocalSolver, SeparatingContactReleases)
{
  double r_n = 0.7, r_t = 0.2;
  // u_n = +1 with r_n = 0.7 included: without it u_n = 1 - 0.7 W_nn < 0?
  // With W_nn = 1 (inv 1): r~ = max(0, 0.7 - 1) = 0.
  signorini_coulomb(1., 0., r_n, r_t, 1., 1., 0., 0., 0.5, 0.);
  EXPECT_EQ(r_n, 0.);
  EXPECT_EQ(r_t, 0.); // the cone collapsed to a point
}

// Gap offset (inelastic law): a closing gap g = 0.1 h theta allows an
// approach velocity of 0.1 before any impulse.
TEST(DemLocalSolver, GapOffset)
{
  double r_n = 0., r_t = 0.;
  signorini_coulomb(-0.05, 0., r_n, r_t, 1., 1., 0.1, 0., 0.5, 0.);
  EXPECT_EQ(r_n, 0.);
  signorini_coulomb(-0.3, 0., r_n, r_t, 1., 1., 0.1, 0., 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_n, 0.2);
}

// Coulomb: stick inside the cone, slide on its boundary.
TEST(DemLocalSolver, CoulombStickAndSlide)
{
  double r_n = 0., r_t = 0.;
  signorini_coulomb(-1., 0.2, r_n, r_t, 1., 1., 0., 0., 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_n, 1.);
  EXPECT_DOUBLE_EQ(r_t, -0.2); // |0.2| < mu r_n = 0.5: sticks
  r_n = r_t = 0.;
  signorini_coulomb(-1., 2., r_n, r_t, 1., 1., 0., 0., 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_t, -0.5); // slides at the threshold
}

// Cohesion: tension down to -F_adh h; the paper's threshold gives no
// friction in tension, the shifted cone mu (r_n + F_adh h).
TEST(DemLocalSolver, CohesionAndFrictionThresholds)
{
  const double coh = 1.; // F_adh h
  double       r_n = 0., r_t = 0.;
  // Pulling apart at u_n = +0.4 (W = 1): holding needs r_n = -0.4 >= -1.
  signorini_coulomb(0.4, 1., r_n, r_t, 1., 1., 0., coh, 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_n, -0.4);
  EXPECT_EQ(r_t, 0.); // paper: s = mu max(r_n, 0) = 0
  r_n = r_t = 0.;
  signorini_coulomb(0.4, 1., r_n, r_t, 1., 1., 0., coh, 0.5, coh);
  EXPECT_DOUBLE_EQ(r_n, -0.4);
  EXPECT_DOUBLE_EQ(r_t, -0.3); // shifted cone: s = 0.5 (1 - 0.4)
  // Pulling harder than the adhesion: the contact opens with r_n = -F h.
  r_n = r_t = 0.;
  signorini_coulomb(3., 0., r_n, r_t, 1., 1., 0., coh, 0.5, 0.);
  EXPECT_DOUBLE_EQ(r_n, -1.);
}

// The adhesion of a disk on a wall: m_ij = m/2 (slump::adhesion_force).
TEST(DemLocalSolver, AdhesionForceOfAWall)
{
  EXPECT_DOUBLE_EQ(slump::adhesion_force(2., 3., INFINITY, 9.81), 3. * 9.81);
  EXPECT_DOUBLE_EQ(slump::adhesion_force(1., 2., 2., 1.), 0.5);
}

// The Bond normalisations (bond_model.h) for known size distributions,
// F_adh / (Bond m_p g) with m_p the mass of a grain of the mean diameter:
// - two sizes, 4 and 6 mm, masses 16/25 and 36/25 of m_p: the pair mass of
//   Eq. 11 gives m_i m_j / (2 (m_i + m_j)) = 0.16 (4-4), 0.36 (6-6) and
//   576/2600 (4-6) m_p; the harmonic mean four times these; the mean grain
//   mass 1; against a wall m/2, 2 m and m_p (exact up to round-off);
// - diameters uniform in [4, 6] mm (the paper's grains), over independent
//   pairs: 0.24677 (pair mass), 0.98709 (harmonic mean), 1 (the values
//   doc/dem.md states; the double integral by the midpoint rule on 2000^2
//   points, converged to 1e-8). Here 400 midpoint diameters stand for the
//   distribution: the midpoint rule's error (d_max - d_min)^2 / (24 n^2)
//   times the integrand's curvature is below 1e-6, and the stated values
//   are rounded to 5e-6.
TEST(DemBonds, NormalisationsGiveTheStatedMeanAdhesion)
{
  const double rho = 2600., g = 9.81, bond = 7.;
  Disks        two;
  two.add(0., 0., 0.002, rho);
  two.add(1., 0., 0.003, rho);
  const double m_p = mean_grain_mass(two);
  EXPECT_NEAR(m_p, rho * M_PI * 0.005 * 0.005 / 4., 1e-15);
  const double m4 = two.mass[0], m6 = two.mass[1];
  struct Case
  {
    BondNormalisation n;
    double            f44, f66, f46, wall4;
  };
  for (const Case &c :
       {Case{BondNormalisation::pair_mass, 0.16, 0.36, 576. / 2600., 0.32},
        Case{BondNormalisation::harmonic_mean,
             0.64,
             1.44,
             4. * 576. / 2600.,
             1.28},
        Case{BondNormalisation::mean_grain_mass, 1., 1., 1., 1.}})
  {
    const AdhesionRule rule{bond, g, m_p, c.n};
    const double       w = bond * m_p * g;
    EXPECT_NEAR(rule.force(m4, m4) / w, c.f44, 1e-14);
    EXPECT_NEAR(rule.force(m6, m6) / w, c.f66, 1e-14);
    EXPECT_NEAR(rule.force(m4, m6) / w, c.f46, 1e-14);
    EXPECT_NEAR(rule.force(m6, m4) / w, c.f46, 1e-14);
    EXPECT_NEAR(rule.force(m4, INFINITY) / w, c.wall4, 1e-14);
  }

  Disks     uniform;
  const int n = 400;
  for (int k = 0; k < n; ++k)
    uniform.add(k, 0., 0.5 * (0.004 + 0.002 * (k + 0.5) / n), rho);
  const double mp = mean_grain_mass(uniform);
  for (const auto &[normalisation, stated] :
       {std::pair{BondNormalisation::pair_mass, 0.24677},
        std::pair{BondNormalisation::harmonic_mean, 0.98709},
        std::pair{BondNormalisation::mean_grain_mass, 1.}})
  {
    const AdhesionRule rule{bond, g, mp, normalisation};
    double             sum = 0.;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        sum += rule.force(uniform.mass[i], uniform.mass[j]);
    EXPECT_NEAR(sum / (double(n) * n) / (bond * mp * g), stated, 1e-5)
      << bond_normalisation_name(normalisation);
  }
}

// summary.json's adhesion_per_bond is the threshold the solver used: in a
// settled cohesive packing (every contact cohesive) the mean of the
// contacts' cohesive impulses F_adh h over Bond m_p g h equals the
// statistic, to round-off; for the same contacts the harmonic mean gives
// four times it and the mean grain mass exactly 1.
TEST(DemBonds, AdhesionStatisticIsWhatTheSolverUses)
{
  RainBoxParameters r;
  r.n_disks = 80;
  r.width   = 0.05;
  Rng                  placement(3);
  SimulationParameters p;
  p.law.bond                = 5.;
  p.law.cohesion_start_time = 0.3;
  p.law.cohesion_range      = 1e-4;
  Simulation sim(make_rain_box(r, placement), p);
  sim.run_until(0.4);
  const auto  &c = sim.contacts();
  const auto  &g = sim.graph();
  const double w = p.law.bond * mean_grain_mass(sim.system().disks) * p.gravity
                   * p.time_step;
  double   sum = 0.;
  unsigned n   = 0;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (!g.wall[c.pair(k)] && c.r_n(k) != 0.)
    {
      EXPECT_GT(c.cohesion(k), 0.);
      sum += c.cohesion(k) / w;
      ++n;
    }
  ASSERT_GT(n, 50u);
  const AdhesionStatistics pair = adhesion_statistics(sim);
  EXPECT_EQ(pair.n_contacts, n);
  EXPECT_NEAR(pair.per_bond, sum / n, 1e-12);
  EXPECT_GT(pair.per_bond, 0.2);
  EXPECT_LT(pair.per_bond, 0.3);
  sim.parameters().law.bond_normalisation = BondNormalisation::harmonic_mean;
  EXPECT_NEAR(adhesion_statistics(sim).per_bond, 4. * pair.per_bond, 1e-12);
  sim.parameters().law.bond_normalisation = BondNormalisation::mean_grain_mass;
  EXPECT_NEAR(adhesion_statistics(sim).per_bond, 1., 1e-14);
}

// The bond models' bookkeeping (BondRule): the range model acts within the
// range and, with existing contacts only, breaks beyond it for good; a
// force-threshold bond forms within the range, then acts at any gap up to
// the alert distance and breaks beyond it.
TEST(DemBonds, BondRuleStates)
{
  using namespace bond_state;
  BondRule range{BondModel::range, true, 1e-5, 1e-3};
  EXPECT_EQ(range.initial_state(5e-6), allowed);
  EXPECT_EQ(range.initial_state(2e-5), none);
  std::uint8_t s = allowed;
  EXPECT_TRUE(range.acts(5e-6, s));
  EXPECT_FALSE(range.acts(2e-5, s));
  EXPECT_EQ(s, none);
  EXPECT_FALSE(range.acts(0., s)); // for good
  range.existing_only = false;
  s                   = allowed;
  EXPECT_FALSE(range.acts(2e-5, s));
  EXPECT_TRUE(range.acts(0., s)); // re-forms within the range

  BondRule force{BondModel::force_threshold, true, 1e-5, 1e-3};
  EXPECT_EQ(force.initial_state(5e-6), bonded);
  EXPECT_EQ(force.initial_state(2e-5), none);
  s = bonded;
  EXPECT_TRUE(force.acts(5e-4, s)); // beyond the range, held
  EXPECT_EQ(s, bonded);
  EXPECT_FALSE(force.acts(2e-3, s)); // beyond the alert distance
  EXPECT_EQ(s, none);
  force.existing_only = false;
  s                   = force.initial_state(1.);
  EXPECT_EQ(s, allowed);
  EXPECT_FALSE(force.acts(2e-5, s));
  EXPECT_EQ(s, allowed);
  EXPECT_TRUE(force.acts(5e-6, s)); // touches: bonds
  EXPECT_EQ(s, bonded);
}

TEST(DemWalls, HalfPlaneAndSegmentGaps)
{
  const Wall floor = Wall::half_plane(0., 1., 0., 2.);
  const auto g     = wall_gap(floor, 5., 3., 0.5);
  EXPECT_DOUBLE_EQ(g.gap, 1.5);
  EXPECT_DOUBLE_EQ(g.ny, 1.);
  EXPECT_DOUBLE_EQ(g.cy, 1.);
  const Wall seg = Wall::segment(0., 0., 1., 0.);
  const auto e   = wall_gap(seg, 2., 1., 0.1); // closest point is the end
  EXPECT_NEAR(e.gap, std::sqrt(2.) - 0.1, 1e-15);
  EXPECT_NEAR(e.nx, 1. / std::sqrt(2.), 1e-15);
  const auto below = wall_gap(seg, 0.5, -0.3, 0.1); // both sides solid
  EXPECT_NEAR(below.gap, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(below.ny, -1.);
  const Wall grain = Wall::disk(1., 2., 0.5); // a glued grain
  const auto d     = wall_gap(grain, 4., 6., 1.);
  EXPECT_NEAR(d.gap, 5. - 0.5 - 1., 1e-15);
  EXPECT_NEAR(d.nx, 0.6, 1e-15);
  EXPECT_NEAR(d.ny, 0.8, 1e-15);
  EXPECT_NEAR(d.cx, 1.3, 1e-15);
  EXPECT_NEAR(d.cy, 2.4, 1e-15);
}

// The rough floor: glued grains side by side (each touching the next),
// their tops at y = 0, covering [-extension, width + extension], with
// diameters in [d_min, d_max], above the catching floor at y = -d_max; the
// rain above it is the same as over the flat floor; Floor bonds sets
// whether the floor walls are cohesive.
TEST(DemRainBox, RoughFloorOfGluedGrains)
{
  RainBoxParameters p;
  p.n_disks         = 50;
  p.width           = 0.05;
  p.rough_floor     = true;
  p.floor_extension = 0.02;
  p.floor_bonds     = false;
  Rng          a(5), b(5);
  const System rough = make_rain_box(p, a);
  p.rough_floor      = false;
  p.floor_bonds      = true;
  const System flat  = make_rain_box(p, b);
  EXPECT_EQ(rough.disks.x, flat.disks.x);
  EXPECT_EQ(rough.disks.radius, flat.disks.radius);
  EXPECT_EQ(flat.walls.size(), 3u);
  EXPECT_TRUE(flat.walls[0].cohesive);
  EXPECT_DOUBLE_EQ(rough.walls[0].py, -p.max_diameter);
  EXPECT_FALSE(rough.walls[0].cohesive);
  double right = -p.floor_extension;
  for (std::size_t w = 3; w < rough.walls.size(); ++w)
  {
    const Wall &g = rough.walls[w];
    EXPECT_EQ(g.kind, Wall::Kind::disk);
    EXPECT_EQ(g.name, "floor grain");
    EXPECT_FALSE(g.cohesive);
    EXPECT_GE(2. * g.radius, p.min_diameter);
    EXPECT_LE(2. * g.radius, p.max_diameter);
    EXPECT_NEAR(g.py + g.radius, 0., 1e-15);
    EXPECT_NEAR(g.px - g.radius, right, 1e-15);
    right = g.px + g.radius;
  }
  EXPECT_GE(right, p.width + p.floor_extension);
  EXPECT_LT(right, p.width + p.floor_extension + p.max_diameter);
}

// 500 disks rained into a box 6 cm wide (seed 7), not settled.
System
rain_box_500()
{
  Rng               rng(7);
  RainBoxParameters p;
  p.n_disks = 500;
  p.width   = 0.06;
  return make_rain_box(p, rng);
}

// The rough list equals the brute-force list of pairs within the rough
// distance, and no colour of a task holds two pairs sharing a disk.
TEST(DemDetection, RoughListMatchesBruteForceAndColouringIsProper)
{
  System s = rain_box_500();
  // Squeeze the lattice so that many pairs are close.
  for (auto &y : s.disks.y)
    y *= 0.93;
  for (auto &x : s.disks.x)
    x = 0.03 + (x - 0.03) * 0.93;
  const double rough = 0.3 * s.disks.max_radius();
  ContactGraph g;
  g.rebuild(s.disks, s.walls, rough, AdhesionRule{}, false);

  std::set<std::tuple<unsigned, unsigned, int>> expected, found;
  const auto                                   &d = s.disks;
  for (unsigned a = 0; a < d.size(); ++a)
  {
    for (unsigned b = a + 1; b < d.size(); ++b)
      if (std::hypot(d.x[b] - d.x[a], d.y[b] - d.y[a]) - d.radius[a]
            - d.radius[b]
          <= rough)
        expected.insert({a, b, 0});
    for (unsigned w = 0; w < s.walls.size(); ++w)
      if (wall_gap(s.walls[w], d.x[a], d.y[a], d.radius[a]).gap <= rough)
        expected.insert({a, w, 1});
  }
  for (std::size_t k = 0; k < g.size(); ++k)
    found.insert({g.a[k], g.b[k], g.wall[k]});
  EXPECT_EQ(found.size(), g.size()); // no duplicates
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected.size(), 300u);

  for (const auto &seg : g.segments)
  {
    std::set<unsigned> disks;
    for (unsigned k = seg.begin; k < seg.end; ++k)
    {
      EXPECT_TRUE(disks.insert(g.a[k]).second);
      if (!g.wall[k])
      {
        EXPECT_TRUE(disks.insert(g.b[k]).second);
      }
    }
  }
}

// The tasks of the sweep (sweep_tasks.h), for 2 to 16 strips and both
// partitions: the segments cover every pair of the rough list exactly once,
// in task order; the tasks of one phase share no disk (so that two threads
// may sweep them at once); a disk-disk pair across two strips is in their
// interface (or the remainder), a wall pair in its disk's interior; the
// strips of the spatial split are balanced (the close
// pairs at quantiles: the interiors of 500 disks differ by far less than a
// factor 2); and without strips narrower than a pair the remainder is empty.
TEST(DemDetection, StripTasksCoverEveryPairOnceAndPhasesShareNoDisk)
{
  System       s     = rain_box_500();
  const double rough = 0.3 * s.disks.max_radius();
  for (const Partition partition : {Partition::spatial, Partition::metis})
    for (const unsigned strips : {2u, 3u, 8u, 16u})
    {
      const std::string what
        = std::string(partition == Partition::metis ? "metis, " : "spatial, ")
          + std::to_string(strips) + " strips";
      ContactGraph g;
      g.rebuild(s.disks,
                s.walls,
                rough,
                AdhesionRule{},
                false,
                rough,
                partition,
                strips);
      const SweepTasks &tasks = g.tasks;
      ASSERT_EQ(tasks.strips, strips) << what;
      ASSERT_GT(g.size(), 200u);
      // Every pair exactly once, tasks in order.
      unsigned next = 0, task = 0;
      for (const auto &seg : g.segments)
      {
        EXPECT_EQ(seg.begin, next) << what;
        EXPECT_GE(seg.block, task) << what;
        EXPECT_LT(seg.block, tasks.size()) << what;
        next = seg.end;
        task = seg.block;
      }
      EXPECT_EQ(next, g.size()) << what;
      // The task of each pair, and the task of each disk in each phase.
      std::vector<unsigned> task_of(g.size(), 0);
      for (const auto &seg : g.segments)
        for (unsigned k = seg.begin; k < seg.end; ++k)
          task_of[k] = seg.block;
      std::vector<unsigned> interior_of(s.disks.size(), ~0u);
      unsigned              in_phase[SweepTasks::n_phases] = {0, 0, 0, 0};
      for (unsigned phase = 0; phase < SweepTasks::n_phases; ++phase)
      {
        std::vector<unsigned> owner(s.disks.size(), ~0u);
        std::size_t           shared = 0;
        for (unsigned k = 0; k < g.size(); ++k)
        {
          const unsigned t = task_of[k];
          if (t < tasks.phase_begin(phase) || t >= tasks.phase_begin(phase + 1))
            continue;
          ++in_phase[phase];
          for (const unsigned d : {g.a[k], g.b[k]})
          {
            if (d == g.b[k] && g.wall[k])
              continue;
            shared += owner[d] != ~0u && owner[d] != t;
            owner[d] = t;
            if (phase == 0)
              interior_of[d] = t;
          }
        }
        EXPECT_EQ(shared, 0u)
          << what << ": tasks of phase " << phase << " share a disk";
      }
      // Pairs outside the interiors join disks of two strips.
      for (unsigned k = 0; k < g.size(); ++k)
      {
        const unsigned sa = interior_of[g.a[k]];
        if (g.wall[k])
        {
          if (sa != ~0u)
          {
            EXPECT_EQ(task_of[k], tasks.interior(sa)) << what;
          }
          continue;
        }
        const unsigned sb = interior_of[g.b[k]];
        if (sa != ~0u && sb != ~0u)
        {
          EXPECT_EQ(task_of[k], tasks.of(sa, sb)) << what;
        }
      }
      if (partition == Partition::spatial)
      {
        std::vector<unsigned> n(strips, 0);
        for (unsigned k = 0; k < g.size(); ++k)
          if (task_of[k] < strips)
            ++n[task_of[k]];
        const auto [few, many] = std::minmax_element(n.begin(), n.end());
        EXPECT_GT(*few, 0u) << what;
        EXPECT_LT(*many, 2 * *few) << what;
        if (strips <= 3)
        {
          EXPECT_EQ(in_phase[3], 0u) << what << ": pairs in the remainder";
        }
        EXPECT_GT(in_phase[1], 0u) << what;
      }
    }
}

// Warm start across a rebuild: the impulses of surviving pairs are kept.
TEST(DemDetection, RebuildKeepsImpulses)
{
  System s;
  s.disks.add(0., 0., 1., 1.);
  s.disks.add(2.05, 0., 1., 1.);
  s.disks.add(10., 0., 1., 1.);
  ContactGraph g;
  g.rebuild(s.disks, s.walls, 0.1, AdhesionRule{}, false);
  ASSERT_EQ(g.size(), 1u);
  g.r_n[0] = 3.;
  g.r_t[0] = -1.;
  s.disks.add(4.1, 0., 1., 1.);
  g.rebuild(s.disks, s.walls, 0.1, AdhesionRule{}, false);
  ASSERT_EQ(g.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    if (g.a[k] == 0)
    {
      EXPECT_EQ(g.r_n[k], 3.);
      EXPECT_EQ(g.r_t[k], -1.);
    }
    else
      EXPECT_EQ(g.r_n[k], 0.);
}

TEST(DemMeasures, SolidFractionOfCutDisks)
{
  Disks d;
  d.add(0., 0., 1., 1.);  // a quarter inside [0, 2]^2
  d.add(1., 1., 0.5, 1.); // fully inside
  const double phi = solid_fraction(d, 0., 2., 0., 2.);
  EXPECT_NEAR(phi, (M_PI / 4. + M_PI * 0.25) / 4., 1e-4);
}

TEST(DemRng, ReproducibleStream)
{
  Rng a(42), b(42), c(43);
  for (int k = 0; k < 100; ++k)
  {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  for (int k = 0; k < 1000; ++k)
  {
    const double u = a.uniform();
    EXPECT_GE(u, 0.);
    EXPECT_LT(u, 1.);
    EXPECT_LT(a.below(7), 7u);
  }
}

// Every kernel this machine has (scalar, AVX2, AVX-512), on one and on two
// threads, with and without over-relaxation and with both friction
// thresholds, sweeps the same problem (a cohesive pile: compressive,
// tensile, sliding and wall contacts, colours of many contacts) to the
// same impulses, velocities and Quad residual as the scalar kernel on one
// thread, bit for bit: they instantiate one local solve and one sweep, the
// kernels are compiled without fused multiply-adds, the Quad sums are
// reduced in one fixed order, and on two threads every task of the sweep
// (8 strips' interiors and interfaces) is swept once, in its phase,
// whichever thread claims it, its Quad sums added in task order. Any difference
// (a lane, an index, an idle lane, a store, a contraction, a task swept out of
// its phase) fails the exact comparison.
TEST(DemNsgs, EveryKernelAndThreadCountGivesTheScalarBits)
{
  Rng               rng(3);
  RainBoxParameters r;
  r.n_disks = 600;
  r.width   = 0.08;
  SimulationParameters p;
  p.time_step      = 5e-4; // a coarse step: the packing only has to be dense
  p.law.bond       = 20.;  // cohesive from the start: tensile contacts
  p.solver.threads = 1;
  Simulation sim(make_rain_box(r, rng), p);
  for (int k = 0; k < 500; ++k) // piled up: colours of many contacts
    sim.step();
  ASSERT_GT(sim.contacts().size(), 800u);
  ASSERT_GT(sim.last_step().tensile, 0u);
  ASSERT_GT(sim.last_step().sliding, 0u);
  const auto solve = [&](const Kernel   kernel,
                         const unsigned threads,
                         const double   relaxation,
                         const bool     shifted_cone)
  {
    ContactSet c       = sim.contacts();
    c.shifted_cone     = shifted_cone;
    SlotVelocities   v = sim.slot_velocities();
    NsgsSolver       solver;
    SolverParameters fixed;
    fixed.max_sweeps = 50;
    fixed.tolerance  = 1e-300; // never converged: a check every 10 sweeps
    fixed.relaxation = relaxation;
    fixed.threads    = threads;
    fixed.kernel     = kernel;
    // Two threads throughout (no pause on one thread on a busy machine),
    // so that the second thread sweeps tasks wherever it gets a core.
    fixed.thread_backoff = false;
    Rng                   order(5);
    const SolveStatistics s = solver.solve(c, v, fixed, order);
    return std::make_tuple(c, v, s);
  };
  const std::vector<Kernel> kernels = available_kernels();
  ASSERT_EQ(kernels.back(), Kernel::scalar);
  for (const double relaxation : {1., 1.3})
    for (const bool cone : {true, false})
    {
      const auto [c0, v0, s0] = solve(Kernel::scalar, 1, relaxation, cone);
      ASSERT_GT(s0.residual, 0.);
      for (const Kernel kernel : kernels)
        for (const unsigned threads : {1u, 2u})
        {
          if (kernel == Kernel::scalar && threads == 1)
            continue;
          const auto [c, v, s] = solve(kernel, threads, relaxation, cone);
          const std::string what
            = kernel_name(kernel) + ", " + std::to_string(threads)
              + " threads, relaxation " + std::to_string(relaxation)
              + (cone ? ", shifted cone" : ", paper");
          ASSERT_EQ(c.size(), c0.size());
          std::size_t differ = 0;
          for (std::size_t k = 0; k < c0.size(); ++k)
            differ += c.r_n(k) != c0.r_n(k) || c.r_t(k) != c0.r_t(k);
          EXPECT_EQ(differ, 0u) << what << ": impulses differ";
          ASSERT_EQ(v.size(), v0.size());
          differ = 0;
          for (std::size_t b = 0; b < v0.size(); ++b)
            differ += v[b].vx != v0[b].vx || v[b].vy != v0[b].vy
                      || v[b].w != v0[b].w;
          EXPECT_EQ(differ, 0u) << what << ": velocities differ";
          EXPECT_EQ(s.residual, s0.residual) << what;
          EXPECT_EQ(s.sweeps, s0.sweeps) << what;
        }
    }
}

// The vector kernels are built and chosen wherever the processor has their
// instruction set (so the test above covers them there, and no build
// silently falls back to the scalar kernel); a kernel the processor lacks
// is refused naming the entry.
TEST(DemNsgs, VectorKernelsWhereTheProcessorHasThem)
{
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  EXPECT_EQ(kernel_available(Kernel::avx2),
            bool(__builtin_cpu_supports("avx2")));
  EXPECT_EQ(kernel_available(Kernel::avx512),
            bool(__builtin_cpu_supports("avx512f")));
#endif
  EXPECT_TRUE(kernel_available(Kernel::scalar));
  for (const Kernel k : {Kernel::avx512, Kernel::avx2})
    if (!kernel_available(k))
    {
      SolverParameters p;
      p.kernel = k;
      try
      {
        p.check();
        ADD_FAILURE() << kernel_name(k) << " accepted";
      }
      catch (const std::invalid_argument &e)
      {
        EXPECT_NE(std::string(e.what()).find("Solver/Kernel = "
                                             + kernel_name(k)),
                  std::string::npos)
          << e.what();
      }
    }
  EXPECT_EQ(kernel_from_name("avx2"), Kernel::avx2);
  EXPECT_THROW(kernel_from_name("sse"), std::invalid_argument);
}

// Cohesion only for the contacts present when it is switched on: a disk
// that touches later gets no cohesion; with the option off it does.
TEST(DemLaws, CohesionOnlyForExistingContacts)
{
  for (const bool existing_only : {true, false})
  {
    System s;
    s.disks.add(0., 0., 0.01, 1000.);
    s.disks.add(0.02, 0., 0.01, 1000.);  // touching disk 0
    s.disks.add(0.045, 0., 0.01, 1000.); // 5 mm away, approaching
    s.disks.vx[2] = -0.1;
    SimulationParameters p;
    p.gravity                    = 1e-3; // F_adh = Bond m_ij g needs g
    p.law.bond                   = 1e6;
    p.law.cohesion_existing_only = existing_only;
    p.law.normal_law             = NormalLaw::inelastic;
    Simulation sim(s, p);
    for (int k = 0; k < 400; ++k) // 0.08 s: disk 2 arrives after 0.05 s
      sim.step();
    const auto &c     = sim.contacts();
    const auto &g     = sim.graph();
    bool        first = false, second = false;
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      const auto p_ = c.pair(k);
      if (g.a[p_] == 0 && g.b[p_] == 1)
        first = c.cohesion(k) > 0.;
      if (g.a[p_] == 1 && g.b[p_] == 2)
        second = c.cohesion(k) > 0.;
    }
    EXPECT_TRUE(first);
    EXPECT_EQ(second, !existing_only);
  }
}
