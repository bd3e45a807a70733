// slump-theory: the stability-theory report (Eq. 3-5, 15-22) for the values
// of a .prm file and/or command-line flags, and a table over mu_s.

#include <slump/common/application.h>
#include <slump/common/build_info.h>
#include <slump/common/theory_report.h>

#include <iostream>
#include <map>
#include <utility>

namespace
{
  // Command-line flag -> (subsection, entry) of the parameter file.
  const std::map<std::string, std::pair<std::string, std::string>> flag_map = {
    {"mu_s", {"Material", "Static friction"}},
    {"l_c", {"Material", "Cohesive length"}},
    {"psi", {"Material", "Dilatancy angle"}},
    {"H0", {"Column", "Height"}},
    {"width", {"Column", "Free width"}},
    {"far_side", {"Column", "Far side"}},
    {"k", {"Discrete bridge", "Discrete slope"}},
    {"bond", {"Discrete bridge", "Bond number"}},
    {"phi", {"Discrete bridge", "Solid fraction"}},
    {"Zc", {"Discrete bridge", "Cohesive coordination"}},
    {"bridge_mu", {"Discrete bridge", "Friction"}},
    {"table_min", {"Table", "Minimum friction"}},
    {"table_max", {"Table", "Maximum friction"}},
    {"table_rows", {"Table", "Rows"}},
    {"map_max", {"Map", "Maximum cohesive length"}},
    {"map_rows", {"Map", "Rows"}},
  };

  void print_help()
  {
    std::cout
      << "Usage: slump-theory [FILE.prm] [--FLAG=VALUE ...] "
         "[--table|--map|--json]\n\n"
         "Prints the stability theory of a vertical cohesive column: the\n"
         "critical height H_c (Eq. 3) and rupture angle (Eq. 5), the wedge\n"
         "height H_0(alpha), the same wedge for the 2-D invariant yield law,\n"
         "the verdict for a finite column, the lines that bracket the\n"
         "continuum threshold (planar wedge and log spiral for both readings\n"
         "of the law, and with Davis's non-associated reduced strength), the\n"
         "rupture angles of Coulomb, Roscoe and Arthur, and the\n"
         "discrete-continuum bridge (Eq. 17, 21) with Rumpf-Richefeu\n"
         "(Eq. 18-22).\n\n"
         "Flags (each sets the .prm entry shown; flags override the file):\n";
    for (const auto &[flag, entry] : flag_map)
      std::cout << "  --" << flag << "=VALUE   " << entry.first << "/"
                << entry.second << "\n";
    std::cout
      << "  --table           print the CSV table over mu_s instead\n"
         "  --map             print the CSV of the stability-map lines\n"
         "                    H_c against l_c (Fig. 6) instead\n"
         "  --json            print every quantity as one JSON object\n"
         "  --validate        check the file and the flags (every entry);\n"
         "                    exit 0 or 2, nothing printed but the verdict\n"
         "  --version         the version, build type, compiler and\n"
         "                    instruction sets of this build\n"
         "  --print-parameters [prm|short|json|xml|latex|markdown]\n"
         "                    print every parameter with its default\n"
         "  --help            this text\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  return slump::run_program(
    "slump-theory",
    [&]()
    {
      std::vector<std::string> valued;
      for (const auto &f : flag_map)
        valued.push_back(f.first);
      const auto cl = slump::CommandLine::parse(
        argc, argv, valued, {"table", "json", "map", "validate", "version"});
      if (cl.help)
      {
        print_help();
        return 0;
      }
      if (cl.has_flag("version"))
      {
        slump::BuildInfo::print(std::cout, "slump-theory");
        return 0;
      }
      dealii::ParameterHandler prm;
      slump::TheoryReport::declare_parameters(prm);
      if (!cl.print_format.empty())
      {
        slump::print_parameters(prm, cl.print_format, std::cout);
        return 0;
      }
      if (!cl.parameter_file.empty())
        slump::parse_parameter_file(prm, cl.parameter_file);
      for (const auto &[flag, value] : cl.options)
      {
        const auto &[section, entry] = flag_map.at(flag);
        prm.enter_subsection(section);
        try
        {
          prm.set(entry, value);
        }
        catch (const std::exception &e)
        {
          throw slump::BadInput("--" + flag + "=" + value + " (" + section + "/"
                                + entry + "): " + slump::describe_exception(e));
        }
        prm.leave_subsection();
      }
      slump::TheoryReport report;
      report.parse_parameters(prm);
      if (cl.has_flag("validate"))
      {
        std::cout << (cl.parameter_file.empty() ? std::string("the flags")
                                                : cl.parameter_file)
                  << ": valid\n";
        return 0;
      }
      if (cl.has_flag("table"))
        report.write_table(std::cout);
      else if (cl.has_flag("map"))
        report.write_map(std::cout);
      else if (cl.has_flag("json"))
        report.write_json(std::cout);
      else
        report.write(std::cout);
      return 0;
    });
}
