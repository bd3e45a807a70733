// The discrete column experiment as a run of slump-dem: the prepared column
// shared by a Bond sweep, the restart, the run, the summary and the PNG.

#include <slump/common/errors.h>
#include <slump/common/external_script.h>

#include <slump/dem/cases.h>
#include <slump/dem/column_experiment.h>
#include <slump/dem/preparation_store.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/runner.h>
#include <slump/dem/simulation.h>

#include <iostream>
#include <memory>

namespace slump::dem
{
  namespace
  {
    // Reuse the prepared column of a Bond sweep, or prepare it and save it
    // for the others. Returns the store while this run prepares it.
    std::unique_ptr<PreparationStore>
    use_preparation(const ColumnParameters     &column,
                    const RunParameters        &p,
                    const SimulationParameters &parameters,
                    ColumnExperiment           &experiment,
                    Simulation                 &sim,
                    std::ostream               &log)
    {
      auto store = std::make_unique<PreparationStore>(
        column.preparation_file,
        preparation_key(column, experiment.preparation(), parameters),
        column,
        p.simulation.seed);
      if (store->acquire(log))
      {
        experiment.resume_prepared(store->load(sim), sim);
        return nullptr;
      }
      PreparationStore *s = store.get();
      experiment.prepared_callback
        = [s, &experiment, &log](const Simulation &prepared)
      {
        s->save(prepared, experiment.state());
        log << "Column: prepared column written to " << s->file() << "\n";
      };
      return store;
    }
  } // namespace

  int run_column(dealii::ParameterHandler  &prm,
                 const RunParameters       &p,
                 const slump::ResumePolicy &policy,
                 const slump::RunContext   &context,
                 std::ostream              &log)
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
    Rng              placement(p.simulation.seed ^ 0x5eed5eed5eed5eedULL);
    ColumnExperiment experiment(column, p.rain_box, log);
    auto             parameters = p.simulation;
    parameters.law              = experiment.preparation_law(p.simulation.law);
    Simulation sim(make_rain_box(experiment.preparation(), placement),
                   parameters);
    Runner     runner(p, fingerprint(context.parameters()), policy, log);
    runner.restart(sim);
    if (!p.checkpoint.restart_file.empty())
    {
      try
      {
        experiment.set_state(runner.case_state, sim);
      }
      catch (const std::runtime_error &e)
      {
        throw slump::BadInput("Checkpoint/Restart file: "
                              + std::string(e.what()));
      }
    }
    std::unique_ptr<PreparationStore> store;
    if (!column.preparation_file.empty() && p.checkpoint.restart_file.empty())
      store = use_preparation(column, p, parameters, experiment, sim, log);
    runner.save_case_state      = [&]() { return experiment.state(); };
    experiment.grains_directory = p.output.directory;
    log << "slump-dem: column H0 = " << column.height_over_d
        << " d, R0 = " << column.half_width_over_d << " d, Bond " << column.bond
        << ", " << sim.system().disks.size()
        << (experiment.phase() == ColumnExperiment::Phase::preparation
              ? " grains rained\n"
              : " grains (read from a file)\n");
    if (!runner.run(sim,
                    [&](Simulation &s) { return experiment.after_step(s); }))
    {
      std::cerr << "slump-dem: error: interrupted at t = " << sim.time() << " s"
                << std::endl;
      return slump::exit_interrupted;
    }
    slump::Summary s;
    runner.fill_summary(sim, s);
    experiment.fill_summary(sim, s);
    context.write_summary(s);
    if (column.write_png)
      slump::run_plot_script("slump-dem",
                             column.python,
                             column.plot_script.empty() ? "plot_dem_column.py"
                                                        : column.plot_script,
                             p.output.directory);
    return 0;
  }
} // namespace slump::dem
