#pragma once

// A prepared discrete column (after the rain, the trim and the settling,
// before cohesion) in a file shared by the runs of a Bond sweep: one run
// prepares it, the others reuse it. The file is a slump::CheckpointRecord
// (magic SLUMPDEM) with the simulation's state, the experiment's state and,
// as its fingerprint, the entries the preparation depends on
// (preparation_key()): a file prepared with other entries is refused, naming
// them with both values, and so is a damaged one (exit code 2).
//
// acquire() takes an exclusive lock on FILE.lock (flock, released by the
// kernel if the process dies), so that one run prepares while the others
// wait, then reuse its file; the file is written through a temporary file
// and a rename.

#include <slump/common/fingerprint.h>

#include <slump/dem/column_experiment.h>
#include <slump/dem/simulation.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace slump::dem
{
  class PreparationStore
  {
  public:
    /// @p path: the file, or a directory ending in '/' in which the file
    /// is named after H0, R0, the seed and a hash of the key.
    PreparationStore(const std::string                                 &path,
                     const std::vector<std::pair<std::string, double>> &key,
                     const ColumnParameters                            &column,
                     std::uint64_t                                      seed);
    ~PreparationStore();
    PreparationStore(const PreparationStore &)            = delete;
    PreparationStore &operator=(const PreparationStore &) = delete;

    /// Lock (waiting for a run that is preparing the same file); true when
    /// the file exists and should be loaded, false when this run prepares
    /// it (the lock is then held until save()).
    bool acquire(std::ostream &log);
    /// Read the file into the simulation and return the experiment state;
    /// throws slump::BadInput naming the entries that do not match.
    /// Releases the lock.
    std::vector<double> load(Simulation &simulation);
    /// Write the prepared column (atomically) and release the lock.
    void save(const Simulation &simulation, const std::vector<double> &state);

    const std::string &file() const
    {
      return file_name;
    }

  private:
    void               unlock();
    std::string        file_name;
    slump::Fingerprint key;
    int                lock_fd = -1;
  };
} // namespace slump::dem
