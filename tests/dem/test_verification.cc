// Verification of the Moreau-Jean solver against exact solutions of
// rigid-body contact mechanics (free fall, impacts, rolling and sliding on
// an incline, cohesive pull-off, momentum). Each tolerance is justified
// where it is asserted.

#include <gtest/gtest.h>

#include <slump/dem/rain_box.h>
#include <slump/dem/simulation.h>

#include "scratch_directory.h"
#include "test_helpers.h"

#include <cmath>
#include <cstring>

using namespace slump::dem;
using slump::dem::testing::disk_on_incline;
using slump::dem::testing::exact_parameters;

namespace
{
  constexpr double g = 9.81;
}

// Free fall: for theta = 1/2, v+ = v - h g and q+ = q + h (v + v+) / 2 is
// the exact solution of constant acceleration, so after n steps the state
// equals y0 + v0 t - g t^2 / 2 up to the round-off of n additions
// (relative 1e-12 over 2000 steps is ~1e3 ulps, far above the ~n eps drift
// and far below any O(h) error, which would be ~1e-4).
TEST(DemVerification, FreeFallIsExact)
{
  System s;
  s.disks.add(0., 10., 0.01, 2600.);
  s.disks.vx[0]    = 0.3;
  s.disks.vy[0]    = 2.;
  s.disks.omega[0] = 1.5;
  Simulation sim(s, exact_parameters(1e-3));
  for (int k = 0; k < 2000; ++k)
    sim.step();
  const double t = sim.time();
  const auto  &d = sim.system().disks;
  EXPECT_NEAR(t, 2., 1e-12);
  EXPECT_NEAR(d.y[0], 10. + 2. * t - 0.5 * g * t * t, 1e-12 * 10.);
  EXPECT_NEAR(d.vy[0], 2. - g * t, 1e-12 * 20.);
  EXPECT_NEAR(d.x[0], 0.3 * t, 1e-12);
  EXPECT_NEAR(d.rotation[0], 1.5 * t, 1e-12);
  EXPECT_EQ(sim.last_step().contacts, 0u);
}

// Bouncing disk, Newton restitution e = 0.1: apex heights H_k = e^(2k) H0
// and time to rest t_inf = (v0/g)(1 + 2e/(1 - e)) = 1.222 v0/g.
TEST(DemVerification, BouncingDiskApexesAndTimeToRest)
{
  const double H0 = 0.05, R = 0.002, e = 0.1, h = 1e-6;
  System       s;
  s.walls.push_back(Wall::half_plane(0., 0., 0., 1., "floor"));
  s.disks.add(0., R + H0, R, 2600.);
  auto p            = exact_parameters(h, NormalLaw::restitution);
  p.law.restitution = e;
  Simulation sim(s, p);

  std::vector<double> apex;
  double              top = -1., last_flight = 0.;
  bool                landed = false;
  const double        v0     = std::sqrt(2. * g * H0);
  while (sim.time() < 0.2)
  {
    sim.step();
    const double gap     = sim.system().disks.y[0] - R;
    const bool   contact = sim.last_step().compressive > 0;
    if (contact)
    {
      if (landed && top > 0.)
        apex.push_back(top);
      landed = true;
      top    = -1.;
    }
    else
    {
      last_flight = sim.time();
      if (landed)
        top = std::max(top, gap);
    }
  }
  ASSERT_GE(apex.size(), 2u);
  // An impact is resolved within the step in which the mid-step gap
  // closes: the disk may travel up to h |v| into the floor before the
  // velocity jump, and this penetration stays. The apex of bounce k is
  // therefore exact up to 2 h v_k (penetration at the two impacts that
  // bracket it, v_k = e^(k-1) v0 the impact speed) plus g h^2.
  for (std::size_t k = 1; k <= 2; ++k)
  {
    const double exact = std::pow(e, 2. * k) * H0;
    const double vk    = std::pow(e, k - 1.) * v0;
    EXPECT_NEAR(apex[k - 1], exact, 2. * h * vk + g * h * h) << "bounce " << k;
  }
  // Time to rest. The resolved bounces end within a step of the exact
  // instants, but the penetration of up to delta = h v0 left by the first
  // impact is never undone (velocity-level Signorini), so the bounces whose
  // apex e^(2k) H0 is below delta happen inside the contact zone and are cut
  // short: the series is lost from e^k ~ sqrt(h v0 / H0) on, i.e. at most
  // (2 v0 / g) sqrt(h v0 / H0) / (1 - e) (9e-5 s here, against t_inf =
  // 0.1234 s; an O(sqrt(h)) bound).
  const double t_rest = v0 / g * (1. + 2. * e / (1. - e));
  EXPECT_NEAR(t_rest / (v0 / g), 1.2222, 1e-4);
  EXPECT_NEAR(last_flight,
              t_rest,
              2. * v0 / g * std::sqrt(h * v0 / H0) / (1. - e));
  EXPECT_LT(last_flight, t_rest); // the series is cut, never lengthened
}

