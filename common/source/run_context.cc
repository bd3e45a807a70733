#include <deal.II/base/mpi.h>

#include <slump/common/build_info.h>
#include <slump/common/errors.h>
#include <slump/common/parameter_file.h>
#include <slump/common/run_context.h>
#include <slump/common/run_io.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace slump
{
  namespace
  {
    namespace fs = std::filesystem;

    const char *original_name = "original.prm";
    const char *summary_name  = "summary.json";

    std::string value_of(const dealii::ParameterHandler &prm,
                         const std::string              &path)
    {
      for (const auto &[p, v] : entries_of(prm))
        if (p == path)
          return v;
      return "";
    }

    std::string section_of(const std::string &entry)
    {
      const auto slash = entry.rfind('/');
      return slash == std::string::npos ? "" : entry.substr(0, slash + 1);
    }

    bool overwrite_requested(const dealii::ParameterHandler &prm,
                             const std::string              &output_entry)
    {
      return value_of(prm, section_of(output_entry) + "Overwrite") == "true";
    }

    // The directory's earlier input as a fingerprint over the entries of
    // @p input (an entry it lacks is left out: "(absent)" there).
    Fingerprint saved_input(const std::string &original,
                            const Fingerprint &input)
    {
      std::ifstream      in(original);
      std::ostringstream text;
      text << in.rdbuf();
      std::map<std::string, std::string> saved;
      for (const auto &[path, value] : entries_of_text(text.str()))
        saved[path] = value;
      Fingerprint f;
      for (const auto &e : input.entries())
        if (saved.count(e.path))
          f.add(e.path, saved[e.path]);
      return f;
    }

    // Throws BadInput if @p directory holds another input's results;
    // returns whether it does (and Output/Overwrite lets the run replace
    // them).
    bool holds_other_results(const dealii::ParameterHandler &prm,
                             const std::string              &directory,
                             const std::string              &entry,
                             const Fingerprint              &input)
    {
      std::error_code error;
      if (!fs::is_directory(directory, error))
        return false;
      const std::string original  = directory + "/" + original_name;
      const std::string summary   = directory + "/" + summary_name;
      const bool        overwrite = overwrite_requested(prm, entry);
      const std::string here      = entry + " = '" + directory + "'";
      const std::string remedy    = "Choose another " + entry + ", or set "
                                 + section_of(entry)
                                 + "Overwrite = true to replace them.";
      if (fs::exists(original, error))
      {
        ResumePolicy policy;
        for (const auto &item : dealii::Utilities::split_string_list(
               value_of(prm, "Checkpoint/Allow changed entries"), ','))
          policy.allowed.push_back(item);
        try
        {
          policy.check(saved_input(original, input),
                       input,
                       here + " holds the results of a run (" + original + ")",
                       remedy);
        }
        catch (const BadInput &)
        {
          if (!overwrite)
            throw;
          return true;
        }
        return false;
      }
      if (fs::exists(summary, error))
      {
        if (!overwrite)
          throw BadInput(here
                         + " holds the results of a run of an unknown "
                           "input ("
                         + summary + " without " + original_name + "). "
                         + remedy);
        return true;
      }
      return false;
    }

    // The error of @p check on rank 0, shared by every rank.
    template <typename F> void on_root(MPI_Comm comm, F &&check)
    {
      const bool  mpi = dealii::Utilities::MPI::job_supports_mpi();
      std::string error;
      if (!mpi || dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        try
        {
          check();
        }
        catch (const std::exception &e)
        {
          error = e.what();
          if (error.empty())
            error = "cannot be used";
        }
      if (mpi)
        error = dealii::Utilities::MPI::broadcast(comm, error, 0);
      if (!error.empty())
        throw BadInput(error);
    }

    void rename_if_present(const std::string &from, const std::string &to)
    {
      std::error_code error;
      if (fs::exists(from, error))
        fs::rename(from, to);
    }
  } // namespace

  RunContext::RunContext(const std::string              &program,
                         const std::string              &parameter_file,
                         const dealii::ParameterHandler &parameters,
                         const std::string              &output_directory,
                         const std::string              &output_entry,
                         const Fingerprint              &input,
                         MPI_Comm                        comm)
      : program_name(program)
      , file(parameter_file)
      , directory(output_directory)
      , prm(parameters)
      , comm(comm)
  {
    bool other = false;
    on_root(comm,
            [&]() {
              other = holds_other_results(prm, directory, output_entry, input);
            });
    prepare_output_directory(directory, output_entry, comm);
    if (dealii::Utilities::MPI::job_supports_mpi())
      other = dealii::Utilities::MPI::broadcast(comm, other, 0);
    replaced = other;
    on_root(comm,
            [&]()
            {
              const std::string d = directory + "/";
              if (replaced)
                rename_if_present(d + original_name,
                                  d + "original.previous.prm");
              rename_if_present(d + summary_name, d + "summary.previous.json");
              std::ostringstream text;
              text << "# The whole input of the run (every entry, includes "
                      "expanded) of "
                   << program << " " << BuildInfo::version() << " read from "
                   << parameter_file << "\n";
              prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
              write_file_atomically(d + original_name, text.str());
            });
  }

  void RunContext::check_output_directory(const dealii::ParameterHandler &prm,
                                          const std::string &output_directory,
                                          const std::string &output_entry,
                                          const Fingerprint &input,
                                          MPI_Comm           comm)
  {
    on_root(comm,
            [&]()
            {
              std::error_code error;
              if (output_directory.empty())
                throw BadInput(output_entry + ": the name is empty");
              if (fs::exists(output_directory, error)
                  && !fs::is_directory(output_directory, error))
                throw BadInput(output_entry + " = '" + output_directory
                               + "' exists and is not a directory");
              holds_other_results(prm, output_directory, output_entry, input);
            });
  }

  void RunContext::declare_overwrite(dealii::ParameterHandler &prm)
  {
    prm.declare_entry(
      "Overwrite",
      "false",
      dealii::Patterns::Bool(),
      "A run refuses an output directory that holds the results of another "
      "input (its original.prm differs in an entry that defines the case, "
      "or a summary.json without original.prm). true: replace them (the "
      "earlier original.prm and summary.json are renamed *.previous.*, and "
      "the run starts afresh instead of resuming a checkpoint there).");
  }

  std::string RunContext::output_file(const std::string &name) const
  {
    return directory + "/" + name;
  }

  bool RunContext::is_root() const
  {
    return !dealii::Utilities::MPI::job_supports_mpi()
           || dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }

  void RunContext::write_summary(const Summary &figures) const
  {
    if (!is_root())
      return;
    Summary summary;
    summary.set("program", program_name);
    BuildInfo::fill_summary(summary);
    summary.set("mpi_ranks",
                static_cast<unsigned long>(
                  dealii::Utilities::MPI::job_supports_mpi()
                    ? dealii::Utilities::MPI::n_mpi_processes(comm)
                    : 1));
    summary.append(figures);
    summary.write(output_file("summary.json"));
  }
} // namespace slump
