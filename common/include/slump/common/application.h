#pragma once

// The thin face shared by slump's executables: command-line handling
// (--help, --print-parameters FORMAT, a .prm file), parsing a parameter file
// with one-line error messages that name the file, the line and the entry,
// and a main() wrapper that turns every exception into a one-line reason on
// standard error and a non-zero exit.

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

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

  /// Bad input (a .prm entry, a command-line flag): exit code 2.
  struct BadInput : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  /// A run that diverged or whose solver failed: exit code 3.
  struct RunFailure : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  /// Parse `file_name` into prm. Throws BadInput with a one-line message
  /// ("FILE:LINE: ...") for a missing file, an undeclared entry, a value of
  /// the wrong type or a malformed line. Entries not in the file keep their
  /// defaults.
  void parse_parameter_file(dealii::ParameterHandler &prm,
                            const std::string        &file_name);

  /// "FILE:LINE" of the `set` line that gave the entry `path` ("Section/
  /// Subsection/Entry") its value in the files read by the last
  /// parse_parameter_file() (includes followed; the last `set` wins, as in
  /// ParameterHandler), or "" when the entry kept its default. A BadInput
  /// thrown after parsing whose message starts with such a path ("Output/
  /// Directory: must not be empty") is reported by run_program() with this
  /// location in front, like the parse errors.
  std::string entry_location(const std::string &path);

  /// `message` with "FILE:LINE: " in front when it starts with the path of
  /// an entry set in the parsed file (the longest such path), else as is.
  std::string locate_entry_message(const std::string &message);

  /// Write all parameters with their defaults and documentation in `format`:
  /// prm, json, xml, markdown (deal.II's ShortPRM without docs for
  /// "short"), or latex.
  void print_parameters(const dealii::ParameterHandler &prm,
                        const std::string              &format,
                        std::ostream                   &out);

  /// The usual command line: `NAME [options] [FILE.prm]`.
  struct CommandLine
  {
    std::string                        parameter_file;
    bool                               help = false;
    std::string                        print_format; // empty: do not print
    std::map<std::string, std::string> options;      // --key=value, --key value
    std::vector<std::string>           flags;        // --flag (no value)

    /// Parse argv. Options that take a value are listed in `valued`;
    /// any other --word is a flag. Throws BadInput for an unknown option
    /// when `known` is not empty and the option is not in it.
    static CommandLine parse(int                             argc,
                             char                          **argv,
                             const std::vector<std::string> &valued,
                             const std::vector<std::string> &known_flags = {});

    bool has_flag(const std::string &name) const;
  };

  /// Run `body` and map exceptions to exit codes, printing
  /// "PROGRAM: error: MESSAGE" on standard error.
  int run_program(const std::string &program, const std::function<int()> &body);

  /// One-line description of a deal.II or standard exception.
  std::string describe_exception(const std::exception &e);
} // namespace slump