namespace
{
  // Velocity along the incline (down-slope positive) and angular velocity
  // of a disk released at rest on an incline after time T.
  struct InclineResult
  {
    double a, alpha_dot, t;
  };
  InclineResult run_incline(double alpha_deg, bool locked, double mu = 0.5)
  {
    const double alpha = alpha_deg * M_PI / 180., R = 0.01, h = 1e-4;
    auto         p      = exact_parameters(h);
    p.law.wall_friction = mu;
    Simulation sim(disk_on_incline(alpha, R, locked), p);
    for (int k = 0; k < 2000; ++k)
      sim.step();
    const auto  &d = sim.system().disks;
    const double v = -(d.vx[0] * std::cos(alpha) + d.vy[0] * std::sin(alpha));
    // The disk must stay on the incline (normal velocity ~ 0).
    EXPECT_NEAR(-d.vx[0] * std::sin(alpha) + d.vy[0] * std::cos(alpha),
                0.,
                1e-10);
    return {v / sim.time(), d.omega[0] / sim.time(), sim.time()};
  }
} // namespace

// Rolling without slip below tan alpha = 3 mu (alpha = 30 deg < 56.3 deg):
// a = (2/3) g sin alpha. The contact sticks, the step's local problem is
// solved exactly (W diagonal), so the discrete acceleration is exact up to
// the solver tolerance 1e-12 and round-off: relative 1e-9.
TEST(DemVerification, InclineRollsWithoutSlipBelowThreeMu)
{
  const double alpha = 30. * M_PI / 180., R = 0.01;
  const auto   r = run_incline(30., false);
  EXPECT_NEAR(r.a, 2. / 3. * g * std::sin(alpha), 1e-9 * g);
  EXPECT_NEAR(std::abs(r.alpha_dot), r.a / R, 1e-9 * g / R); // no slip
}

// Sliding above tan alpha = 3 mu (alpha = 60 deg): a = g (sin - mu cos),
// angular acceleration 2 mu g cos / R; exact per step as above.
TEST(DemVerification, InclineSlidesAboveThreeMu)
{
  const double alpha = 60. * M_PI / 180., R = 0.01, mu = 0.5;
  const auto   r = run_incline(60., false);
  EXPECT_NEAR(r.a, g * (std::sin(alpha) - mu * std::cos(alpha)), 1e-9 * g);
  EXPECT_NEAR(std::abs(r.alpha_dot),
              2. * mu * g * std::cos(alpha) / R,
              1e-9 * g / R);
}

// A disk whose rotation is locked sticks when tan alpha <= mu (alpha = 20
// deg < 26.57 deg) and slides with g (sin - mu cos) above (35 deg). Sticking
// is exact: the velocity stays at round-off level (1e-12 m/s after 0.2 s).
TEST(DemVerification, LockedDiskSticksBelowAtanMu)
{
  const auto stick = run_incline(20., true);
  EXPECT_NEAR(stick.a * stick.t, 0., 1e-12);
  const auto   slide = run_incline(35., true);
  const double alpha = 35. * M_PI / 180.;
  EXPECT_NEAR(slide.a, g * (std::sin(alpha) - 0.5 * std::cos(alpha)), 1e-9 * g);
  // Just beyond the threshold (27 deg > 26.57 deg) it does slide.
  const auto   edge = run_incline(27., true);
  const double a27  = 27. * M_PI / 180.;
  EXPECT_NEAR(edge.a, g * (std::sin(a27) - 0.5 * std::cos(a27)), 1e-9 * g);
  EXPECT_GT(edge.a, 0.);
}

