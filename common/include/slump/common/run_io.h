#pragma once

// Shared run I/O: the output directory of a run, CSV time series with a
// header line (and their truncation when a run resumes from a checkpoint),
// and progress lines for long runs.

#include <mpi.h>

#include <chrono>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace slump
{
  /// Create `path` (and parents) if absent and check that a file can be
  /// created in it; throws std::runtime_error naming the directory and the
  /// reason otherwise.
  void prepare_output_directory(const std::string &path);

  /// The same on rank 0 of @p comm, the outcome shared, so that every rank
  /// stops together with one BadInput naming @p entry (e.g.
  /// "Output/Directory") when the directory cannot be used (exit code 2).
  void prepare_output_directory(const std::string &path,
                                const std::string &entry,
                                MPI_Comm           comm = MPI_COMM_SELF);

  /// Keep the header of the CSV file @p path and the rows whose value in
  /// the column @p column is <= @p last (to round-off), dropping the others
  /// and any incomplete row: a run resumed from a checkpoint continues its
  /// series from the checkpoint, without the rows an interrupted run wrote
  /// after it. No-op when the file does not exist.
  void
  truncate_csv(const std::string &path, const std::string &column, double last);

  /// A CSV file with a header line. Rows are flushed as they are written so
  /// that the series of an interrupted run is usable. With append = true an
  /// existing file is continued (a restarted run), otherwise it is replaced.
  class CsvWriter
  {
  public:
    CsvWriter() = default;
    CsvWriter(const std::string              &path,
              const std::vector<std::string> &columns,
              bool                            append = false);

    void open(const std::string              &path,
              const std::vector<std::string> &columns,
              bool                            append = false);

    bool is_open() const;

    /// One row: as many values as columns.
    void write_row(const std::vector<double> &values);

  private:
    std::ofstream file;
    std::size_t   n_columns = 0;
    std::string   file_name;
  };

  /// Progress of a long run: a line every `interval_s` seconds of wall time
  /// with the simulated time, the step, dt, the wall time and an estimate
  /// of the time left (linear in simulated time). With no stream (nullptr,
  /// e.g. on the MPI ranks other than 0) it prints nothing.
  class ProgressReporter
  {
  public:
    explicit ProgressReporter(double        end_time   = 1.,
                              double        interval_s = 5.,
                              std::ostream *out        = nullptr);

    /// Report if the interval has passed (or `force`).
    void update(double             time,
                unsigned long      step,
                double             dt,
                bool               force = false,
                const std::string &extra = "");

    /// Wall time since construction, seconds.
    double wall_time() const;

  private:
    using Clock = std::chrono::steady_clock;
    double            end_time, interval, start_sim_time = -1.;
    Clock::time_point start, last;
    std::ostream     *out;
  };
} // namespace slump
