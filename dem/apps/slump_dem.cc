// slump-dem: contact dynamics (Moreau-Jean, NSGS) of 2-D rigid disks, driven
// by a .prm file. Case 'rain box': disks rain into a box and settle.

#include <slump/common/application.h>
#include <slump/common/summary_json.h>

#include <slump/dem/column_experiment.h>
#include <slump/dem/measures.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/run_parameters.h>
#include <slump/dem/runner.h>
#include <slump/dem/simulation.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

namespace
{
  // "Section/Entry = value: ..." -> "FILE:LINE: Section/Entry = value: ..."
  // with the line of the file that sets the entry (FILE: alone when the
  // value is a default).
  std::string locate_entry(const std::string &file, const std::string &message)
  {
    const auto        eq    = message.find(" = ");
    const auto        slash = message.rfind('/', eq);
    const std::size_t begin = slash == std::string::npos ? 0 : slash + 1;
    const std::string entry
      = eq == std::string::npos ? "" : message.substr(begin, eq - begin);
    std::ifstream in(file);
    std::string   line;
    for (unsigned n = 1; !entry.empty() && std::getline(in, line); ++n)
    {
      line           = line.substr(0, line.find('#'));
      const auto set = line.find("set ");
      const auto at  = line.find(entry);
      if (set != std::string::npos && at != std::string::npos && at > set
          && line.find('=', at) != std::string::npos)
        return file + ":" + std::to_string(n) + ": " + message;
    }
    return file + ": " + message;
  }

  void print_help()
  {
    std::cout
      << "Usage: slump-dem [options] FILE.prm\n\n"
         "Non-smooth contact dynamics (Moreau-Jean theta-method, NSGS) of\n"
         "frictional, cohesive, polydisperse 2-D disks and walls.\n"
         "Writes to the output directory of the .prm: steps.csv (per-step\n"
         "figures), particles.pvd and contacts.pvd (VTU for ParaView),\n"
         "checkpoint.bin and summary.json.\n\n"
         "Options:\n"
         "  --print-parameters [prm|short|json|xml|latex|markdown]\n"
         "                    print every parameter with its default and\n"
         "                    documentation\n"
         "  --help            this text\n"
         "Exit codes: 0 success, 2 bad input, 3 failure, 4 interrupted.\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  return slump::run_program(
    "slump-dem",
    [&]()
    {
      using namespace slump::dem;
      const auto cl = slump::CommandLine::parse(argc, argv, {});
      if (cl.help)
      {
        print_help();
        return 0;
      }
      dealii::ParameterHandler prm;
      RunParameters::declare_parameters(prm);
      ColumnParameters::declare_parameters(prm);
      if (!cl.print_format.empty())
      {
        slump::print_parameters(prm, cl.print_format, std::cout);
        return 0;
      }
      if (cl.parameter_file.empty())
        throw slump::BadInput("no parameter file given (see --help)");
      slump::parse_parameter_file(prm, cl.parameter_file);
      RunParameters p;
      try
      {
        p.parse_parameters(prm);
      }
      catch (const std::invalid_argument &e)
      {
        throw slump::BadInput(locate_entry(cl.parameter_file, e.what()));
      }

      // The rain box; its own stream of random numbers (the simulation's
      // generator draws the colour orders).
      Rng placement(p.simulation.seed ^ 0x5eed5eed5eed5eedULL);
      if (p.case_name == "column")
      {
        ColumnParameters column;
        try
        {
          column.parse_parameters(prm);
        }
        catch (const std::invalid_argument &e)
        {
          throw slump::BadInput(locate_entry(cl.parameter_file, e.what()));
        }
        ColumnExperiment experiment(column, p.rain_box, std::cout);
        auto             parameters = p.simulation;
        parameters.law = experiment.preparation_law(p.simulation.law);
        Simulation sim(make_rain_box(experiment.preparation(), placement),
                       parameters);
        Runner     runner(p, std::cout);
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
        // A prepared column shared by the runs of a Bond sweep.
        std::unique_ptr<PreparationStore> store;
        if (!column.preparation_file.empty()
            && p.checkpoint.restart_file.empty())
        {
          store = std::make_unique<PreparationStore>(
            column.preparation_file,
            preparation_key(column, experiment.preparation(), parameters),
            column,
            p.simulation.seed);
          try
          {
            if (store->acquire(std::cout))
            {
              experiment.resume_prepared(store->load(sim), sim);
              store.reset();
            }
            else
              experiment.prepared_callback = [&](const Simulation &s)
              {
                store->save(s, experiment.state());
                std::cout << "Column: prepared column written to "
                          << store->file() << "\n";
              };
          }
          catch (const std::runtime_error &e)
          {
            throw slump::BadInput(e.what());
          }
        }
        runner.save_case_state      = [&]() { return experiment.state(); };
        experiment.grains_directory = p.output.directory;
        std::cout << "slump-dem: column H0 = " << column.height_over_d
                  << " d, R0 = " << column.half_width_over_d << " d, Bond "
                  << column.bond << ", " << sim.system().disks.size()
                  << (experiment.phase() == ColumnExperiment::Phase::preparation
                        ? " grains rained\n"
                        : " grains (read from a file)\n");
        const bool finished
          = runner.run(sim,
                       [&](Simulation &s) { return experiment.after_step(s); });
        if (!finished)
        {
          std::cerr << "slump-dem: error: interrupted at t = " << sim.time()
                    << " s" << std::endl;
          return int(slump::exit_interrupted);
        }
        slump::Summary s;
        runner.fill_summary(sim, s);
        experiment.fill_summary(sim, s);
        s.write(p.output.directory + "/summary.json");
        if (column.write_png)
        {
          const std::string script  = column.plot_script.empty()
                                        ? std::string(SLUMP_DEM_PLOT_SCRIPT)
                                        : column.plot_script;
          const std::string command = column.python + " " + script + " "
                                      + p.output.directory + " > /dev/null";
          if (std::system(command.c_str()) != 0)
            std::cerr << "slump-dem: warning: the plot script failed ("
                      << command << ")" << std::endl;
        }
        return 0;
      }
      Simulation sim(make_rain_box(p.rain_box, placement), p.simulation);
      Runner     runner(p, std::cout);
      runner.restart(sim);
      std::cout << "slump-dem: " << sim.system().disks.size()
                << " disks, h = " << p.simulation.time_step << " s, end time "
                << p.end_time << " s, output in " << p.output.directory << "\n";
      const bool finished = runner.run(sim);
      if (!finished)
      {
        std::cerr << "slump-dem: error: interrupted at t = " << sim.time()
                  << " s; restart from " << runner.checkpoint_path()
                  << std::endl;
        return int(slump::exit_interrupted);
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
      s.write(p.output.directory + "/summary.json");
      std::cout << "Final: kinetic energy " << energy << " J/m, height "
                << top / mean_d << " d, phi " << phi << "\n";
      return 0;
    });
}
