#include <slump/common/errors.h>
#include <slump/common/resources.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace slump
{
  double physical_memory_bytes()
  {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    double bytes = pages > 0 && size > 0 ? double(pages) * double(size) : 0.;
    // A control group's limit (cgroup v2), when it is lower.
    std::ifstream limit("/sys/fs/cgroup/memory.max");
    double        cgroup = 0.;
    if (limit >> cgroup && cgroup > 0. && (bytes == 0. || cgroup < bytes))
      bytes = cgroup;
    return bytes;
  }

  std::string format_bytes(const double bytes)
  {
    const char *units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double      v       = bytes;
    int         u       = 0;
    while (v >= 1024. && u < 6)
      v /= 1024., ++u;
    std::ostringstream s;
    if (v >= 1024.)
      s << std::setprecision(3) << bytes << " B";
    else
      s << std::setprecision(v < 10. ? 2 : 3) << v << " " << units[u];
    return s.str();
  }

  void print_estimate(std::ostream &out, const ResourceEstimate &estimate)
  {
    for (const auto &[name, count] : estimate.counts)
      out << "  " << name << ": " << std::setprecision(4) << count << "\n";
    out << "  memory (estimate): " << format_bytes(estimate.bytes) << " of "
        << format_bytes(physical_memory_bytes()) << "\n";
  }

  void ResourceLimits::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Resources");
    prm.declare_entry(
      "Maximum memory fraction",
      "0.8",
      dealii::Patterns::Double(0.),
      "A run whose estimated memory (printed by --validate) exceeds this "
      "fraction of the machine's physical memory is refused before it "
      "starts (exit code 2), instead of growing until the machine runs "
      "out of memory. Raise it (or lower the resolution) to run it.");
    prm.leave_subsection();
  }

  void ResourceLimits::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Resources");
    memory_fraction = prm.get_double("Maximum memory fraction");
    prm.leave_subsection();
    if (!(memory_fraction > 0.))
      throw BadInput("Resources/Maximum memory fraction = "
                     + std::to_string(memory_fraction) + ": must be > 0");
  }

  void ResourceLimits::check(const ResourceEstimate &estimate,
                             double                  machine_bytes) const
  {
    if (machine_bytes <= 0.)
      machine_bytes = physical_memory_bytes();
    if (machine_bytes <= 0.
        || !(estimate.bytes > memory_fraction * machine_bytes))
      return;
    std::ostringstream m;
    m << (estimate.driven_by.empty() ? "" : estimate.driven_by + ": ")
      << "the run would need about " << format_bytes(estimate.bytes) << " (";
    for (std::size_t i = 0; i < estimate.counts.size(); ++i)
      m << (i ? ", " : "") << std::setprecision(3) << estimate.counts[i].second
        << " " << estimate.counts[i].first;
    m << "), more than Resources/Maximum memory fraction = " << memory_fraction
      << " of this machine's " << format_bytes(machine_bytes)
      << ": lower the resolution"
      << (estimate.driven_by.empty() ? "" : " (" + estimate.driven_by + ")")
      << " or raise Resources/Maximum memory fraction";
    throw BadInput(m.str());
  }
} // namespace slump
