#include <deal.II/base/exceptions.h>

#include <slump/common/application.h>

#include <mpi.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <utility>

namespace slump
{
  std::string describe_exception(const std::exception &e)
  {
    std::string text;
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
    {
      std::ostringstream info;
      d->print_info(info);
      text = info.str();
    }
    else
      text = e.what();
    // One line: collapse whitespace runs, strip deal.II's angle brackets
    // around the line number and the file name.
    text = std::regex_replace(text, std::regex("\\s+"), " ");
    text = std::regex_replace(text, std::regex("^ +| +$"), "");
    return text;
  }

  CommandLine CommandLine::parse(int                             argc,
                                 char                          **argv,
                                 const std::vector<std::string> &valued,
                                 const std::vector<std::string> &known_flags)
  {
    CommandLine cl;
    auto        takes_value = [&](const std::string &k)
    {
      return k == "print-parameters"
             || std::find(valued.begin(), valued.end(), k) != valued.end();
    };
    for (int i = 1; i < argc; ++i)
    {
      std::string a = argv[i];
      if (a == "-h" || a == "--help")
      {
        cl.help = true;
        continue;
      }
      if (a.rfind("--", 0) == 0)
      {
        std::string key       = a.substr(2), value;
        const auto  eq        = key.find('=');
        bool        has_value = eq != std::string::npos;
        if (has_value)
          value = key.substr(eq + 1), key = key.substr(0, eq);
        if (takes_value(key))
        {
          if (!has_value)
          {
            if (key == "print-parameters"
                && (i + 1 >= argc || argv[i + 1][0] == '-'
                    || std::string(argv[i + 1]).find(".prm")
                         != std::string::npos))
              value = "prm";
            else if (i + 1 < argc)
              value = argv[++i];
            else
              throw BadInput("option --" + key + " needs a value");
          }
          if (key == "print-parameters")
            cl.print_format = value;
          else
            cl.options[key] = value;
        }
        else
        {
          if (has_value)
            throw BadInput("option --" + key + " takes no value");
          if (std::find(known_flags.begin(), known_flags.end(), key)
              == known_flags.end())
            throw BadInput("unknown option --" + key + " (see --help)");
          cl.flags.push_back(key);
        }
        continue;
      }
      if (!cl.parameter_file.empty())
        throw BadInput("more than one parameter file given ('"
                       + cl.parameter_file + "' and '" + a + "')");
      cl.parameter_file = a;
    }
    return cl;
  }

  bool CommandLine::has_flag(const std::string &name) const
  {
    return std::find(flags.begin(), flags.end(), name) != flags.end();
  }

  namespace
  {
    // This process's rank in MPI_COMM_WORLD (0 without MPI) and the number
    // of ranks.
    std::pair<int, int> world_rank()
    {
      int initialized = 0, finalized = 0;
      MPI_Initialized(&initialized);
      MPI_Finalized(&finalized);
      if (!initialized || finalized)
        return {0, 1};
      int rank = 0, size = 1;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
      return {rank, size};
    }
  } // namespace

  int run_program(const std::string &program, const std::function<int()> &body)
  {
    // Bad input and a failed run are found by every rank together (the
    // checks are collective): rank 0 reports them, once. Any other error
    // may be one rank's own: each rank reports it.
    const auto [rank, size] = world_rank();
    auto report             = [&, rank = rank](const std::string &message)
    {
      if (rank == 0)
        std::cerr << program << ": error: " << message << std::endl;
    };
    try
    {
      return body();
    }
    catch (const BadInput &e)
    {
      report(locate_entry_message(e.what()));
      return exit_bad_input;
    }
    catch (const std::invalid_argument &e)
    {
      report(e.what());
      return exit_bad_input;
    }
    catch (const RunFailure &e)
    {
      report(e.what());
      return exit_failure;
    }
    catch (const std::exception &e)
    {
      std::cerr << program << ": error: "
                << (size > 1 ? "rank " + std::to_string(rank) + ": " : "")
                << describe_exception(e) << std::endl;
      return exit_failure;
    }
    catch (...)
    {
      std::cerr << program << ": error: unknown exception" << std::endl;
      return exit_failure;
    }
  }
} // namespace slump
