#pragma once

// The Python scripts a run calls at its end (the PNG of the final state):
// found next to the executable in the build or install tree, never through
// a path compiled in or a shell.

#include <string>
#include <vector>

namespace slump
{
  /// The path of the script @p name that slump installs with its
  /// executables: share/slump/NAME one level above the running
  /// executable's directory (build/fem/slump-fem -> build/share/slump,
  /// PREFIX/bin/slump-fem -> PREFIX/share/slump). Empty when it is not
  /// there.
  std::string find_installed_script(const std::string &name);

  /// Run @p arguments[0] with the other arguments, without a shell (no
  /// word splitting or expansion of user-supplied paths), its standard
  /// output discarded; returns its exit status (-1 if it could not be
  /// started or was killed).
  int run_without_shell(const std::vector<std::string> &arguments);

  /// Run `python SCRIPT DIRECTORY`, @p script the name of an installed
  /// script or a path (with a '/'), without a shell; a warning naming it on
  /// standard error when it is missing or fails (a plot never fails a run).
  void run_plot_script(const std::string &program,
                       const std::string &python,
                       const std::string &script,
                       const std::string &directory);
} // namespace slump
