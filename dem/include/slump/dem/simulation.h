#pragma once

// The Moreau-Jean time stepping of a contact-dynamics system (Jean 1999,
// Acary & Brogliato 2008), theta-method with impulses as unknowns. One step of
// size h:
//
//   v_free = v + h M^-1 F_ext                       (gravity)
//   q_m    = q + (1 - theta) h v                    (detection configuration)
//   find the contact impulses r (NSGS) with the laws at q_m,
//   v+     = v_free + M^-1 H r
//   q+     = q + h ((1 - theta) v + theta v+).
//
// For theta = 1/2 and no contact this is exact for constant gravity. The
// Simulation is the face of the library: step() advances one step, callbacks
// run after every step, walls can be removed between steps, the last step's
// contacts and diagnostics are readable, and the whole state goes to a
// binary checkpoint from which a restart continues bit for bit.

#include <slump/dem/contact_graph.h>
#include <slump/dem/nsgs.h>
#include <slump/dem/rng.h>
#include <slump/dem/system.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace slump
{
  class CheckpointRecord;
}

namespace slump::dem
{
  /// Figures of one step.
  struct StepDiagnostics
  {
    std::uint64_t step         = 0; // steps done
    double        time         = 0.;
    unsigned      contacts     = 0; // contacts in the step's problem
    unsigned      compressive  = 0; // r_n > 0
    unsigned      tensile      = 0; // r_n < 0 (cohesive contacts in tension)
    unsigned      sliding      = 0; // |r_t| at the Coulomb threshold, r != 0
    unsigned      cohesive     = 0; // contacts where cohesion acts
    unsigned      sweeps       = 0;
    double        residual     = 0.; // Quad measure (largest of the three)
    bool          converged    = true;
    bool          rebuilt      = false; // rough list rebuilt this step
    unsigned      bonds_broken = 0; // force-threshold bonds broken this step
  };

  /// Figures accumulated over the run (they go into the checkpoint, so a
  /// restarted run reports the totals of the whole run). Wall times in s.
  struct RunStatistics
  {
    std::uint64_t steps = 0, sweeps = 0, updates = 0, rebuilds = 0,
                  unconverged_steps = 0;
    double detection_time = 0., solve_time = 0., update_time = 0.;
  };

  /// Per-disk state of the last step's contacts, for output.
  struct ContactForce
  {
    std::uint32_t disk;   // the disk (j side)
    std::int64_t  other;  // the other disk, or -1 - wall index
    double        cx, cy; // contact point
    double        nx, ny; // normal from the other body to the disk
    double        normal_force, tangential_force; // r / h, N/m
    bool          cohesive;
  };

  class Simulation
  {
  public:
    Simulation(System system, const SimulationParameters &parameters);

    /// One theta step.
    void step();

    /// Step until time >= end_time (within h/2).
    void run_until(double end_time);

    /// Remove (deactivate) a wall: its contacts go at the next step.
    void remove_wall(std::size_t index);

    /// Force a rebuild of the rough list at the next step (after disks were
    /// moved, added or removed by the caller).
    void invalidate_contacts();

    /// Remove the disks k with remove[k] (the trim of a prepared column);
    /// the others keep their order. The contact list is rebuilt without a
    /// warm start at the next step.
    void remove_disks(const std::vector<bool> &remove);

    /// Called after every step.
    void add_step_callback(std::function<void(const Simulation &)> callback);

    const System &system() const
    {
      return sys;
    }
    /// Mutable access: change the disks or walls between steps only, and
    /// call invalidate_contacts() after moving, adding or removing disks.
    System &system()
    {
      return sys;
    }
    const SimulationParameters &parameters() const
    {
      return prm;
    }
    /// Changing the law or solver settings between steps is allowed (a
    /// rebuild follows when the detection distances change).
    SimulationParameters &parameters()
    {
      return prm;
    }

    double time() const
    {
      return current_time;
    }
    std::uint64_t step_number() const
    {
      return n_steps;
    }
    bool cohesion_active() const
    {
      return cohesion_on;
    }

    const StepDiagnostics &last_step() const
    {
      return diagnostics;
    }
    const RunStatistics &statistics() const
    {
      return stats;
    }
    /// How the second NSGS thread was used since the start of this process.
    ThreadStatistics thread_statistics() const
    {
      return solver.thread_statistics();
    }
    const ContactSet &contacts() const
    {
      return contact_set;
    }
    const ContactGraph &graph() const
    {
      return contact_graph;
    }

    /// The body slots of the last step's problem (disks, then one slot per
    /// wall contact), as the solver left them.
    const SlotVelocities &slot_velocities() const
    {
      return slots;
    }

    /// The last step's contacts with a non-zero impulse, as forces.
    std::vector<ContactForce> contact_forces() const;

    /// Per disk: number of the last step's contacts in which cohesion acts
    /// and the impulse is tensile (r_n < 0).
    std::vector<unsigned> tensile_contacts_per_disk() const;

    /// Per disk: number of the last step's contacts carrying a non-zero
    /// normal impulse (coordination), walls included.
    std::vector<unsigned> loaded_contacts_per_disk() const;

    /// The whole state as the field "simulation" of @p record
    /// (common/checkpoint_record.h), and back from it (@p source names the
    /// file in messages); a restart continues bit for bit. Reading throws
    /// slump::BadInput when the state does not fit together.
    void write_checkpoint(slump::CheckpointRecord &record) const;
    void read_checkpoint(const slump::CheckpointRecord &record,
                         const std::string             &source);

    /// The same to and from a file of its own, with `extra` stored beside
    /// the state for the caller. Reading throws slump::BadInput naming the
    /// file for a missing, truncated, corrupted or wrong-version file.
    void                write_checkpoint(const std::string         &file_name,
                                         const std::vector<double> &extra = {}) const;
    std::vector<double> read_checkpoint(const std::string &file_name);

    static constexpr std::uint32_t checkpoint_version = 4;
    static constexpr const char   *checkpoint_magic   = "SLUMPDEM";

    /// F_adh of a pair under the law's Bond number and normalisation (the
    /// mean grain mass from the current disks).
    AdhesionRule adhesion_rule() const;

  private:
    BondRule bond_rule() const;
    void     switch_cohesion_on();
    void     assemble();
    void     update();

    System                     sys;
    SimulationParameters       prm;
    Rng                        rng;
    ContactGraph               contact_graph;
    ContactSet                 contact_set;
    SlotVelocities             slots;
    std::vector<BodyLever>     slot_levers; // beside slots
    std::vector<std::uint32_t> idle_slots;  // one per task of the sweep
    NsgsSolver                 solver;

    double              current_time        = 0.;
    std::uint64_t       n_steps             = 0;
    bool                cohesion_on         = false;
    bool                rebuild_needed      = true;
    unsigned            steps_since_rebuild = 0;
    double              rebuild_alert = 0., rebuild_rough = 0.; // absolute, m
    std::vector<double> x_rebuild, y_rebuild;
    double              max_move2 = 0.; // largest |q - q_rebuild|^2

    StepDiagnostics                                      diagnostics;
    RunStatistics                                        stats;
    std::vector<std::function<void(const Simulation &)>> callbacks;
  };
} // namespace slump::dem
