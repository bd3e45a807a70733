#pragma once

// The discrete column experiment of the paper's Section III, as a
// state machine driven after every step of a run:
//   1. preparation: the grains rain into a container of width 2 R0 without
//      cohesion (and optionally without friction) until rest (kinetic energy
//      per grain below rest_criterion m_mean g d_mean, checked every 50 steps
//      after min_preparation_time, or at max_preparation_time);
//   2. trim: the grains whose centre lies above H0 - d_mean/2 are removed,
//      and the column settles again for settle_time;
//   3. cohesion: the friction restored and Bond switched on (optionally for
//      the existing contacts only) for cohesion_steps steps with the walls
//      in place;
//   4. release: the side walls are removed; the secondary centres of mass
//      G, G' of the two halves (x < R0, x > R0) are recorded, with the
//      grains' positions (the displacements are measured from here);
//   5. slump on the frictional floor until rest (after min_slump_time) or
//      max_slump_time.
// Then dX = |x_inf - x_0| / |x_0| and dY = |y_inf - y_0| / y_0 (x from the
// symmetry plane), averaged over G and G'; stable when dY < dy_threshold.

#include <slump/common/summary_json.h>

#include <slump/dem/rain_box.h>
#include <slump/dem/simulation.h>

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace slump::dem
{
  struct ColumnParameters
  {
    double height_over_d          = 10.; // H0 / d_mean
    double half_width_over_d      = 10.; // R0 / d_mean
    double bond                   = 0.;
    bool   cohesion_existing_only = true;
    // Friction 0 during the rain and the settling, restored before
    // cohesion is switched on.
    bool     frictionless_preparation = false;
    unsigned cohesion_steps           = 500;
    double   rest_criterion           = 1e-5; // KE per grain / (m g d)
    // Slump at rest: the criterion over the grains without the fastest
    // fraction (grains that left the column roll without resistance on
    // the floor and would keep the kinetic energy up forever).
    double rest_ignored_fraction = 0.02;
    double min_preparation_time  = 0.3;  // s
    double max_preparation_time  = 3.;   // s
    double settle_time           = 0.05; // s after the trim
    double min_slump_time        = 0.2;  // s
    double max_slump_time        = 3.;   // s
    double dy_threshold          = 0.1;
    // Prepared column (after rain, trim and settling, before cohesion):
    // empty: none; a path ending in '/': a directory, the file name is made
    // from H0, R0, the seed and a hash of the preparation's parameters;
    // else the file itself. Reused when it exists (and matches), written
    // otherwise.
    std::string preparation_file;
    // A PNG of the column at the release and at the end
    // (scripts/plot_dem_column.py, run with python at the end of the run).
    bool        write_png = false;
    std::string plot_script; // empty: the one installed next to slump-dem
    std::string python = "/usr/bin/python3";

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  class ColumnExperiment
  {
  public:
    /// The rain box of the preparation: width 2 R0, enough grains for a
    /// column of height H0 at a solid fraction of 0.8, plus 15 %.
    ColumnExperiment(const ColumnParameters  &column,
                     const RainBoxParameters &grains,
                     std::ostream            &log);

    /// The number of grains that rain box holds (a double: an absurd
    /// column is refused by its memory estimate, not wrapped around).
    static double grains_to_rain(const ColumnParameters  &column,
                                 const RainBoxParameters &grains);

    RainBoxParameters preparation() const;

    /// The contact law of the preparation made from the run's law: no
    /// cohesion, and with a frictionless preparation no friction. The
    /// run's friction coefficients are kept and restored when cohesion is
    /// switched on.
    ContactLaw preparation_law(const ContactLaw &law);

    /// After every step: advance the phases; true when the experiment is
    /// over.
    bool after_step(Simulation &simulation);

    /// The experiment's state for a checkpoint, and its restoration (which
    /// also re-applies the cohesion settings to the simulation).
    std::vector<double> state() const;
    void set_state(const std::vector<double> &state, Simulation &simulation);

    /// Continue from a prepared column read from a file (the state that
    /// prepared_callback saw): cohesion is switched on at once, exactly as
    /// the run that prepared it did after its settling step.
    void resume_prepared(const std::vector<double> &state,
                         Simulation                &simulation);

    /// Called once, at the end of the settling after the trim (before
    /// cohesion is switched on): the moment a prepared column is saved.
    std::function<void(const Simulation &)> prepared_callback;

    /// If set: the grains at the release and at the end go to
    /// DIR/grains_release.csv and DIR/grains_final.csv (x, y, radius,
    /// cumulative and net displacement since the release, half).
    std::string grains_directory;

    /// The experiment's figures (dX, dY, stable, phi, Z, Zc, ...).
    void fill_summary(const Simulation &simulation, Summary &summary) const;

    enum class Phase
    {
      preparation,
      settling,
      cohesion,
      slump,
      done
    };
    Phase phase() const
    {
      return current;
    }

  private:
    bool at_rest(const Simulation &simulation,
                 double            ignored_fraction = 0.) const;
    void trim(Simulation &simulation);
    void start_cohesion(Simulation &simulation);
    void restore_contact_law(Simulation &simulation) const;
    void release(Simulation &simulation);
    void finish(const Simulation &simulation);
    void write_grains(const Simulation  &simulation,
                      const std::string &name) const;

    ColumnParameters  prm;
    RainBoxParameters grains;
    std::ostream     &log;
    double            d_mean, width;
    Phase             current     = Phase::preparation;
    double            phase_start = 0.;
    std::uint64_t     step_start  = 0;

    // Figures.
    double            phi_prepared = 0., phi_final = 0., height = 0.;
    double            t_prepared = 0., t_release = 0., t_rest = 0.;
    double            t_cohesion = 0.;
    double            friction = 0.5, wall_friction = 0.5; // after preparation
    double            z_release = 0., zc_release = 0.;
    std::vector<bool> right_half; // per grain, at release
    double            g0[2][2]   = {{0., 0.}, {0., 0.}}; // half, (x, y)
    double            ginf[2][2] = {{0., 0.}, {0., 0.}};
    double            dx = 0., dy = 0.;
    unsigned          moved_5d     = 0;
    bool              came_to_rest = false;
    // Solver totals at the release (the slump's own figures are the
    // differences at the end).
    RunStatistics at_release, at_end;
  };

  /// The entries a prepared column depends on, as (entry, value) pairs in
  /// a fixed order: its size, the seed, the grains, the contact law without
  /// cohesion, the time step, the detection and solver settings and the
  /// preparation criteria. The Bond number, the friction threshold and the
  /// cohesion options are not among them: the preparation is cohesionless.
  std::vector<std::pair<std::string, double>>
  preparation_key(const ColumnParameters     &column,
                  const RainBoxParameters    &rain,
                  const SimulationParameters &simulation);

} // namespace slump::dem
