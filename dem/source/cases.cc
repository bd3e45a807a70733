#include <slump/common/errors.h>

#include <slump/dem/cases.h>
#include <slump/dem/column_experiment.h>
#include <slump/dem/measures.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/runner.h>
#include <slump/dem/simulation.h>

#include <algorithm>
#include <iostream>

namespace slump::dem
{
  void declare_parameters(dealii::ParameterHandler &prm)
  {
    RunParameters::declare_parameters(prm);
    ColumnParameters::declare_parameters(prm);
    prm.enter_subsection("Checkpoint");
    slump::ResumePolicy::declare_parameters(prm);
    prm.leave_subsection();
  }

  slump::Fingerprint fingerprint(const dealii::ParameterHandler &prm)
  {
    return slump::Fingerprint::of(prm,
                                  {"Output/",
                                   "Checkpoint/",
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
