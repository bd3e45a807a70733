#pragma once

// The resources a run will need, estimated before it starts (cells and
// degrees of freedom, or grains, and the memory they take), and the limit
// that refuses a run which would not fit in the machine's memory: an
// estimate above "Resources/Maximum memory fraction" of the physical
// memory is refused (exit code 2) naming the entry that drives it, before
// anything is allocated or written. Printed by --validate.

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace slump
{
  struct ResourceEstimate
  {
    /// What the run holds, e.g. ("cells", 4096), ("degrees of freedom",
    /// 41000), or ("grains", 2300).
    std::vector<std::pair<std::string, double>> counts;
    /// The estimated peak memory of the run (all ranks together).
    double bytes = 0.;
    /// The entries that set its size, "PATH = VALUE" ("Mesh refinement/
    /// Maximum level = 20"): named first in the message of a refused run.
    std::string driven_by;
  };

  /// The physical memory of this machine in bytes (the control group's
  /// limit when it is lower).
  double physical_memory_bytes();

  /// "3.2 GiB".
  std::string format_bytes(double bytes);

  /// One line per count and one for the memory.
  void print_estimate(std::ostream &out, const ResourceEstimate &estimate);

  /// "Resources/Maximum memory fraction".
  class ResourceLimits
  {
  public:
    double memory_fraction = 0.8;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);

    /// Throws BadInput when @p estimate needs more than the fraction of
    /// @p machine_bytes (default: this machine's physical memory).
    void check(const ResourceEstimate &estimate,
               double                  machine_bytes = 0.) const;
  };
} // namespace slump
