#pragma once

// Checkpoint / restart of a continuum run (any case).
//
// A checkpoint holds the mesh (p4est's own serialisation,
// Triangulation::save()), the flow's solution and both BDF history vectors
// and the case's fields (parallel::distributed::SolutionTransfer attached
// to the same save, the flow's first), and a slump::CheckpointRecord
// (state.bin) with the driver's RunState, the case's state, the
// fingerprint of the input and the size and CRC-32 of every file of the
// mesh and vectors.
//
// Two slots (checkpoint/a, checkpoint/b) are used in turn, and
// checkpoint/last names the last complete one; it is replaced atomically
// after the slot has been written, so that a run killed while writing a
// checkpoint resumes from the previous one.
//
// A resume refuses (exit code 2, naming the entries) a checkpoint written
// with other physical or numerical parameters unless "Checkpoint/Allow
// changed entries" lists them, and a damaged one (a record or a file whose
// size or checksum does not match) before anything is read from it.
// Resuming otherwise gives the same answer as not stopping: both BDF2
// histories (the flow's and a level set's) and every step-size state are
// restored exactly.

#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>

#include <slump/common/checkpoint_record.h>
#include <slump/common/fingerprint.h>
#include <slump/fem/continuum_case.h>
#include <slump/fem/navier_stokes.h>

#include <cstdint>
#include <string>
#include <vector>

namespace slump::fem
{
  /// Subsection "Checkpoint".
  struct CheckpointParameters
  {
    unsigned int        interval = 0; // steps; 0: only on SIGINT/SIGTERM
    bool                resume   = true;
    slump::ResumePolicy policy;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// The driver's state besides the mesh and the vectors: what a resumed
  /// run needs to take the steps the uninterrupted one takes and to report
  /// the totals of the whole run.
  struct RunState
  {
    double              time                 = 0.;
    double              dt_old               = 0.;
    std::uint64_t       step                 = 0;
    std::uint64_t       nonlinear_iterations = 0, linear_iterations = 0;
    std::uint64_t       max_cells = 0, steps_not_converged = 0;
    double              assembly_time = 0., solve_time = 0.;
    double              final_residual  = 0.;
    double              next_field_time = 0.;
    std::vector<double> field_times;    // VTU outputs written so far
    double              wall_time = 0.; // of the earlier sessions

    void save(slump::CheckpointRecord &record) const;
    void load(const slump::CheckpointRecord &record);
  };

  template <int dim> class ContinuumCheckpoint
  {
  public:
    explicit ContinuumCheckpoint(const std::string &output_directory);

    /// Whether a complete checkpoint exists (collective: rank 0 looks).
    bool exists(MPI_Comm comm) const;

    /// Write a checkpoint (collective).
    void write(const dealii::parallel::distributed::Triangulation<dim> &tria,
               NavierStokesSolver<dim>                                 &flow,
               const ContinuumCase<dim> &problem_case,
               const RunState           &state,
               const slump::Fingerprint &fingerprint) const;

    /// Check the last checkpoint against the input (@p fingerprint, with
    /// the changes @p policy allows), load it into @p tria (which must hold
    /// only the coarse mesh), set up the flow and the case's fields on it,
    /// restore their vectors and the driver's state (collective). Returns
    /// the record, for the case's own state.
    slump::CheckpointRecord
    read(dealii::parallel::distributed::Triangulation<dim> &tria,
         NavierStokesSolver<dim>                           &flow,
         ContinuumCase<dim>                                &problem_case,
         RunState                                          &state,
         const slump::Fingerprint                          &fingerprint,
         const slump::ResumePolicy                         &policy) const;

    /// After a complete run (rank 0): running the input again starts
    /// afresh.
    void retire(MPI_Comm comm) const;

  private:
    /// The record of the last slot, checked (rank 0 reads it and the
    /// files' checksums, every rank gets it or the same BadInput).
    slump::CheckpointRecord read_record(MPI_Comm comm, std::string &slot) const;

    std::string directory; // OUTPUT/checkpoint
  };
} // namespace slump::fem
