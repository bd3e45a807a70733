#pragma once

// What a slump executable is: the version (git describe of the source tree
// when the build was configured, or the project's version outside a git
// checkout), the build type, the compiler and the instruction sets the
// compiled code may use. Printed by --version and written into every
// summary.json, so that each result names the program that produced it.

#include <slump/common/summary_json.h>

#include <ostream>
#include <string>
#include <vector>

namespace slump
{
  struct BuildInfo
  {
    /// "0.1.0 (git a8cef32-dirty)", or "0.1.0" outside a git checkout.
    static std::string version();
    /// CMAKE_BUILD_TYPE: Release, Debug, ...
    static std::string build_type();
    /// "GNU 12.2.0".
    static std::string compiler();
    /// The vector instruction sets the compiler was allowed to use for the
    /// code in general ("SSE2" for a portable x86-64 build).
    static std::string instruction_sets();

    /// The --version text: "PROGRAM VERSION", then one line each for the
    /// build type, the compiler, the instruction sets and @p extra lines
    /// (e.g. the kernels a solver has). The same for every run of one
    /// build (the study driver keeps it with its results).
    static void print(std::ostream                   &out,
                      const std::string              &program,
                      const std::vector<std::string> &extra = {});

    /// "version", "build_type", "compiler", "instruction_sets" in @p s.
    static void fill_summary(Summary &s);
  };
} // namespace slump