namespace
{
  // A disk hanging under a ceiling with cohesion Bond; returns its drop
  // (m) after 0.3 s.
  double hang_under_ceiling(double bond)
  {
    const double R = 0.0025;
    System       s;
    s.walls.push_back(Wall::half_plane(0., 0., 0., -1., "ceiling"));
    s.disks.add(0., -R, R, 2600.);
    auto p     = exact_parameters(2e-4, NormalLaw::restitution);
    p.law.bond = bond;
    Simulation sim(s, p);
    while (sim.time() < 0.3)
      sim.step();
    return -R - sim.system().disks.y[0];
  }
} // namespace

// Cohesive pull-off: with the wall's mass infinite m_ij = m/2, so
// F_adh = Bond m g / 2 holds the weight m g when Bond >= 2. At Bond 2.05 the
// disk must not move at all (the tensile impulse m g h is within the
// threshold, solved exactly: drop at round-off, < 1e-12 m); at Bond 1.95
// it is torn off and falls freely (g t^2 / 2 = 0.44 m after 0.3 s; we ask
// for more than 0.1 m).
TEST(DemVerification, CohesivePullOffAtBondTwo)
{
  EXPECT_NEAR(hang_under_ceiling(2.05), 0., 1e-12);
  EXPECT_GT(hang_under_ceiling(1.95), 0.1);
}

namespace
{
  struct Hanging
  {
    double        drop;         // m, after 0.3 s
    double        time;         // s, the end of the run
    unsigned      broken_steps; // steps in which a bond broke
    std::uint64_t broken_at;    // the step of the first break (0: none)
  };

  // A disk touching a ceiling (gap 0), bonded to it by a force-threshold
  // bond (formed at zero gap, Cohesion range 0) and loaded by its weight:
  // F_adh = Bond m g / 2 (m_ij = m/2 against a wall), so the tension the
  // bond must carry is m g = (2 / Bond) F_adh.
  Hanging hang_on_force_threshold_bond(const double tension_over_adhesion)
  {
    const double R = 0.0025;
    System       s;
    s.walls.push_back(Wall::half_plane(0., 0., 0., -1., "ceiling"));
    s.disks.add(0., -R, R, 2600.);
    auto p               = exact_parameters(2e-4, NormalLaw::restitution);
    p.law.bond           = 2. / tension_over_adhesion;
    p.law.bond_model     = BondModel::force_threshold;
    p.law.cohesion_range = 0.;
    p.law.cohesion_existing_only = true;
    Simulation sim(s, p);
    Hanging    h{0., 0., 0, 0};
    while (sim.time() < 0.3)
    {
      sim.step();
      if (sim.last_step().bonds_broken > 0)
      {
        ++h.broken_steps;
        if (h.broken_at == 0)
          h.broken_at = sim.step_number();
      }
    }
    h.drop = -R - sim.system().disks.y[0];
    h.time = sim.time();
    return h;
  }
} // namespace

// The force-threshold bond (the paper's "maximum value attainable by a
// force in extension before the contact is disrupted and opens"): loaded at
// 0.99 F_adh it holds for good (no break, the disk does not move: the
// solve is exact, drop at round-off < 1e-12 m); at 1.01 F_adh it breaks in
// the first step (the tension would exceed F_adh, the contact opens) and
// never bonds again: the disk then falls freely from the end of that step,
// drop = g (t - h)^2 / 2 up to what the first step gave it, at most the
// step's acceleration 0.01 g over h carried over t: 0.01 g h t = 6e-6 m.
TEST(DemVerification, ForceThresholdBondHoldsBelowAndBreaksAboveAdhesion)
{
  const Hanging holds = hang_on_force_threshold_bond(0.99);
  EXPECT_NEAR(holds.drop, 0., 1e-12);
  EXPECT_EQ(holds.broken_steps, 0u);
  const Hanging breaks = hang_on_force_threshold_bond(1.01);
  EXPECT_EQ(breaks.broken_at, 1u);
  EXPECT_EQ(breaks.broken_steps, 1u);
  const double h = 2e-4, t = breaks.time;
  EXPECT_NEAR(breaks.drop, 0.5 * g * (t - h) * (t - h), 0.01 * g * h * t);
}

