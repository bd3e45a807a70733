#include <slump/common/checkpoint_record.h>
#include <slump/common/errors.h>
#include <slump/common/run_io.h>
#include <slump/common/signal_guard.h>

#include <slump/dem/measures.h>
#include <slump/dem/runner.h>
#include <slump/dem/vtu_output.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace slump::dem
{
  Runner::Runner(const RunParameters       &p,
                 const slump::Fingerprint  &fingerprint,
                 const slump::ResumePolicy &resume_policy,
                 std::ostream              &out)
      : prm(p)
      , input(fingerprint)
      , policy(resume_policy)
      , log(out)
  {
  }

  std::string Runner::checkpoint_path() const
  {
    return prm.output.directory + "/" + prm.checkpoint.file_name;
  }

  namespace
  {
    // The output directory as a checkpoint records it.
    std::string canonical_directory(const std::string &directory)
    {
      std::error_code error;
      const auto path = std::filesystem::weakly_canonical(directory, error);
      return error ? directory : path.string();
    }
  } // namespace

  void Runner::restart(Simulation &sim)
  {
    const std::string &file = prm.checkpoint.restart_file;
    if (file.empty())
      return;
    try
    {
      const auto record
        = slump::CheckpointRecord::read(file,
                                        Simulation::checkpoint_magic,
                                        Simulation::checkpoint_version);
      policy.check(record.fingerprint,
                   input,
                   "'" + file + "' was written",
                   "Restart from a checkpoint of this input, or list the "
                   "entries that may change in Checkpoint/Allow changed "
                   "entries.");
      sim.read_checkpoint(record, file);
      next_vtu           = record.real("next VTU time");
      next_checkpoint    = record.real("next checkpoint time");
      previous_wall_time = record.real("wall time");
      vtu_times          = record.reals("VTU times");
      case_state         = record.reals("case state");
      // The series (steps.csv, the VTU files) go on where the checkpoint
      // was written; a restart elsewhere starts them anew.
      same_directory = record.bytes("output directory")
                       == canonical_directory(prm.output.directory);
      if (!same_directory)
        vtu_times.clear();
    }
    catch (const slump::BadInput &e)
    {
      throw BadInput(std::string("Checkpoint/Restart file: ") + e.what());
    }
    restarted = true;
    log << "Restarted from " << file << " at t = " << sim.time() << " s, step "
        << sim.step_number() << "\n";
  }

  void Runner::save(const Simulation &sim, const double wall) const
  {
    slump::CheckpointRecord record(Simulation::checkpoint_magic,
                                   Simulation::checkpoint_version);
    record.fingerprint = input;
    sim.write_checkpoint(record);
    record.set("next VTU time", next_vtu);
    record.set("next checkpoint time", next_checkpoint);
    record.set("wall time", previous_wall_time + wall);
    record.set("VTU times", vtu_times);
    record.set_bytes("output directory",
                     canonical_directory(prm.output.directory));
    record.set("case state",
               save_case_state ? save_case_state() : std::vector<double>());
    record.write(checkpoint_path());
  }

  bool Runner::run(Simulation                              &sim,
                   const std::function<bool(Simulation &)> &stop)
  {
    const auto        start = std::chrono::steady_clock::now();
    const double      h     = sim.parameters().time_step;
    const std::string steps = prm.output.directory + "/steps.csv";
    // A restart continues the series from its checkpoint: the rows an
    // interrupted run wrote after it go.
    if (same_directory)
      truncate_csv(steps, "step", double(sim.step_number()));
    CsvWriter csv(steps,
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
                  same_directory);
    VtuOutput vtu(prm.output.directory);
    vtu.continue_series(vtu_times);
    ProgressReporter progress(prm.end_time, prm.output.progress_interval, &log);
    const slump::SignalGuard signals;
    log << nsgs_description(sim.parameters().solver) << "\n";

    // The VTU times and the clock go into every checkpoint.
    auto checkpoint = [&]()
    {
      vtu_times = vtu.times();
      save(sim, wall_time);
    };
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
        checkpoint();
      }
      std::ostringstream extra;
      extra << "contacts " << dg.contacts << ", sweeps " << dg.sweeps;
      progress.update(sim.time(), sim.step_number(), h, false, extra.str());
      if (signals.received() != 0)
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
    checkpoint();
    const auto &st = sim.statistics();
    log << std::setprecision(4) << "\nTiming (this process, " << wall_time
        << " s wall): detection " << st.detection_time << " s, solve "
        << st.solve_time << " s, update " << st.update_time << " s over "
        << st.steps << " steps (whole run); " << std::setprecision(3)
        << (st.steps ? double(st.sweeps) / st.steps : 0.) << " sweeps/step, "
        << (st.solve_time > 0. ? st.updates / st.solve_time : 0.)
        << " contact updates/s\n";
    if (sim.parameters().solver.threads > 1)
      log << thread_report(sim.thread_statistics()) << "\n";
    if (interrupted)
      log << "Interrupted by signal " << signals.received()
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
    s.set("nsgs_kernel",
          kernel_name(resolve_kernel(sim.parameters().solver.kernel)));
    s.set("nsgs_threads",
          static_cast<unsigned long>(sim.parameters().solver.threads));
    s.set("nsgs_strips",
          static_cast<unsigned long>(sim.parameters().solver.strips));
    if (sim.parameters().solver.threads > 1)
    {
      const ThreadStatistics t = sim.thread_statistics();
      s.set("nsgs_thread_shared_sweeps",
            static_cast<unsigned long>(t.shared_sweeps));
      s.set("nsgs_thread_second_share",
            t.shared_tasks ? double(t.worker_tasks) / t.shared_tasks : 0.);
      s.set("nsgs_thread_wait_per_sweep_s",
            t.timed_sweeps ? t.wait_time / t.timed_sweeps : 0.);
      s.set("nsgs_thread_pauses", static_cast<unsigned long>(t.backoffs));
    }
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
