#pragma once

// The thin face shared by slump's executables: command-line handling
// (--help, --print-parameters FORMAT, a .prm file) and a main() wrapper that
// turns every exception into a one-line reason on standard error and a
// non-zero exit (errors.h). Parameter files: parameter_file.h.

#include <slump/common/errors.h>
#include <slump/common/parameter_file.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace slump
{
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
} // namespace slump