// A column of ten disks at rest on the floor: the impulse on the floor over
// a step equals the total weight times h. The residual error is that of
// the Gauss-Seidel iterate, bounded by the Quad tolerance 1e-12 times the
// number of contacts of the chain: relative 1e-9.
TEST(DemVerification, StackedDisksFloorImpulseEqualsWeight)
{
  const double R = 0.0025, h = 2e-4;
  System       s;
  s.walls.push_back(Wall::half_plane(0., 0., 0., 1., "floor"));
  for (int k = 0; k < 10; ++k)
    s.disks.add(0., R + 2. * R * k, R, 2600.);
  Simulation sim(s, exact_parameters(h));
  for (int k = 0; k < 200; ++k)
    sim.step();
  const auto &c             = sim.contacts();
  double      floor_impulse = 0.;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (sim.graph().wall[c.pair(k)])
      floor_impulse += c.r_n(k);
  const double weight_h = sim.system().disks.total_mass() * g * h;
  EXPECT_NEAR(floor_impulse, weight_h, 1e-9 * weight_h);
  // And the column is at rest.
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_NEAR(sim.system().disks.vy[k], 0., 1e-12);
}

// A free oblique collision of two unequal disks without gravity, with
// friction and restitution e = 0.5: the impulses are equal and opposite,
// so the total linear momentum is conserved to round-off (1e-15 relative),
// the relative normal velocity is reversed and scaled by e exactly
// (Newton's law holds at the solution), and no energy is created.
TEST(DemVerification, TwoDiskCollisionConservesMomentum)
{
  System s;
  s.disks.add(0., 0., 0.01, 2600.);
  s.disks.add(0.0205, 0.006, 0.0075, 1500.);
  s.disks.vx[0]     = 1.;
  s.disks.omega[1]  = 3.;
  auto p            = exact_parameters(1e-5, NormalLaw::restitution);
  p.gravity         = 0.;
  p.law.restitution = 0.5;
  Simulation   sim(s, p);
  const auto  &d         = sim.system().disks;
  const double px        = d.mass[0] * d.vx[0] + d.mass[1] * d.vx[1];
  const double py        = d.mass[0] * d.vy[0] + d.mass[1] * d.vy[1];
  const double e0        = d.kinetic_energy();
  double       un_before = 0., un_after = 0.;
  bool         collided = false;
  for (int k = 0; k < 3000; ++k)
  {
    const double vx0 = d.vx[1] - d.vx[0], vy0 = d.vy[1] - d.vy[0];
    sim.step();
    if (!collided && sim.last_step().compressive > 0)
    {
      collided      = true;
      const auto &c = sim.contacts();
      un_before     = vx0 * c.nx(0) + vy0 * c.ny(0);
      un_after = (d.vx[1] - d.vx[0]) * c.nx(0) + (d.vy[1] - d.vy[0]) * c.ny(0);
    }
  }
  ASSERT_TRUE(collided);
  EXPECT_NEAR(d.mass[0] * d.vx[0] + d.mass[1] * d.vx[1],
              px,
              1e-15 * std::abs(px));
  EXPECT_NEAR(d.mass[0] * d.vy[0] + d.mass[1] * d.vy[1],
              py,
              1e-15 * std::abs(px));
  EXPECT_LT(un_before, 0.);
  EXPECT_NEAR(un_after, -0.5 * un_before, 1e-12 * std::abs(un_before));
  EXPECT_LE(d.kinetic_energy(), e0 * (1. + 1e-12));
  EXPECT_GT(d.vx[1], 0.); // the struck disk moves off
}

namespace
{
  System small_rain(std::uint64_t seed, unsigned n = 200)
  {
    Rng               rng(seed);
    RainBoxParameters r;
    r.n_disks = n;
    r.width   = 0.06;
    return make_rain_box(r, rng);
  }

  bool same_state(const Simulation &a, const Simulation &b)
  {
    const auto &x = a.system().disks, &y = b.system().disks;
    auto eq = [](const std::vector<double> &u, const std::vector<double> &v)
    {
      return u.size() == v.size()
             && std::memcmp(u.data(), v.data(), u.size() * sizeof(double)) == 0;
    };
    return a.time() == b.time() && eq(x.x, y.x) && eq(x.y, y.y)
           && eq(x.vx, y.vx) && eq(x.vy, y.vy) && eq(x.omega, y.omega)
           && eq(x.displacement, y.displacement)
           && eq(a.graph().r_n, b.graph().r_n);
  }

