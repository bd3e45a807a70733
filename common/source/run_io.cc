#include <deal.II/base/mpi.h>

#include <slump/common/errors.h>
#include <slump/common/run_io.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <slump/common/summary_json.h>
#include <sstream>
#include <stdexcept>

namespace slump
{
  void prepare_output_directory(const std::string &path)
  {
    namespace fs = std::filesystem;
    if (path.empty())
      throw std::runtime_error("Output directory: the name is empty");
    std::error_code error;
    if (fs::exists(path, error) && !fs::is_directory(path, error))
      throw std::runtime_error("Output directory '" + path
                               + "' exists and is not a directory");
    fs::create_directories(path, error);
    if (error)
      throw std::runtime_error("Output directory '" + path
                               + "' cannot be created: " + error.message());
    const std::string probe = path + "/.slump_write_test";
    std::ofstream     test(probe);
    if (!test)
      throw std::runtime_error("Output directory '" + path
                               + "' is not writable: " + std::strerror(errno));
    test.close();
    fs::remove(probe, error);
  }

  void prepare_output_directory(const std::string &path,
                                const std::string &entry,
                                MPI_Comm           comm)
  {
    // Without MPI (slump-dem) the one process is rank 0.
    const bool  mpi = dealii::Utilities::MPI::job_supports_mpi();
    std::string error;
    if (!mpi || dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      try
      {
        prepare_output_directory(path);
      }
      catch (const std::exception &e)
      {
        error = e.what();
        if (error.empty())
          error = "cannot be created";
      }
    if (mpi)
      error = dealii::Utilities::MPI::broadcast(comm, error, 0);
    if (!error.empty())
      throw BadInput(entry + " = '" + path + "': " + error);
  }

  void truncate_csv(const std::string &path,
                    const std::string &column,
                    const double       last)
  {
    std::ifstream in(path);
    if (!in)
      return;
    std::string header;
    if (!std::getline(in, header))
      return;
    auto split = [](const std::string &line)
    {
      std::vector<std::string> cells;
      std::stringstream        s(line);
      std::string              cell;
      while (std::getline(s, cell, ','))
        cells.push_back(cell);
      if (!line.empty() && line.back() == ',')
        cells.emplace_back();
      return cells;
    };
    const auto names = split(header);
    const auto found = std::find(names.begin(), names.end(), column);
    if (found == names.end())
      throw std::runtime_error(path + " has no column '" + column + "'");
    const std::size_t c    = found - names.begin();
    std::string       kept = header + "\n", line;
    while (std::getline(in, line) && !in.eof())
    {
      // A row is complete when it ends with a newline (getline stopped at
      // one: not at the end of the file) and has every cell.
      const auto   cells = split(line);
      char        *end   = nullptr;
      const double v     = cells.size() == names.size()
                             ? std::strtod(cells[c].c_str(), &end)
                             : 0.;
      if (cells.size() == names.size() && end != cells[c].c_str()
          && v <= last + 1e-9 * std::abs(last))
        kept += line + "\n";
    }
    in.close();
    write_file_atomically(path, kept);
  }

  CsvWriter::CsvWriter(const std::string              &path,
                       const std::vector<std::string> &columns,
                       bool                            append)
  {
    open(path, columns, append);
  }

  void CsvWriter::open(const std::string              &path,
                       const std::vector<std::string> &columns,
                       bool                            append)
  {
    file_name        = path;
    n_columns        = columns.size();
    const bool exist = append && std::filesystem::exists(path);
    file.open(path, exist ? std::ios::app : std::ios::trunc);
    if (!file)
      throw std::runtime_error("cannot write CSV file " + path);
    file << std::setprecision(10);
    if (!exist)
    {
      for (std::size_t i = 0; i < columns.size(); ++i)
        file << (i ? "," : "") << columns[i];
      file << '\n' << std::flush;
    }
  }

  bool CsvWriter::is_open() const
  {
    return file.is_open();
  }

  void CsvWriter::write_row(const std::vector<double> &values)
  {
    if (values.size() != n_columns)
      throw std::logic_error("CSV row of " + std::to_string(values.size())
                             + " values for " + std::to_string(n_columns)
                             + " columns in " + file_name);
    for (std::size_t i = 0; i < values.size(); ++i)
      file << (i ? "," : "") << values[i];
    file << '\n' << std::flush;
  }

  ProgressReporter::ProgressReporter(double        end_time,
                                     double        interval_s,
                                     std::ostream *out)
      : end_time(end_time)
      , interval(interval_s)
      , start(Clock::now())
      , last(start)
      , out(out)
  {
  }

  double ProgressReporter::wall_time() const
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  void ProgressReporter::update(double             time,
                                unsigned long      step,
                                double             dt,
                                bool               force,
                                const std::string &extra)
  {
    if (start_sim_time < 0.)
      start_sim_time = time;
    const auto now = Clock::now();
    if (!out
        || (!force
            && std::chrono::duration<double>(now - last).count() < interval))
      return;
    last                      = now;
    const double       wall   = wall_time();
    const double       done   = time - start_sim_time;
    const double       remain = end_time - time;
    std::ostringstream line;
    line << std::setprecision(4) << "t = " << time << " / " << end_time << " ("
         << std::fixed << std::setprecision(1) << 100. * time / end_time
         << " %), step " << step << std::defaultfloat << std::setprecision(3)
         << ", dt " << dt << ", wall " << std::fixed << std::setprecision(1)
         << wall << " s";
    if (done > 0. && remain > 0.)
      line << ", about " << wall * remain / done << " s left";
    if (!extra.empty())
      line << ", " << extra;
    *out << line.str() << std::endl;
  }
} // namespace slump
