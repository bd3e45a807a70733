#include <slump/common/checks.h>

#include <slump/dem/column_experiment.h>
#include <slump/dem/measures.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace slump::dem
{
  void ColumnParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    const ColumnParameters d;
    prm.enter_subsection("Column");
    prm.declare_entry("Height",
                      std::to_string(d.height_over_d),
                      Double(),
                      "Column height H0 in mean diameters.");
    prm.declare_entry("Half width",
                      std::to_string(d.half_width_over_d),
                      Double(),
                      "Half width R0 of the column in mean diameters (the "
                      "container is 2 R0 wide; both halves are measured).");
    prm.declare_entry("Bond number",
                      "0",
                      Double(),
                      "Bond number switched on after the preparation "
                      "(Contact law/Bond number is not used by this case).");
    prm.declare_entry("Cohesion only for existing contacts",
                      "true",
                      Bool(),
                      "Cohesion only for the contacts of the prepared column.");
    prm.declare_entry(
      "Preparation friction",
      "frictional",
      dealii::Patterns::Selection("frictional|frictionless"),
      "frictional: the grains rain and settle with the Contact law's "
      "friction; frictionless: with friction 0 between grains and against "
      "the walls during the rain and the settling (a denser packing), "
      "restored before cohesion is switched on.");
    prm.declare_entry("Cohesion steps",
                      std::to_string(d.cohesion_steps),
                      Integer(0),
                      "Steps with cohesion on and the walls still in place.");
    prm.declare_entry("Rest criterion",
                      "1e-5",
                      Double(),
                      "At rest when the kinetic energy per grain is below "
                      "this times m_mean g d_mean.");
    prm.declare_entry(
      "Rest ignored fraction",
      "0.02",
      Double(0., 0.5),
      "The slump is at rest when the kinetic energy per grain of all "
      "grains but this fraction of the fastest ones is below the Rest "
      "criterion (disks roll without resistance, so a few grains that left "
      "the column would roll on the floor for ever); the preparation uses "
      "all grains.");
    prm.declare_entry("Minimum preparation time",
                      "0.3",
                      Double(),
                      "Rain time before the rest criterion is tested, s.");
    prm.declare_entry("Maximum preparation time",
                      "3",
                      Double(),
                      "Preparation stops at this time even if not at rest, s.");
    prm.declare_entry("Settle time",
                      "0.05",
                      Double(),
                      "Settling after the trim to H0, s.");
    prm.declare_entry("Minimum slump time",
                      "0.2",
                      Double(),
                      "Time after the release before the rest criterion is "
                      "tested, s.");
    prm.declare_entry("Maximum slump time",
                      "3",
                      Double(),
                      "The slump stops at this time after the release, s.");
    prm.declare_entry("Stability threshold",
                      "0.1",
                      Double(),
                      "Stable when dY is below it (the paper: 0.1).");
    prm.declare_entry(
      "Preparation file",
      "",
      dealii::Patterns::Anything(),
      "The prepared column (after the rain, the trim and the settling, "
      "before cohesion), reused by every run of a Bond sweep at one size: "
      "empty: none; a path ending in '/': a directory, in which the file is "
      "named after H0, R0, the seed and a hash of the preparation's "
      "parameters; otherwise the file. Read when it exists (a file prepared "
      "with other parameters is refused, naming the entry), else written "
      "when the preparation ends (atomically; concurrent runs wait for the "
      "one preparing it). Relative to the working directory.");
    prm.declare_entry("PNG",
                      "false",
                      Bool(),
                      "Write column.png in the output directory at the end: "
                      "the grains at the release and at rest, coloured by "
                      "cumulative displacement since the release (black "
                      "above 5 d, as the paper's Fig. 8), from "
                      "grains_release.csv and grains_final.csv.");
    prm.declare_entry("Plot script",
                      "",
                      dealii::Patterns::Anything(),
                      "The plot script; empty: plot_dem_column.py as "
                      "installed next to slump-dem (share/slump/).");
    prm.declare_entry("Python",
                      "/usr/bin/python3",
                      dealii::Patterns::Anything(),
                      "Python interpreter with matplotlib for the PNG.");
    prm.leave_subsection();
  }

  void ColumnParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Column");
    height_over_d     = prm.get_double("Height");
    half_width_over_d = prm.get_double("Half width");
    bond              = prm.get_double("Bond number");
    cohesion_existing_only
      = prm.get_bool("Cohesion only for existing contacts");
    frictionless_preparation
      = prm.get("Preparation friction") == "frictionless";
    cohesion_steps        = prm.get_integer("Cohesion steps");
    rest_criterion        = prm.get_double("Rest criterion");
    rest_ignored_fraction = prm.get_double("Rest ignored fraction");
    min_preparation_time  = prm.get_double("Minimum preparation time");
    max_preparation_time  = prm.get_double("Maximum preparation time");
    settle_time           = prm.get_double("Settle time");
    min_slump_time        = prm.get_double("Minimum slump time");
    max_slump_time        = prm.get_double("Maximum slump time");
    dy_threshold          = prm.get_double("Stability threshold");
    preparation_file      = prm.get("Preparation file");
    write_png             = prm.get_bool("PNG");
    plot_script           = prm.get("Plot script");
    python                = prm.get("Python");
    prm.leave_subsection();
    require(height_over_d >= 2.,
            "Column/Height",
            height_over_d,
            "must be >= 2 (mean diameters)");
    require(half_width_over_d >= 2.,
            "Column/Half width",
            half_width_over_d,
            "must be >= 2 (mean diameters)");
    require_non_negative("Column/Bond number", bond);
    require_positive("Column/Rest criterion", rest_criterion);
    require_non_negative("Column/Settle time", settle_time);
    require_positive("Column/Maximum preparation time", max_preparation_time);
    require_positive("Column/Maximum slump time", max_slump_time);
    require_positive("Column/Stability threshold", dy_threshold);
  }

  ColumnExperiment::ColumnExperiment(const ColumnParameters  &column,
                                     const RainBoxParameters &g,
                                     std::ostream            &out)
      : prm(column)
      , grains(g)
      , log(out)
  {
    d_mean         = 0.5 * (grains.min_diameter + grains.max_diameter);
    width          = 2. * prm.half_width_over_d * d_mean;
    grains.width   = width;
    grains.n_disks = unsigned(grains_to_rain(column, g));
    // A rough floor reaches beyond the runout of a column of aspect ratio
    // a = H0/R0 <= 3 on either side (R_inf - R0 ~ 1.2 a R0 = 1.2 H0 for 2-D
    // columns, Lajeunesse et al. 2005).
    grains.floor_extension = 2. * prm.height_over_d * d_mean;
  }

  double ColumnExperiment::grains_to_rain(const ColumnParameters  &column,
                                          const RainBoxParameters &g)
  {
    const double d_mean = 0.5 * (g.min_diameter + g.max_diameter);
    const double width  = 2. * column.half_width_over_d * d_mean;
    // Mean disk area for diameters uniform in [a, b]: pi/4 (a^2+ab+b^2)/3.
    const double a = g.min_diameter, b = g.max_diameter;
    const double area = M_PI / 4. * (a * a + a * b + b * b) / 3.;
    return std::ceil(1.15 * 0.8 * width * column.height_over_d * d_mean / area);
  }

  ContactLaw ColumnExperiment::preparation_law(const ContactLaw &law)
  {
    friction            = law.friction;
    wall_friction       = law.wall_friction;
    ContactLaw prepared = law;
    prepared.bond       = 0.; // the preparation is cohesionless
    if (prm.frictionless_preparation)
      prepared.friction = prepared.wall_friction = 0.;
    return prepared;
  }

  RainBoxParameters ColumnExperiment::preparation() const
  {
    return grains;
  }

  bool ColumnExperiment::at_rest(const Simulation &sim,
                                 const double      ignored_fraction) const
  {
    const Disks &d = sim.system().disks;
    if (d.size() == 0)
      return true;
    const double m = d.total_mass() / d.size();
    const double g = std::max(sim.parameters().gravity, 1e-300);
    // Kinetic energy of each grain; the fastest ignored_fraction of them
    // left out.
    std::vector<double> e(d.size());
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      e[k] = 0.5 * d.mass[k] * (d.vx[k] * d.vx[k] + d.vy[k] * d.vy[k]);
      if (d.inv_inertia[k] > 0.)
        e[k] += 0.5 * d.omega[k] * d.omega[k] / d.inv_inertia[k];
    }
    const auto kept = std::max<std::size_t>(
      1, d.size() - std::size_t(ignored_fraction * d.size()));
    std::nth_element(e.begin(), e.begin() + (kept - 1), e.end());
    double sum = 0.;
    for (std::size_t k = 0; k < kept; ++k)
      sum += e[k];
    return sum / kept < prm.rest_criterion * m * g * d_mean;
  }

  void ColumnExperiment::trim(Simulation &sim)
  {
    const Disks      &d   = sim.system().disks;
    const double      top = prm.height_over_d * d_mean;
    std::vector<bool> remove(d.size());
    for (std::size_t k = 0; k < d.size(); ++k)
      remove[k] = d.y[k] > top - 0.5 * d_mean;
    sim.remove_disks(remove);
    log << "Column: prepared at t = " << sim.time() << " s, trimmed to "
        << sim.system().disks.size()
        << " grains below H0 = " << prm.height_over_d << " d\n";
  }

  void ColumnExperiment::release(Simulation &sim)
  {
    Disks &d = sim.system().disks;
    // Solid fraction of the prepared column: one d from the walls and the
    // floor, one d below the top.
    double top = 0.;
    for (std::size_t k = 0; k < d.size(); ++k)
      top = std::max(top, d.y[k] + d.radius[k]);
    height = top;
    phi_prepared
      = solid_fraction(d, d_mean, width - d_mean, d_mean, top - d_mean);
    // Halves and their centres of mass; positions of reference.
    const double axis = 0.5 * width;
    right_half.assign(d.size(), false);
    double mass[2] = {0., 0.};
    for (auto &h : g0)
      h[0] = h[1] = 0.;
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      const int side = d.x[k] >= axis;
      right_half[k]  = side;
      mass[side] += d.mass[k];
      g0[side][0] += d.mass[k] * std::abs(d.x[k] - axis);
      g0[side][1] += d.mass[k] * d.y[k];
      d.x0[k]           = d.x[k];
      d.y0[k]           = d.y[k];
      d.displacement[k] = 0.;
    }
    for (int s = 0; s < 2; ++s)
      for (int c = 0; c < 2; ++c)
        g0[s][c] /= std::max(mass[s], 1e-300);
    for (std::size_t w = 0; w < sim.system().walls.size(); ++w)
      if (sim.system().walls[w].name == "left"
          || sim.system().walls[w].name == "right")
        sim.remove_wall(w);
    t_release               = sim.time();
    at_release              = sim.statistics();
    const Coordination held = coordination(sim); // walls still in place
    z_release               = held.z;
    zc_release              = held.z_cohesive;
    write_grains(sim, "grains_release.csv");
    log << "Column: released at t = " << sim.time() << " s (phi "
        << phi_prepared << ", H0 = " << top / d_mean << " d)\n";
  }

  void ColumnExperiment::finish(const Simulation &sim)
  {
    const Disks &d       = sim.system().disks;
    const double axis    = 0.5 * width;
    double       mass[2] = {0., 0.};
    for (auto &h : ginf)
      h[0] = h[1] = 0.;
    moved_5d = 0;
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      const int side = right_half[k];
      mass[side] += d.mass[k];
      ginf[side][0] += d.mass[k] * std::abs(d.x[k] - axis);
      ginf[side][1] += d.mass[k] * d.y[k];
      moved_5d += std::hypot(d.x[k] - d.x0[k], d.y[k] - d.y0[k]) > 5. * d_mean;
    }
    dx = dy = 0.;
    for (int s = 0; s < 2; ++s)
    {
      for (int c = 0; c < 2; ++c)
        ginf[s][c] /= std::max(mass[s], 1e-300);
      dx += 0.5 * std::abs(ginf[s][0] - g0[s][0]) / std::abs(g0[s][0]);
      dy += 0.5 * std::abs(ginf[s][1] - g0[s][1]) / g0[s][1];
    }
    // Solid fraction of the final deposit's core: the middle half of the
    // initial width, from one d above the floor to one d below the
    // deposit's top there.
    double top = 0.;
    for (std::size_t k = 0; k < d.size(); ++k)
      if (std::abs(d.x[k] - axis) < 0.25 * width)
        top = std::max(top, d.y[k] + d.radius[k]);
    phi_final = solid_fraction(
      d, axis - 0.25 * width, axis + 0.25 * width, d_mean, top - d_mean);
    t_rest = sim.time();
    at_end = sim.statistics();
    write_grains(sim, "grains_final.csv");
    log << "Column: " << (came_to_rest ? "at rest" : "stopped (maximum time)")
        << " at t = " << sim.time() << " s: dX = " << dx << ", dY = " << dy
        << (dy < prm.dy_threshold ? " (stable)" : " (slumped)") << "\n";
  }

  void ColumnExperiment::write_grains(const Simulation  &sim,
                                      const std::string &name) const
  {
    if (grains_directory.empty())
      return;
    const Disks  &d = sim.system().disks;
    std::ofstream f(grains_directory + "/" + name);
    f.precision(9);
    f << "# d_mean " << d_mean << ", axis " << 0.5 * width << ", t "
      << sim.time()
      << "\nx,y,radius,cumulative_displacement,displacement,half\n";
    for (std::size_t k = 0; k < d.size(); ++k)
      f << d.x[k] << ',' << d.y[k] << ',' << d.radius[k] << ','
        << d.displacement[k] << ','
        << std::hypot(d.x[k] - d.x0[k], d.y[k] - d.y0[k]) << ','
        << (k < right_half.size() ? int(right_half[k]) : 0) << '\n';
    if (!f)
      throw std::runtime_error("cannot write " + grains_directory + "/" + name);
  }

  void ColumnExperiment::restore_contact_law(Simulation &sim) const
  {
    auto &law                  = sim.parameters().law;
    law.bond                   = prm.bond;
    law.cohesion_start_time    = t_cohesion;
    law.cohesion_existing_only = prm.cohesion_existing_only;
    law.friction               = friction;
    law.wall_friction          = wall_friction;
    // A prepared column read from a file brings the walls of the run that
    // wrote it: the floor bonds are this run's.
    set_floor_bonds(sim.system(), grains.floor_bonds);
  }

  void ColumnExperiment::start_cohesion(Simulation &sim)
  {
    t_cohesion = sim.time();
    restore_contact_law(sim);
    current    = Phase::cohesion;
    step_start = sim.step_number();
  }

  void ColumnExperiment::resume_prepared(const std::vector<double> &s,
                                         Simulation                &sim)
  {
    set_state(s, sim);
    if (current != Phase::settling)
      throw std::runtime_error("the prepared column was saved in another "
                               "phase of the experiment");
    log << "Column: prepared column (t = " << sim.time() << " s, "
        << sim.system().disks.size() << " grains) read from file\n";
    start_cohesion(sim);
  }

  bool ColumnExperiment::after_step(Simulation &sim)
  {
    const double t       = sim.time();
    const double elapsed = t - phase_start;
    switch (current)
    {
      case Phase::preparation:
        if (sim.step_number() % 50 == 0
            && ((elapsed >= prm.min_preparation_time && at_rest(sim))
                || elapsed >= prm.max_preparation_time))
        {
          t_prepared = t;
          trim(sim);
          current     = Phase::settling;
          phase_start = t;
        }
        return false;
      case Phase::settling:
        if (elapsed >= prm.settle_time - 0.5 * sim.parameters().time_step)
        {
          if (prepared_callback)
            prepared_callback(sim);
          start_cohesion(sim);
        }
        return false;
      case Phase::cohesion:
        if (sim.step_number() - step_start >= prm.cohesion_steps)
        {
          release(sim);
          current     = Phase::slump;
          phase_start = t;
        }
        return false;
      case Phase::slump:
        if (sim.step_number() % 50 == 0
            && ((elapsed >= prm.min_slump_time
                 && at_rest(sim, prm.rest_ignored_fraction))
                || elapsed >= prm.max_slump_time))
        {
          came_to_rest = at_rest(sim, prm.rest_ignored_fraction);
          finish(sim);
          current = Phase::done;
          return true;
        }
        return false;
      case Phase::done:
        return true;
    }
    return true;
  }

  std::vector<double> ColumnExperiment::state() const
  {
    std::vector<double> s = {double(int(current)),
                             phase_start,
                             double(step_start),
                             phi_prepared,
                             height,
                             t_prepared,
                             t_release,
                             t_cohesion,
                             g0[0][0],
                             g0[0][1],
                             g0[1][0],
                             g0[1][1],
                             double(right_half.size())};
    for (const bool r : right_half)
      s.push_back(r ? 1. : 0.);
    for (const double v : {double(at_release.steps),
                           double(at_release.sweeps),
                           double(at_release.updates),
                           double(at_release.unconverged_steps),
                           at_release.detection_time,
                           at_release.solve_time,
                           at_release.update_time,
                           z_release,
                           zc_release})
      s.push_back(v);
    return s;
  }

  void ColumnExperiment::set_state(const std::vector<double> &s,
                                   Simulation                &sim)
  {
    if (s.size() < 13 || s.size() != 13 + std::size_t(s[12]) + 9)
      throw std::runtime_error("the restart file holds no column experiment "
                               "state (written by another case?)");
    current      = Phase(int(s[0]));
    phase_start  = s[1];
    step_start   = std::uint64_t(s[2]);
    phi_prepared = s[3];
    height       = s[4];
    t_prepared   = s[5];
    t_release    = s[6];
    t_cohesion   = s[7];
    g0[0][0]     = s[8];
    g0[0][1]     = s[9];
    g0[1][0]     = s[10];
    g0[1][1]     = s[11];
    right_half.assign(std::size_t(s[12]), false);
    for (std::size_t k = 0; k < right_half.size(); ++k)
      right_half[k] = s[13 + k] != 0.;
    const double *r              = s.data() + 13 + right_half.size();
    at_release.steps             = std::uint64_t(r[0]);
    at_release.sweeps            = std::uint64_t(r[1]);
    at_release.updates           = std::uint64_t(r[2]);
    at_release.unconverged_steps = std::uint64_t(r[3]);
    at_release.detection_time    = r[4];
    at_release.solve_time        = r[5];
    at_release.update_time       = r[6];
    z_release                    = r[7];
    zc_release                   = r[8];
    if (current == Phase::cohesion || current == Phase::slump
        || current == Phase::done)
      restore_contact_law(sim);
  }

  void ColumnExperiment::fill_summary(const Simulation &sim, Summary &s) const
  {
    const bool done = current == Phase::done;
    s.set("stable", done && dy < prm.dy_threshold);
    s.set("finished", done);
    s.set("came_to_rest", came_to_rest);
    s.set("n_grains", static_cast<unsigned long>(sim.system().disks.size()));
    s.set("bond", prm.bond);
    s.set("H0_over_d", height / d_mean);
    s.set("H0_over_d_target", prm.height_over_d);
    s.set("R0_over_d", prm.half_width_over_d);
    s.set("phi_prepared", phi_prepared);
    s.set("Z_release", z_release);
    s.set("Zc_release", zc_release);
    s.set("preparation_friction",
          std::string(prm.frictionless_preparation ? "frictionless"
                                                   : "frictional"));
    s.set("floor", std::string(grains.rough_floor ? "glued grains" : "flat"));
    s.set("floor_bonds", grains.floor_bonds);
    s.set("phi", phi_final);
    s.set("dX", done ? std::optional<double>(dx) : std::optional<double>());
    s.set("dY", done ? std::optional<double>(dy) : std::optional<double>());
    s.set("n_moved_over_5d", static_cast<unsigned long>(moved_5d));
    s.set("t_prepared", t_prepared);
    s.set("t_release", t_release);
    s.set("t_rest", t_rest);
    // The slump alone (release to rest): steps, sweeps per step, steps at
    // the sweep cap, and the time of detection + solve + update.
    if (done && at_end.steps >= at_release.steps)
    {
      const auto n = at_end.steps - at_release.steps;
      s.set("slump_steps", static_cast<unsigned long>(n));
      s.set("slump_mean_sweeps",
            n ? double(at_end.sweeps - at_release.sweeps) / double(n) : 0.);
      s.set("slump_unconverged_steps",
            static_cast<unsigned long>(at_end.unconverged_steps
                                       - at_release.unconverged_steps));
      const double t = (at_end.detection_time - at_release.detection_time)
                       + (at_end.solve_time - at_release.solve_time)
                       + (at_end.update_time - at_release.update_time);
      s.set("slump_compute_time_s", t);
      const double ts = at_end.solve_time - at_release.solve_time;
      s.set("slump_contact_updates_per_s",
            ts > 0. ? double(at_end.updates - at_release.updates) / ts : 0.);
    }
    for (int h = 0; h < 2; ++h)
    {
      const std::string n = h ? "G2_" : "G1_";
      s.set(n + "x0", g0[h][0]);
      s.set(n + "y0", g0[h][1]);
      s.set(n + "x_inf", ginf[h][0]);
      s.set(n + "y_inf", ginf[h][1]);
    }
  }

  std::vector<std::pair<std::string, double>>
  preparation_key(const ColumnParameters     &c,
                  const RainBoxParameters    &r,
                  const SimulationParameters &p)
  {
    const auto &l = p.law;
    // The cohesion range is not in the key: it acts only once cohesion is
    // on (a cohesionless step is the same for any range, since no pair
    // beyond the alert distance enters the problem either way).
    return {{"format of the prepared column", 3.},
            {"Column/Height", c.height_over_d},
            {"Column/Half width", c.half_width_over_d},
            {"Solver/Seed", double(p.seed)},
            {"Rain box/Minimum diameter", r.min_diameter},
            {"Rain box/Maximum diameter", r.max_diameter},
            {"Rain box/Density", r.density},
            {"Rain box/Drop height", r.drop_height},
            {"Rain box/Initial speed", r.initial_speed},
            {"number of grains rained", double(r.n_disks)},
            {"Contact law/Normal law", double(int(l.normal_law))},
            {"Contact law/Restitution", l.restitution},
            {"Contact law/Friction", l.friction},
            {"Contact law/Wall friction", l.wall_friction},
            {"Column/Preparation friction",
             c.frictionless_preparation ? 1. : 0.},
            {"Rain box/Floor", r.rough_floor ? 1. : 0.},
            {"Time/Time step", p.time_step},
            {"Time/Theta", p.theta},
            {"Time/Gravity", p.gravity},
            {"Detection/Alert distance", p.alert_distance},
            {"Detection/Rough distance", p.rough_distance},
            {"Detection/Rough list interval", double(p.rough_interval)},
            {"Solver/Tolerance", p.solver.tolerance},
            {"Solver/Maximum sweeps", double(p.solver.max_sweeps)},
            {"Solver/First check", double(p.solver.first_check)},
            {"Solver/Check interval", double(p.solver.check_interval)},
            {"Solver/Relaxation", p.solver.relaxation},
            {"Solver/Partition", double(int(p.solver.partition))},
            {"Solver/Strips", double(p.solver.strips)},
            {"Column/Rest criterion", c.rest_criterion},
            {"Column/Minimum preparation time", c.min_preparation_time},
            {"Column/Maximum preparation time", c.max_preparation_time},
            {"Column/Settle time", c.settle_time}};
  }
} // namespace slump::dem