  SimulationParameters cohesive_parameters(const BondModel model
                                           = BondModel::range)
  {
    SimulationParameters p;
    // The force-threshold variant under the inelastic law, which keeps a
    // broken bond's contact in the problem while its gap is within the
    // alert distance (so a stale tensile warm start would show).
    p.law.normal_law = model == BondModel::range ? NormalLaw::restitution
                                                 : NormalLaw::inelastic;
    p.law.bond       = 20.;
    p.law.cohesion_start_time    = 0.04;
    p.law.bond_model             = model;
    p.law.cohesion_existing_only = model == BondModel::range;
    p.seed                       = 11;
    return p;
  }
} // namespace

// Determinism: the same seed gives bit-identical runs; two threads and the
// fastest kernel here give the same bits as the scalar kernel on one thread
// (the blocks share no disk and are summed in order; the kernels do the
// same arithmetic in the same order). Both bond models: the force-threshold
// bonds form on contact (not only the existing ones) so that bonds break
// during the run, and a broken bond's impulses are dropped in every kernel.
TEST(DemVerification, DeterministicAndThreadIndependent)
{
  for (const auto model : {BondModel::range, BondModel::force_threshold})
  {
    auto p           = cohesive_parameters(model);
    p.solver.threads = 1;
    p.solver.kernel  = Kernel::scalar;
    Simulation a(small_rain(3), p), b(small_rain(3), p);
    p.solver.threads = 2;
    p.solver.kernel  = available_kernels().front();
    Simulation c(small_rain(3), p);
    unsigned   broken = 0;
    for (int k = 0; k < 400; ++k)
    {
      a.step();
      b.step();
      c.step();
      broken += a.last_step().bonds_broken;
    }
    EXPECT_TRUE(same_state(a, b)) << bond_model_name(model);
    EXPECT_TRUE(same_state(a, c)) << bond_model_name(model);
    EXPECT_GT(a.last_step().contacts, 100u);
    if (model == BondModel::force_threshold)
    {
      EXPECT_GT(broken, 0u);
    }
  }
}

// The contacts of a step are assembled in place of the last step's as long
// as they are the same pairs in the same order (ContactSet::clear); a run
// restarted from its checkpoint at every step assembles every step anew,
// and gives the bits of the uninterrupted run. Both bond models (a broken
// force-threshold bond drops its impulses in its lane as in the graph).
TEST(DemVerification, ContactsReusedFromStepToStepAsAssembledAnew)
{
  const slump_test::ScratchDirectory scratch;
  const auto                         file = scratch.path("every_step.bin");
  for (const auto model : {BondModel::range, BondModel::force_threshold})
  {
    const auto p = cohesive_parameters(model);
    Simulation full(small_rain(3), p), restarted(small_rain(3), p);
    unsigned   broken = 0;
    for (int k = 0; k < 400; ++k)
    {
      full.step();
      restarted.write_checkpoint(file);
      restarted.read_checkpoint(file); // the same state, the contacts anew
      restarted.step();
      broken += full.last_step().bonds_broken;
      ASSERT_TRUE(same_state(full, restarted))
        << bond_model_name(model) << ", step " << k;
    }
    EXPECT_GT(full.last_step().contacts, 100u);
    if (model == BondModel::force_threshold)
    {
      EXPECT_GT(broken, 0u);
    }
  }
}

// Restart: a run checkpointed at step 250 and continued from the file
// reproduces the uninterrupted run bit for bit (cohesion switched on in
// between, so the cohesion flags and the generator state are exercised).
TEST(DemVerification, RestartReproducesTrajectory)
{
  const auto                         p = cohesive_parameters();
  const slump_test::ScratchDirectory scratch;
  const auto                         file = scratch.path("restart.bin");
  Simulation full(small_rain(5), p), first(small_rain(5), p);
  for (int k = 0; k < 500; ++k)
    full.step();
  for (int k = 0; k < 250; ++k)
    first.step();
  first.write_checkpoint(file, {1., 2.});
  Simulation second(small_rain(99), p); // a different system, replaced
  const auto extra = second.read_checkpoint(file);
  EXPECT_EQ(extra, (std::vector<double>{1., 2.}));
  for (int k = 0; k < 250; ++k)
    second.step();
  EXPECT_TRUE(same_state(full, second));
  EXPECT_TRUE(full.cohesion_active());
}
