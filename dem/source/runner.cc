#include <slump/common/application.h>
#include <slump/common/run_io.h>

#include <slump/dem/measures.h>
#include <slump/dem/runner.h>
#include <slump/dem/vtu_output.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iomanip>
#include <sstream>

namespace slump::dem
{
  namespace
  {
    std::atomic<int> received_signal{0};
    extern "C" void  on_signal(int s)
    {
      received_signal = s;
    }
  } // namespace

  Runner::Runner(const RunParameters &p, std::ostream &out)
      : prm(p)
      , log(out)
  {
    prepare_output_directory(prm.output.directory);
  }

  std::string Runner::checkpoint_path() const
  {
    return prm.output.directory + "/" + prm.checkpoint.file_name;
  }

  void Runner::restart(Simulation &sim)
  {
    if (prm.checkpoint.restart_file.empty())
      return;
    std::vector<double> extra;
    try
    {
      extra = sim.read_checkpoint(prm.checkpoint.restart_file);
    }
    catch (const std::runtime_error &e)
    {
      throw BadInput(std::string("Checkpoint/Restart file: ") + e.what());
    }
    // extra: next VTU time, next checkpoint time, wall time so far, the
    // number of VTU times and the times, then the case's own state.
    if (extra.size() < 4 || extra.size() < 4 + std::size_t(extra[3]))
      throw BadInput("Checkpoint/Restart file: '" + prm.checkpoint.restart_file
                     + "' lacks the run counters of slump-dem");
    next_vtu           = extra[0];
    next_checkpoint    = extra[1];
    previous_wall_time = extra[2];
    const auto n_vtu   = std::size_t(extra[3]);
    vtu_times.assign(extra.begin() + 4, extra.begin() + 4 + n_vtu);
    case_state.assign(extra.begin() + 4 + n_vtu, extra.end());
    restarted = true;
    log << "Restarted from " << prm.checkpoint.restart_file
        << " at t = " << sim.time() << " s, step " << sim.step_number() << "\n";
  }

  bool Runner::run(Simulation                              &sim,
                   const std::function<bool(Simulation &)> &stop)
  {
    const auto   start = std::chrono::steady_clock::now();
    const double h     = sim.parameters().time_step;
    CsvWriter    csv(prm.output.directory + "/steps.csv",
                  {"step",
                      "time",
                      "kinetic_energy",
                      "contacts",
                      "compressive",
                      "tensile",
                      "sliding",
                      "cohesive",
                      "sweeps",
                      "residual",
                      "converged"},
                  restarted);
    VtuOutput    vtu(prm.output.directory);
    vtu.set_times(vtu_times);
    ProgressReporter progress(prm.end_time, prm.output.progress_interval, &log);

    auto save = [&]()
    {
      std::vector<double> extra = {next_vtu,
                                   next_checkpoint,
                                   previous_wall_time + wall_time,
                                   double(vtu.times().size())};
      extra.insert(extra.end(), vtu.times().begin(), vtu.times().end());
      if (save_case_state)
      {
        const std::vector<double> own = save_case_state();
        extra.insert(extra.end(), own.begin(), own.end());
      }
      sim.write_checkpoint(checkpoint_path(), extra);
    };
    received_signal = 0;
    auto old_int    = std::signal(SIGINT, on_signal);
    auto old_term   = std::signal(SIGTERM, on_signal);
    struct Restore
    {
      decltype(old_int) i, t;
      ~Restore()
      {
        std::signal(SIGINT, i);
        std::signal(SIGTERM, t);
      }
    } restore{old_int, old_term};

    if (prm.output.vtu_interval > 0. && vtu.times().empty())
    {
      vtu.write(sim);
      next_vtu = sim.time() + prm.output.vtu_interval;
    }
    if (!restarted)
      next_checkpoint = prm.checkpoint.interval;
    bool interrupted = false;
    while (sim.time() < prm.end_time - 0.5 * h)
    {
      sim.step();
      wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now()
                                                - start)
                    .count();
      const auto &dg = sim.last_step();
      if (sim.step_number() % prm.output.csv_interval == 0)
        csv.write_row({double(dg.step),
                       dg.time,
                       sim.system().disks.kinetic_energy(),
                       double(dg.contacts),
                       double(dg.compressive),
                       double(dg.tensile),
                       double(dg.sliding),
                       double(dg.cohesive),
                       double(dg.sweeps),
                       dg.residual,
                       double(dg.converged)});
      if (prm.output.vtu_interval > 0. && sim.time() >= next_vtu - 0.5 * h)
      {
        vtu.write(sim);
        next_vtu += prm.output.vtu_interval;
      }
      if (prm.checkpoint.interval > 0.
          && sim.time() >= next_checkpoint - 0.5 * h)
      {
        next_checkpoint += prm.checkpoint.interval;
        // The final state, unless it was just written.
        if (prm.output.vtu_interval > 0.
            && (vtu.times().empty() || vtu.times().back() != sim.time()))
          vtu.write(sim);
        save();
      }
      std::ostringstream extra;
      extra << "contacts " << dg.contacts << ", sweeps " << dg.sweeps;
      progress.update(sim.time(), sim.step_number(), h, false, extra.str());
      if (received_signal != 0)
      {
        interrupted = true;
        break;
      }
      if (stop && stop(sim))
        break;
    }
    // The final state, unless it was just written (a case that stops
    // between two VTU times, like a column at rest, ends with its last
    // state in the PVD).
    if (prm.output.vtu_interval > 0.
        && (vtu.times().empty() || vtu.times().back() != sim.time()))
      vtu.write(sim);
    save();
    const auto &st = sim.statistics();
    log << std::setprecision(4) << "\nTiming (this process, " << wall_time
        << " s wall): detection " << st.detection_time << " s, solve "
        << st.solve_time << " s, update " << st.update_time << " s over "
        << st.steps << " steps (whole run); " << std::setprecision(3)
        << (st.steps ? double(st.sweeps) / st.steps : 0.) << " sweeps/step, "
        << (st.solve_time > 0. ? st.updates / st.solve_time : 0.)
        << " contact updates/s\n";
    if (interrupted)
      log << "Interrupted by signal " << received_signal
          << ": checkpoint written to " << checkpoint_path() << "\n";
    return !interrupted;
  }

  void Runner::fill_summary(const Simulation &sim, Summary &s) const
  {
    const auto &st = sim.statistics();
    s.set("case", prm.case_name);
    s.set("t_end", sim.time());
    s.set("wall_time_s", previous_wall_time + wall_time);
    s.set("n_steps", static_cast<unsigned long>(sim.step_number()));
    s.set("n_grains", static_cast<unsigned long>(sim.system().disks.size()));
    s.set("bond", sim.parameters().law.bond);
    s.set("mean_nsgs_sweeps",
          st.steps ? double(st.sweeps) / double(st.steps) : 0.);
    s.set("contact_updates_per_s",
          st.solve_time > 0. ? double(st.updates) / st.solve_time : 0.);
    s.set("unconverged_steps",
          static_cast<unsigned long>(st.unconverged_steps));
    s.set("detection_time_s", st.detection_time);
    s.set("solve_time_s", st.solve_time);
    s.set("update_time_s", st.update_time);
    const Coordination z = coordination(sim);
    s.set("Z", z.z);
    s.set("Zc", z.z_cohesive);
    summarise_cohesion(sim, s);
  }
} // namespace slump::dem
