#pragma once

// A run of a slump executable, from the moment its parameters are parsed:
// the program, the parameter file and the ParameterHandler that holds the
// whole input (includes expanded), the output directory (created and
// checked when the context is made: exit code 2 naming the entry when it
// cannot be used), and the one place where the run's summary.json is
// written. Both solvers start their runs by making one.

#include <deal.II/base/parameter_handler.h>

#include <slump/common/summary_json.h>

#include <mpi.h>

#include <string>

namespace slump
{
  class RunContext
  {
  public:
    /// Prepares @p output_directory on rank 0 of @p comm (see
    /// prepare_output_directory(), @p output_entry names the entry).
    RunContext(const std::string              &program,
               const std::string              &parameter_file,
               const dealii::ParameterHandler &parameters,
               const std::string              &output_directory,
               const std::string              &output_entry,
               MPI_Comm                        comm = MPI_COMM_SELF);

    const std::string &program() const
    {
      return program_name;
    }
    const std::string &parameter_file() const
    {
      return file;
    }
    const dealii::ParameterHandler &parameters() const
    {
      return prm;
    }
    const std::string &output_directory() const
    {
      return directory;
    }
    /// OUTPUT_DIRECTORY/name.
    std::string output_file(const std::string &name) const;
    MPI_Comm    communicator() const
    {
      return comm;
    }
    /// Rank 0 of the communicator (or a program without MPI): the rank
    /// that writes the run's files.
    bool is_root() const;

    /// Write summary.json (on rank 0, atomically: an earlier summary is
    /// replaced only by a complete one), with "program" in front of the
    /// run's own figures.
    void write_summary(const Summary &figures) const;

  private:
    std::string                     program_name, file, directory;
    const dealii::ParameterHandler &prm;
    MPI_Comm                        comm;
  };
} // namespace slump
