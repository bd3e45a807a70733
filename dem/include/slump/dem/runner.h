#pragma once

// The run loop shared by slump-dem's cases: steps a Simulation to the end
// time while writing steps.csv (per-step figures), the VTU/PVD output at its
// interval, checkpoints at their interval, at the end and on SIGINT/SIGTERM
// (exit code 4), progress lines, a timing summary, and the figures common to
// all cases for summary.json.
//
// A checkpoint is a slump::CheckpointRecord (magic SLUMPDEM): the
// simulation's state, the run's counters and the case's state as named
// fields, and the fingerprint of the input. A restart ("Checkpoint/Restart
// file") from a checkpoint of other parameters is refused naming the
// entries (exit code 2) unless "Checkpoint/Allow changed entries" lists
// them. A restart in the directory of its checkpoint continues its series:
// steps.csv cut back to the restart point, the PVD indexes with the VTU
// files written up to it; a restart into another directory starts them
// anew there, so that they list only what this directory holds.

#include <slump/common/fingerprint.h>
#include <slump/common/summary_json.h>

#include <slump/dem/run_parameters.h>
#include <slump/dem/simulation.h>

#include <functional>
#include <ostream>

namespace slump::dem
{
  class Runner
  {
  public:
    /// @p fingerprint: the input of this run (kept in its checkpoints and
    /// compared with the restart file's); @p policy: the changes a restart
    /// may bring.
    Runner(const RunParameters       &parameters,
           const slump::Fingerprint  &fingerprint,
           const slump::ResumePolicy &policy,
           std::ostream              &log);

    /// Restart from the checkpoint named in the parameters, if any.
    void restart(Simulation &simulation);

    /// Run to the end time (or until `stop` returns true after a step).
    /// Returns false when interrupted by a signal (a checkpoint was written).
    bool run(Simulation                              &simulation,
             const std::function<bool(Simulation &)> &stop = {});

    /// Common figures: case, t_end, wall_time_s, n_steps, n_grains,
    /// mean_nsgs_sweeps, contact_updates_per_s, timings.
    void fill_summary(const Simulation &simulation, Summary &summary) const;

    /// Where the checkpoint goes.
    std::string checkpoint_path() const;

    /// The state of the case (e.g. the column experiment's phase) read
    /// from the restart file, and the function that gives it for the
    /// checkpoints written.
    std::vector<double>                  case_state;
    std::function<std::vector<double>()> save_case_state;

  private:
    void save(const Simulation &simulation, double wall_time) const;

    const RunParameters      &prm;
    const slump::Fingerprint  input;
    const slump::ResumePolicy policy;
    std::ostream             &log;
    std::vector<double>       vtu_times;
    double                    next_vtu = 0., next_checkpoint = 0.;
    double                    wall_time = 0., previous_wall_time = 0.;
    bool                      restarted      = false;
    bool                      same_directory = false; // as the checkpoint
  };
} // namespace slump::dem
