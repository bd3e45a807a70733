

#include <slump/dem/simulation.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slump::dem
{
  namespace
  {
    using Clock = std::chrono::steady_clock;
    double seconds(const Clock::time_point a, const Clock::time_point b)
    {
      return std::chrono::duration<double>(b - a).count();
    }
  } // namespace

  Simulation::Simulation(System system, const SimulationParameters &p)
      : sys(std::move(system))
      , prm(p)
      , rng(p.seed)
  {
    prm.check();
    for (std::size_t k = 0; k < sys.disks.size(); ++k)
      if (!(sys.disks.radius[k] > 0.) || !(sys.disks.mass[k] > 0.))
        throw std::invalid_argument("disk " + std::to_string(k)
                                    + ": radius and mass must be > 0");
  }

  void Simulation::remove_wall(const std::size_t index)
  {
    if (index >= sys.walls.size())
      throw std::out_of_range("remove_wall: no wall " + std::to_string(index));
    sys.walls[index].active = false;
    rebuild_needed          = true;
  }

  void Simulation::invalidate_contacts()
  {
    rebuild_needed = true;
  }

  void Simulation::remove_disks(const std::vector<bool> &remove)
  {
    Disks            &d = sys.disks;
    const std::size_t n = d.size();
    if (remove.size() != n)
      throw std::invalid_argument("remove_disks: one flag per disk needed");
    for (auto *v : d.fields())
    {
      std::size_t kept = 0;
      for (std::size_t k = 0; k < n; ++k)
        if (!remove[k])
          (*v)[kept++] = (*v)[k];
      v->resize(kept);
    }
    contact_graph  = ContactGraph(); // indices changed: no warm start
    contact_set    = ContactSet();
    rebuild_needed = true;
  }

  void Simulation::add_step_callback(std::function<void(const Simulation &)> f)
  {
    callbacks.push_back(std::move(f));
  }

  void Simulation::run_until(const double end_time)
  {
    while (current_time < end_time - 0.5 * prm.time_step)
      step();
  }

  AdhesionRule Simulation::adhesion_rule() const
  {
    return {prm.law.bond,
            prm.gravity,
            mean_grain_mass(sys.disks),
            prm.law.bond_normalisation};
  }

  BondRule Simulation::bond_rule() const
  {
    return {prm.law.bond_model,
            prm.law.cohesion_existing_only,
            prm.law.cohesion_range,
            rebuild_alert};
  }

  // Cohesion is switched on at the start of the first step that ends after
  // the cohesion start time. With "existing contacts only", the pairs whose
  // gap is then within the cohesion range are marked and no other pair ever
  // becomes cohesive; a marked pair that opens beyond the range loses its
  // cohesion for good.
  void Simulation::switch_cohesion_on()
  {
    cohesion_on = true;
    // The rough list must exist and hold the new pairs' default flag.
    const double rmax = sys.disks.max_radius();
    contact_graph.rebuild(sys.disks,
                          sys.walls,
                          prm.rough_distance * rmax,
                          adhesion_rule(),
                          !prm.law.cohesion_existing_only,
                          prm.alert_distance * rmax,
                          prm.solver.partition,
                          prm.solver.strips);
    rebuild_needed      = false;
    steps_since_rebuild = 0;
    x_rebuild           = sys.disks.x;
    y_rebuild           = sys.disks.y;
    max_move2           = 0.;
    rebuild_alert       = prm.alert_distance * rmax;
    rebuild_rough       = prm.rough_distance * rmax;
    const auto    &d    = sys.disks;
    const BondRule rule = bond_rule();
    for (std::size_t p = 0; p < contact_graph.size(); ++p)
    {
      const std::uint32_t a = contact_graph.a[p], b = contact_graph.b[p];
      double              g;
      if (contact_graph.wall[p])
      {
        if (!sys.walls[b].cohesive)
        {
          contact_graph.cohesive[p] = bond_state::none;
          continue;
        }
        g = wall_gap(sys.walls[b], d.x[a], d.y[a], d.radius[a]).gap;
      }
      else
        g = std::hypot(d.x[b] - d.x[a], d.y[b] - d.y[a]) - d.radius[a]
            - d.radius[b];
      contact_graph.cohesive[p] = rule.initial_state(g);
    }
  }

  void Simulation::step()
  {
    const auto   t0   = Clock::now();
    const double h    = prm.time_step;
    const double rmax = sys.disks.max_radius();
    diagnostics       = StepDiagnostics();

    if (!cohesion_on && prm.law.bond > 0.
        && current_time + 0.5 * h >= prm.law.cohesion_start_time)
      switch_cohesion_on();

    // Rough list: every rough_interval steps, after a change of the system,
    // of the distances or of the strips, or when a disk moved far enough since
    // the last rebuild for an unlisted pair to come within the alert distance.
    const double alert = prm.alert_distance * rmax;
    const double rough = prm.rough_distance * rmax;
    if (rebuild_needed || steps_since_rebuild >= prm.rough_interval
        || alert != rebuild_alert || rough != rebuild_rough
        || contact_graph.tasks.strips != prm.solver.strips
        || 4. * max_move2 > (rough - alert) * (rough - alert)
        || x_rebuild.size() != sys.disks.size())
    {
      contact_graph.rebuild(sys.disks,
                            sys.walls,
                            rough,
                            adhesion_rule(),
                            cohesion_on && !prm.law.cohesion_existing_only,
                            alert,
                            prm.solver.partition,
                            prm.solver.strips);
      rebuild_needed      = false;
      steps_since_rebuild = 0;
      x_rebuild           = sys.disks.x;
      y_rebuild           = sys.disks.y;
      max_move2           = 0.;
      rebuild_alert       = alert;
      rebuild_rough       = rough;
      diagnostics.rebuilt = true;
      ++stats.rebuilds;
    }
    ++steps_since_rebuild;

    assemble();
    const auto t1 = Clock::now();

    const SolveStatistics s = solver.solve(contact_set, slots, prm.solver, rng);
    const auto            t2 = Clock::now();

    update();
    if (cohesion_on && prm.law.bond_model == BondModel::force_threshold)
      diagnostics.bonds_broken
        = break_saturated_bonds(contact_set,
                                slots,
                                prm.theta * prm.time_step,
                                prm.law.cohesion_range,
                                contact_graph);
    const auto t3 = Clock::now();

    diagnostics.sweeps    = s.sweeps;
    diagnostics.residual  = s.residual;
    diagnostics.converged = s.converged;
    stats.sweeps += s.sweeps;
    stats.updates += s.updates;
    stats.unconverged_steps += s.converged ? 0 : 1;
    stats.detection_time += seconds(t0, t1);
    stats.solve_time += seconds(t1, t2);
    stats.update_time += seconds(t2, t3);
    ++stats.steps;
    for (const auto &f : callbacks)
      f(*this);
  }

  // The step's problem at the middle configuration q_m = q + (1 - theta) h v:
  // for each rough pair the gap and normal (ContactGraph::fine_test), the
  // law's offsets, the warm start; then the slot velocities
  // v_free + M^-1 H r0.
  void Simulation::assemble()
  {
    const double h = prm.time_step, th = prm.theta, s = (1. - th) * h;
    const auto  &d           = sys.disks;
    const auto  &law         = prm.law;
    const double alert       = rebuild_alert;
    const bool   restitution = law.normal_law == NormalLaw::restitution;
    const bool   shifted
      = law.friction_threshold == FrictionThreshold::shifted_cone;
    const std::size_t n     = d.size();
    const BondRule    bonds = bond_rule();

    auto &g = contact_graph;
    // The disks' slots, then the idle slots of the packed blocks, one per
    // task of the sweep (contact_set.h), each alone in its 64-byte cache
    // line (slots n + 2, n + 4, ... of 32 bytes from a 32-byte aligned
    // start; n, n + 1, n + 3, ... unused), then one per wall contact.
    const unsigned n_tasks = g.tasks.size();
    idle_slots.resize(n_tasks);
    for (unsigned t = 0; t < n_tasks; ++t)
      idle_slots[t] = std::uint32_t(n + 2 + 2 * t);
    contact_set.clear(shifted, g.tasks, idle_slots, g.identity);
    slots.assign(n + 2 * n_tasks + 2, BodySlot{0., 0., 0., 0.});
    slot_levers.assign(n + 2 * n_tasks + 2, BodyLever{0., 0.});
    for (std::size_t k = 0; k < n; ++k)
    {
      slots[g.slot_of[k]]
        = {d.vx[k], d.vy[k] - h * prm.gravity, d.omega[k], d.inv_mass[k]};
      slot_levers[g.slot_of[k]] = {d.radius[k], d.radius[k] * d.inv_inertia[k]};
    }

    g.fine_test(d, sys.walls, s);
    for (const Segment &seg : g.segments)
    {
      contact_set.begin_segment(seg.block, seg.colour);
      for (unsigned p = seg.begin; p < seg.end; ++p)
      {
        const std::uint32_t a = g.a[p], b = g.b[p];
        const double        gap = g.gap[p], un0 = g.un0[p];
        std::uint32_t       slot_i = g.slot_of[a], slot_j = 0;
        double              mu = law.friction;
        if (g.wall[p])
        {
          if (!sys.walls[b].active)
          {
            g.r_n[p] = g.r_t[p] = 0.;
            continue;
          }
          slot_i = std::uint32_t(slots.size()); // the wall's own slot
          slot_j = g.slot_of[a];
          // A glued grain rubs like a grain.
          mu = sys.walls[b].kind == Wall::Kind::disk ? law.friction
                                                     : law.wall_friction;
        }
        else
          slot_j = g.slot_of[b];
        // Cohesion: on, a wall that bonds, and the bond model's rule.
        const bool cohesive = cohesion_on
                              && (!g.wall[p] || sys.walls[b].cohesive)
                              && bonds.acts(gap, g.cohesive[p]);
        double c_n;
        if (restitution && gap <= 0.)
          c_n = law.restitution * std::min(un0, 0.);
        // The gap offset for the inelastic law, for cohesive pairs, and,
        // under Newton's law, for an enduring contact (it carried an
        // impulse last step) that has opened by less than the alert
        // distance: it stays in the problem (so the warm start is kept and
        // a resting contact that opens by round-off does not drop out and
        // come back as an impact), while a new impact is left to Newton's
        // law and keeps its restitution.
        else if (gap <= alert && (!restitution || cohesive || g.r_n[p] != 0.))
          c_n = gap > 0. ? gap / (th * h) : 0.;
        else
        {
          g.r_n[p] = g.r_t[p] = 0.; // open: not in the problem
          continue;
        }
        if (g.wall[p])
        {
          const Wall &w = sys.walls[b];
          slots.push_back({w.vx, w.vy, 0., 0.});
          slot_levers.push_back({0., 0.});
        }
        const double coh = cohesive ? g.adhesion[p] * h : 0.;
        contact_set.push_back(slot_i,
                              slot_j,
                              p,
                              g.nx[p],
                              g.ny[p],
                              g.inv_wnn[p],
                              g.inv_wtt[p],
                              c_n,
                              coh,
                              mu,
                              g.r_n[p],
                              g.r_t[p],
                              slot_levers[slot_i],
                              slot_levers[slot_j]);
      }
      contact_set.end_segment();
    }
    NsgsSolver::apply_impulses(contact_set, slots);
  }

  // v+ from the solver, q+ = q + h ((1 - theta) v + theta v+), the walls
  // moved by h v_w, the impulses stored in the rough list for the next warm
  // start, and the step's counts.
  void Simulation::update()
  {
    const double h = prm.time_step, th = prm.theta;
    auto        &d      = sys.disks;
    double       move2  = max_move2;
    bool         finite = true;
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      const BodySlot &sl = slots[contact_graph.slot_of[k]];
      const double    vx = sl.vx, vy = sl.vy, w = sl.w;
      const double    dx = h * ((1. - th) * d.vx[k] + th * vx);
      const double    dy = h * ((1. - th) * d.vy[k] + th * vy);
      d.x[k] += dx;
      d.y[k] += dy;
      d.rotation[k] += h * ((1. - th) * d.omega[k] + th * w);
      d.displacement[k] += std::sqrt(dx * dx + dy * dy);
      d.vx[k]         = vx;
      d.vy[k]         = vy;
      d.omega[k]      = w;
      const double ex = d.x[k] - x_rebuild[k], ey = d.y[k] - y_rebuild[k];
      move2  = std::max(move2, ex * ex + ey * ey);
      finite = finite && std::isfinite(dx + dy + w);
    }
    max_move2 = move2;
    if (!finite)
      throw std::runtime_error("the contact dynamics diverged at step "
                               + std::to_string(n_steps + 1)
                               + " (t = " + std::to_string(current_time + h)
                               + " s): a velocity is not finite");
    for (auto &w : sys.walls)
    {
      w.px += h * w.vx;
      w.py += h * w.vy;
      w.qx += h * w.vx;
      w.qy += h * w.vy;
    }
    const auto  &c         = contact_set;
    const double cone      = c.shifted_cone ? 1. : 0.;
    unsigned     counts[4] = {0, 0, 0, 0};
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      const double r_n = c.r_n(k), r_t = c.r_t(k), coh = c.cohesion(k);
      contact_graph.r_n[c.pair(k)] = r_n;
      contact_graph.r_t[c.pair(k)] = r_t;
      const double s               = c.mu(k) * std::max(r_n + cone * coh, 0.);
      counts[0] += r_n > 0.;
      counts[1] += r_n < 0.;
      counts[2] += coh > 0.;
      counts[3] += (s > 0.) & (std::abs(r_t) >= s * (1. - 1e-12));
    }
    diagnostics.compressive = counts[0];
    diagnostics.tensile     = counts[1];
    diagnostics.cohesive    = counts[2];
    diagnostics.sliding     = counts[3];
    diagnostics.contacts    = unsigned(c.size());
    ++n_steps;
    current_time += h;
    diagnostics.step = n_steps;
    diagnostics.time = current_time;
  }

  std::vector<ContactForce> Simulation::contact_forces() const
  {
    std::vector<ContactForce> out;
    const auto               &c = contact_set;
    const auto               &d = sys.disks;
    const double              h = prm.time_step;
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      if (c.r_n(k) == 0. && c.r_t(k) == 0.)
        continue;
      const std::uint32_t p = c.pair(k);
      ContactForce        f;
      // Disk-disk: the normal points from a to b; wall: to the disk a.
      const bool wall    = contact_graph.wall[p];
      f.disk             = wall ? contact_graph.a[p] : contact_graph.b[p];
      f.other            = wall ? -1 - std::int64_t(contact_graph.b[p])
                                : std::int64_t(contact_graph.a[p]);
      f.nx               = c.nx(k);
      f.ny               = c.ny(k);
      f.cx               = d.x[f.disk] - d.radius[f.disk] * f.nx;
      f.cy               = d.y[f.disk] - d.radius[f.disk] * f.ny;
      f.normal_force     = c.r_n(k) / h;
      f.tangential_force = c.r_t(k) / h;
      f.cohesive         = c.cohesion(k) > 0.;
      out.push_back(f);
    }
    return out;
  }

  std::vector<unsigned> Simulation::tensile_contacts_per_disk() const
  {
    std::vector<unsigned> count(sys.disks.size(), 0);
    const auto           &c = contact_set;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.cohesion(k) > 0. && c.r_n(k) < 0.)
      {
        const std::uint32_t p = c.pair(k);
        ++count[contact_graph.a[p]];
        if (!contact_graph.wall[p])
          ++count[contact_graph.b[p]];
      }
    return count;
  }

  std::vector<unsigned> Simulation::loaded_contacts_per_disk() const
  {
    std::vector<unsigned> count(sys.disks.size(), 0);
    const auto           &c = contact_set;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.r_n(k) != 0.)
      {
        const std::uint32_t p = c.pair(k);
        ++count[contact_graph.a[p]];
        if (!contact_graph.wall[p])
          ++count[contact_graph.b[p]];
      }
    return count;
  }
} // namespace slump::dem
