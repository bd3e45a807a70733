#pragma once

// The error types and exit codes of every slump executable. Libraries throw
// these; the executables' main() (run_program() in application.h) turns
// them into a one-line reason on standard error and the exit code.

#include <stdexcept>
#include <string>

namespace slump
{
  /// Exit codes of every slump executable.
  enum ExitCode : int
  {
    exit_success     = 0,
    exit_bad_input   = 2, // bad command line, .prm file or parameter value
    exit_failure     = 3, // divergence, solver failure, I/O error
    exit_interrupted = 4, // SIGINT/SIGTERM (a checkpoint was written)
  };

  /// Bad input (a .prm entry, a command-line flag, a checkpoint or a
  /// prepared state that does not match the input): exit code 2.
  struct BadInput : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  /// A run that diverged or whose solver failed: exit code 3.
  struct RunFailure : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  /// One-line description of a deal.II or standard exception.
  std::string describe_exception(const std::exception &e);

  /// Run @p check, turning an exception of the argument checks ("ENTRY =
  /// VALUE: expectation", checks.h, or a parameter class's own) into a
  /// BadInput that names the entry by its path ("SECTION/ENTRY = VALUE:
  /// expectation").
  template <typename F>
  void check_entries_of(const std::string &section, F &&check)
  {
    try
    {
      check();
    }
    catch (const BadInput &)
    {
      throw;
    }
    catch (const std::exception &e)
    {
      throw BadInput(section + "/" + e.what());
    }
  }
} // namespace slump
