#pragma once

// A case of the continuum driver: what makes a run a Poiseuille flow, a
// Bagnold layer or the collapse of a granular column, as a plugin of
// ContinuumProblem (continuum_problem.h), chosen by the entry "Problem" of
// the .prm and registered by name in case_registry.cc (as ASPECT registers
// its plugins).
//
// The driver owns the mesh, the flow solver, the time loop, the series, the
// fields, the checkpoints and summary.json; a case supplies
//   - its parameters (declared by the registry entry, read here),
//   - the coarse mesh with its boundary ids and the material model,
//   - its own fields on the mesh, if any (the column's level set), which the
//     driver moves along in time, transfers when the mesh changes and keeps
//     in its checkpoints through the hooks below,
//   - the initial state, the mesh adaptation, the measurements (the columns
//     it adds to time_series.csv), its stop criteria, its final outputs and
//     its figures in summary.json.
// Every hook is called on all MPI ranks (collective) unless it says rank 0.
// Hooks with a default do nothing; a case overrides what it needs.

#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <slump/common/checkpoint_record.h>
#include <slump/common/summary_json.h>
#include <slump/fem/material_model.h>
#include <slump/fem/output.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace slump::fem
{
  template <int dim> class ContinuumProblem;

  template <int dim> class ContinuumCase
  {
  public:
    virtual ~ContinuumCase() = default;

    /// The driver the case belongs to; called before parse_parameters().
    void initialize(ContinuumProblem<dim> &driver)
    {
      problem = &driver;
    }

    // ---- input ---------------------------------------------------------
    /// Read the case's entries (the driver's are read already).
    virtual void parse_parameters(dealii::ParameterHandler &prm) = 0;

    /// Entries, besides the driver's run-control ones, that do not change
    /// what a checkpoint holds (left out of its fingerprint).
    virtual std::vector<std::string> entries_outside_fingerprint() const
    {
      return {};
    }

    // ---- set-up --------------------------------------------------------
    /// The coarse mesh, with the boundary ids "Boundary conditions" names.
    virtual void create_coarse_mesh(
      dealii::parallel::distributed::Triangulation<dim> &triangulation)
      = 0;

    virtual const MaterialModel<dim> &material_model() const = 0;

    /// The number of active cells of the finest mesh the run will have
    /// (an estimate from the parameters alone, before any mesh is made:
    /// the memory limit and --validate).
    virtual double estimated_cells() const = 0;

    /// The entries that set the mesh's size, "PATH = VALUE, ..." (named by
    /// a run refused for its memory).
    virtual std::string resolution_entries() const = 0;

    /// The flow solver exists: make the case's own fields and hook them
    /// into the flow (the phase of a two-phase material).
    virtual void attach_fields()
    {
    }

    /// A fresh start of refinement cycle @p cycle: refine the mesh as the
    /// case needs, set up the flow's DoFs and its initial state (and the
    /// case's fields).
    virtual void set_initial_state(unsigned int cycle) = 0;

    /// After the initial state or a resume: what the measurements need.
    virtual void start_measurements()
    {
    }

    /// Refinement cycles of a convergence study (each on a mesh refined
    /// once more, from a fresh flow solver); 1: one run.
    virtual unsigned int n_cycles() const
    {
      return 1;
    }

    // ---- a time step ---------------------------------------------------
    /// After the flow step t -> t + dt (the flow's solution is u(t + dt),
    /// the driver's time still t): move the case's fields.
    virtual void advance_fields(const double dt)
    {
      (void)dt;
    }

    /// After the driver's time and step number have moved on.
    virtual void end_time_step()
    {
    }

    /// The largest time step the case allows for the next step, given the
    /// driver's 'Time stepping/Maximum time step' @p cap (the CFL limit and
    /// the growth limit apply on top).
    virtual double maximum_time_step(const double cap) const
    {
      return cap;
    }

    // ---- measurements --------------------------------------------------
    /// Columns the case adds to time_series.csv, and their values now.
    virtual std::vector<std::string> series_columns() const
    {
      return {};
    }
    virtual std::vector<double> measure()
    {
      return {};
    }

    /// Appended to the progress line.
    virtual std::string progress_note() const
    {
      return "";
    }

    /// Why the run should stop now (empty: go on).
    virtual std::optional<std::string> stop_reason() const
    {
      return std::nullopt;
    }

    // ---- the mesh ------------------------------------------------------
    /// Adapt the mesh every this many steps (0: never).
    virtual unsigned int adaptation_interval() const
    {
      return 0;
    }
    /// Set the refinement flags; false when no cell is flagged.
    virtual bool mark_cells_for_adaptation()
    {
      return false;
    }
    /// Around Triangulation::execute_coarsening_and_refinement(): register
    /// the case's fields for transfer, and take them over after.
    virtual void prepare_fields_for_mesh_change()
    {
    }
    virtual void finish_fields_after_mesh_change()
    {
    }

    // ---- fields --------------------------------------------------------
    /// The case's fields in the VTU output, and the phase at points.
    virtual std::vector<OutputField<dim>> output_fields() const
    {
      return {};
    }
    virtual PhaseAtPoints<dim> phase_at_points() const
    {
      return {};
    }

    // ---- checkpoints ---------------------------------------------------
    /// Register the case's fields with the triangulation's next save()
    /// (after the flow's), and read them back after its load().
    virtual void prepare_fields_for_serialization() const
    {
    }
    virtual void deserialize_fields()
    {
    }
    /// The case's state besides its fields, as named fields of the
    /// record ("column/..."), and back.
    virtual void save_state(slump::CheckpointRecord &record) const
    {
      (void)record;
    }
    virtual void load_state(const slump::CheckpointRecord &record)
    {
      (void)record;
    }

    // ---- the end -------------------------------------------------------
    /// The end of a refinement cycle (errors of a convergence study).
    virtual void end_cycle(unsigned int cycle)
    {
      (void)cycle;
    }
    /// The final measurements and outputs of the case.
    virtual void finish()
    {
    }
    /// The verdict of summary.json.
    virtual bool stable() const = 0;
    /// The case's figures (rank 0), after the driver's.
    virtual void fill_summary(slump::Summary &summary) const = 0;
    /// After summary.json is written (rank 0): plots.
    virtual void after_summary() const
    {
    }
    /// One line about the result for the log.
    virtual std::string result_line() const
    {
      return "";
    }

  protected:
    ContinuumProblem<dim> &driver() const
    {
      return *problem;
    }

  private:
    ContinuumProblem<dim> *problem = nullptr;
  };

  /// A case as the registry knows it: its name (the value of "Problem"),
  /// what it is, the declaration of its entries and its maker.
  template <int dim> struct CaseEntry
  {
    std::string name;
    std::string description;
    void (*declare_parameters)(dealii::ParameterHandler &prm);
    std::unique_ptr<ContinuumCase<dim>> (*create)();
  };

  /// Every case of this dimension (case_registry.cc).
  template <int dim> const std::vector<CaseEntry<dim>> &registered_cases();

  /// The case named @p name; throws BadInput naming "Problem" otherwise.
  template <int dim> const CaseEntry<dim> &find_case(const std::string &name);
} // namespace slump::fem
