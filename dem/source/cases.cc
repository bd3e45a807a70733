#include <slump/common/errors.h>

#include <slump/dem/cases.h>
#include <slump/dem/column_experiment.h>
#include <slump/dem/measures.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/runner.h>
#include <slump/dem/simulation.h>

#include <algorithm>
#include <iostream>
#include <sstream>

namespace slump::dem
{
  namespace
  {
    // Peak resident memory per grain of a run (see check_case()).
    constexpr double bytes_per_grain = 1500.;
  } // namespace

  void declare_parameters(dealii::ParameterHandler &prm)
  {
    RunParameters::declare_parameters(prm);
    ColumnParameters::declare_parameters(prm);
    prm.enter_subsection("Checkpoint");
    slump::ResumePolicy::declare_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Output");
    slump::RunContext::declare_overwrite(prm);
    prm.leave_subsection();
    slump::ResourceLimits::declare_parameters(prm);
  }

  slump::ResourceEstimate check_case(dealii::ParameterHandler &prm,
                                     const RunParameters      &p)
  {
    double      grains = p.rain_box.n_disks;
    std::string driven_by
      = "Rain box/Number of disks = " + std::to_string(p.rain_box.n_disks);
    if (p.case_name == "column")
    {
      ColumnParameters column;
      try
      {
        column.parse_parameters(prm);
      }
      catch (const std::invalid_argument &e)
      {
        throw slump::BadInput(e.what());
      }
      grains = ColumnExperiment::grains_to_rain(column, p.rain_box);
      std::ostringstream d;
      d << "Column/Height = " << column.height_over_d
        << ", Column/Half width = " << column.half_width_over_d;
      driven_by = d.str();
    }
    // Per grain rained: the disks' arrays, the cell lists of the
    // detection, its contacts with their packed blocks, warm-start
    // impulses and partition, and the growth of std::vector. Measured peak
    // resident memory of columns of 920 and 9,200 grains rained (H0 = 20 d
    // and 200 d, R0 = 10 d): 156 and 166 MB, i.e. about 1.1 kB a grain on
    // top of the program's 155 MB (its libraries); 1.5 kB is taken.
    slump::ResourceEstimate e;
    e.counts    = {{"grains", grains}};
    e.bytes     = grains * bytes_per_grain + 160e6;
    e.driven_by = driven_by;
    return e;
  }

  slump::Fingerprint fingerprint(const dealii::ParameterHandler &prm)
  {
    return slump::Fingerprint::of(prm,
                                  {"Output/",
                                   "Checkpoint/",
                                   "Resources/",
                                   "Solver/Threads",
                                   "Solver/Kernel",
                                   "Column/Preparation file",
                                   "Column/PNG",
                                   "Column/Plot script",
                                   "Column/Python"});
  }

  int run_case(dealii::ParameterHandler &prm,
               const RunParameters      &p,
               const slump::RunContext  &context,
               std::ostream             &log)
  {
    slump::ResumePolicy policy;
    prm.enter_subsection("Checkpoint");
    policy.parse_parameters(prm);
    prm.leave_subsection();
    if (p.case_name == "column")
      return run_column(prm, p, policy, context, log);
    return run_rain_box(p, policy, context, log);
  }

  int run_rain_box(const RunParameters       &p,
                   const slump::ResumePolicy &policy,
                   const slump::RunContext   &context,
                   std::ostream              &log)
  {
    // The placement has its own stream of random numbers (the simulation's
    // generator draws the colour orders).
    Rng        placement(p.simulation.seed ^ 0x5eed5eed5eed5eedULL);
    Simulation sim(make_rain_box(p.rain_box, placement), p.simulation);
    Runner     runner(p, fingerprint(context.parameters()), policy, log);
    runner.restart(sim);
    log << "slump-dem: " << sim.system().disks.size()
        << " disks, h = " << p.simulation.time_step << " s, end time "
        << p.end_time << " s, output in " << p.output.directory << "\n";
    if (!runner.run(sim))
    {
      std::cerr << "slump-dem: error: interrupted at t = " << sim.time()
                << " s; restart from " << runner.checkpoint_path() << std::endl;
      return slump::exit_interrupted;
    }

    // Figures of the packing: its height is the top of the highest disk,
    // the solid fraction is measured in the core (one d_max away from the
    // walls and the floor, two d_max below the top).
    const auto  &d      = sim.system().disks;
    const double mean_d = 2. * d.mean_radius();
    double       top    = 0.;
    for (std::size_t k = 0; k < d.size(); ++k)
      top = std::max(top, d.y[k] + d.radius[k]);
    const double dm = p.rain_box.max_diameter;
    const double phi
      = solid_fraction(d, dm, p.rain_box.width - dm, dm, top - 2. * dm);
    const double   energy = d.kinetic_energy();
    slump::Summary s;
    runner.fill_summary(sim, s);
    s.set("stable", energy < p.output.rest_energy * d.size());
    s.set("kinetic_energy_final", energy);
    s.set("H0_over_d", top / mean_d);
    s.set("R0_over_d", p.rain_box.width / mean_d);
    s.set("phi", phi);
    s.set("dX", std::optional<double>());
    s.set("dY", std::optional<double>());
    context.write_summary(s);
    log << "Final: kinetic energy " << energy << " J/m, height " << top / mean_d
        << " d, phi " << phi << "\n";
    return 0;
  }
} // namespace slump::dem
