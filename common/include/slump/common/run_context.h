#pragma once

// A run of a slump executable, from the moment its parameters are parsed:
// the program, the parameter file and the ParameterHandler that holds the
// whole input (includes expanded), the output directory, and the one place
// where the run's summary.json is written. Both solvers start their runs by
// making one.
//
// The output directory says what it holds: the run writes the whole input
// it runs into it (original.prm: every entry, includes expanded, as ASPECT
// does) and its summary.json names the version, the build and the ranks
// that produced it. A directory whose original.prm (or summary.json
// without one) is another input's is refused (exit code 2, the entries
// that differ named) unless "Output/Overwrite" is set; a change that
// "Checkpoint/Allow changed entries" allows (a longer end time) is the
// same case. The checks come first: a refused run touches nothing in the
// directory. Then a summary.json of an earlier run is renamed
// (summary.previous.json), so that no result of another run stands beside
// this run's output if it fails.

#include <deal.II/base/parameter_handler.h>

#include <slump/common/fingerprint.h>
#include <slump/common/summary_json.h>

#include <mpi.h>

#include <string>

namespace slump
{
  class RunContext
  {
  public:
    /// Checks and prepares @p output_directory on rank 0 of @p comm (the
    /// outcome shared, so that every rank stops with one BadInput naming
    /// @p output_entry): @p input is the run's fingerprint (the entries
    /// that define its case), compared with the directory's original.prm.
    RunContext(const std::string              &program,
               const std::string              &parameter_file,
               const dealii::ParameterHandler &parameters,
               const std::string              &output_directory,
               const std::string              &output_entry,
               const Fingerprint              &input,
               MPI_Comm                        comm = MPI_COMM_SELF);

    /// The checks of the constructor without touching anything (no
    /// directory created, no file written): for --validate.
    static void check_output_directory(const dealii::ParameterHandler &prm,
                                       const std::string &output_directory,
                                       const std::string &output_entry,
                                       const Fingerprint &input,
                                       MPI_Comm           comm = MPI_COMM_SELF);

    /// Declares "Overwrite" in the current subsection (the output's).
    static void declare_overwrite(dealii::ParameterHandler &prm);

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

    /// Whether the directory held another input's results, replaced with
    /// Output/Overwrite: the run starts afresh (no checkpoint of that
    /// input is resumed).
    bool replaced_other_results() const
    {
      return replaced;
    }

    /// Write summary.json (on rank 0, atomically: an earlier summary is
    /// replaced only by a complete one), with "program", the build
    /// (build_info.h) and the number of MPI ranks in front of the run's
    /// own figures.
    void write_summary(const Summary &figures) const;

  private:
    std::string                     program_name, file, directory;
    const dealii::ParameterHandler &prm;
    MPI_Comm                        comm;
    bool                            replaced = false;
  };
} // namespace slump
