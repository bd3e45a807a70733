#pragma once

// Checkpoint / restart of the column run.
//
// A checkpoint holds the mesh (p4est's own serialisation,
// Triangulation::save()), the flow's solution and both BDF history vectors
// and the level set (parallel::distributed::SolutionTransfer attached to
// the same save; the level set's phi^n and phi^{n-1} through its own
// prepare_for_serialization()), and the driver's state: time, step,
// previous step, the level set's BDF time state, the
// output counters, the measurements' lattice and tracers and the stability
// monitor (a text file of named lists of doubles written with 17
// significant digits, so that they round-trip exactly).
//
// Two slots (checkpoint/a, checkpoint/b) are used in turn, and
// checkpoint/last names the last complete one; it is replaced atomically
// after the slot has been written, so that a run killed while writing a
// checkpoint resumes from the previous one.
//
// Resuming gives the same answer as not stopping: both BDF2 histories (the
// flow's and the level set's) and every step-size state are restored
// exactly, so the resumed run takes the steps the uninterrupted one takes,
// whether the checkpoint was periodic or written on a signal.

#include <deal.II/distributed/tria.h>

#include <slump/fem/level_set.h>
#include <slump/fem/navier_stokes.h>

#include <map>
#include <string>
#include <vector>

namespace slump::fem
{
  using CheckpointData = std::map<std::string, std::vector<double>>;

  template <int dim> class ColumnCheckpoint
  {
  public:
    explicit ColumnCheckpoint(const std::string &output_directory);

    /// Whether a complete checkpoint exists (collective: rank 0 looks).
    bool exists(MPI_Comm comm) const;

    /// Write a checkpoint (collective).
    void write(const dealii::parallel::distributed::Triangulation<dim> &tria,
               NavierStokesSolver<dim>                                 &flow,
               const LevelSet<dim>  &level_set,
               const CheckpointData &data) const;

    /// Load the last checkpoint into @p tria (which must hold only the
    /// coarse mesh), set up the flow and the level set on it and restore
    /// their vectors; returns the driver's state (collective).
    CheckpointData read(dealii::parallel::distributed::Triangulation<dim> &tria,
                        NavierStokesSolver<dim>                           &flow,
                        LevelSet<dim> &level_set) const;

  private:
    std::string directory; // OUTPUT/checkpoint
  };
} // namespace slump::fem
