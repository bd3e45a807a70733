#include <slump/common/checkpoint_record.h>
#include <slump/common/errors.h>

#include <slump/dem/preparation_store.h>

#include <sys/file.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sstream>
#include <unistd.h>

namespace slump::dem
{
  PreparationStore::PreparationStore(
    const std::string                                 &path,
    const std::vector<std::pair<std::string, double>> &k,
    const ColumnParameters                            &column,
    const std::uint64_t                                seed)
  {
    for (const auto &[entry, value] : k)
      key.add(entry, value);
    file_name = path;
    if (!path.empty() && path.back() == '/')
    {
      // FNV-1a over the key's values: one directory holds the preparations
      // of any sizes and parameters side by side.
      std::uint64_t h = 1469598103934665603ULL;
      for (const auto &e : k)
      {
        unsigned char b[sizeof(double)];
        std::memcpy(b, &e.second, sizeof(double));
        for (const unsigned char c : b)
          h = (h ^ c) * 1099511628211ULL;
      }
      std::ostringstream n;
      n << path << "column_H" << column.height_over_d << "_R"
        << column.half_width_over_d << "_seed" << seed << "_" << std::hex
        << (h & 0xffffffffULL) << ".prep";
      file_name = n.str();
    }
    const auto      dir = std::filesystem::path(file_name).parent_path();
    std::error_code ec;
    if (!dir.empty())
      std::filesystem::create_directories(dir, ec);
  }

  PreparationStore::~PreparationStore()
  {
    unlock();
  }

  void PreparationStore::unlock()
  {
    if (lock_fd >= 0)
    {
      flock(lock_fd, LOCK_UN);
      close(lock_fd);
      lock_fd = -1;
    }
  }

  bool PreparationStore::acquire(std::ostream &log)
  {
    const std::string lock = file_name + ".lock";
    lock_fd                = open(lock.c_str(), O_CREAT | O_RDWR, 0644);
    if (lock_fd < 0)
      throw slump::BadInput("Column/Preparation file: cannot create the lock "
                            "file '"
                            + lock + "': " + std::strerror(errno));
    if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    {
      log << "Column: waiting for another run preparing " << file_name << "\n";
      while (flock(lock_fd, LOCK_EX) != 0)
        if (errno != EINTR)
          throw slump::BadInput("Column/Preparation file: cannot lock '" + lock
                                + "': " + std::strerror(errno));
    }
    // Locked: the file is complete if it exists (written by a rename).
    if (std::filesystem::exists(file_name))
      return true;
    log << "Column: no prepared column in " << file_name << ", preparing it\n";
    return false;
  }

  std::vector<double> PreparationStore::load(Simulation &sim)
  {
    const std::string what = "Column/Preparation file '" + file_name + "': ";
    try
    {
      const auto record
        = slump::CheckpointRecord::read(file_name,
                                        Simulation::checkpoint_magic,
                                        Simulation::checkpoint_version);
      unlock();
      std::string listed;
      for (const auto &d : record.fingerprint.differences(key))
        listed += (listed.empty() ? "prepared with " : "; ") + d.path + " = "
                  + d.saved + ", this run has " + d.current;
      if (!listed.empty())
        throw slump::BadInput(what + listed
                              + ": name another file (or a directory ending "
                                "in '/') or delete it");
      sim.read_checkpoint(record, file_name);
      return record.reals("experiment state");
    }
    catch (const slump::BadInput &e)
    {
      unlock();
      const std::string message = e.what();
      throw slump::BadInput(message.rfind(what, 0) == 0 ? message
                                                        : what + message);
    }
  }

  void PreparationStore::save(const Simulation          &sim,
                              const std::vector<double> &state)
  {
    slump::CheckpointRecord record(Simulation::checkpoint_magic,
                                   Simulation::checkpoint_version);
    record.fingerprint = key;
    sim.write_checkpoint(record);
    record.set("experiment state", state);
    // Through FILE.tmp and a rename; the lock keeps other runs from writing
    // the same temporary file.
    record.write(file_name);
    unlock();
  }
} // namespace slump::dem
