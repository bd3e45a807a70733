// slump-dem: contact dynamics (Moreau-Jean, NSGS) of 2-D rigid disks, driven
// by a .prm file: reads it, runs the case its entry "Case" names (cases.h)
// and reports.

#include <slump/common/application.h>
#include <slump/common/build_info.h>
#include <slump/common/run_context.h>

#include <slump/dem/cases.h>
#include <slump/dem/nsgs_kernels.h>
#include <slump/dem/run_parameters.h>

#include <iostream>

namespace
{
  void print_help()
  {
    std::cout
      << "Usage: slump-dem [options] FILE.prm\n\n"
         "Non-smooth contact dynamics (Moreau-Jean theta-method, NSGS) of\n"
         "frictional, cohesive, polydisperse 2-D disks and walls. Cases\n"
         "(entry 'Case'): 'rain box' (disks rain into a box) and 'column'\n"
         "(the column experiment: rain, trim, cohesion, release, slump).\n"
         "Writes to the output directory of the .prm: steps.csv (per-step\n"
         "figures), particles.pvd and contacts.pvd (VTU for ParaView),\n"
         "checkpoint.bin, original.prm (the whole input) and summary.json.\n\n"
         "Options:\n"
         "  --print-parameters [prm|short|json|xml|latex|markdown]\n"
         "                    print every parameter with its default and\n"
         "                    documentation\n"
         "  --validate        check the file (every entry, the output\n"
         "                    directory) and print the estimated grains and\n"
         "                    memory; exit 0 or 2, nothing written\n"
         "  --version         the version, build type, compiler, instruction\n"
         "                    sets and NSGS kernels of this build\n"
         "  --help            this text\n"
         "Exit codes: 0 success, 2 bad input, 3 failure, 4 interrupted.\n";
  }

  void print_version()
  {
    std::string kernels;
    for (const auto k : slump::dem::built_kernels())
      kernels += (kernels.empty() ? "" : ", ") + slump::dem::kernel_name(k);
    slump::BuildInfo::print(std::cout,
                            "slump-dem",
                            {"NSGS kernels built: " + kernels});
  }
} // namespace

int
main(int argc, char **argv)
{
  return slump::run_program(
    "slump-dem",
    [&]()
    {
      const auto cl
        = slump::CommandLine::parse(argc, argv, {}, {"validate", "version"});
      if (cl.help)
      {
        print_help();
        return 0;
      }
      if (cl.has_flag("version"))
      {
        print_version();
        return 0;
      }
      dealii::ParameterHandler prm;
      slump::dem::declare_parameters(prm);
      if (!cl.print_format.empty())
      {
        slump::print_parameters(prm, cl.print_format, std::cout);
        return 0;
      }
      if (cl.parameter_file.empty())
        throw slump::BadInput("no parameter file given (see --help)");
      slump::parse_parameter_file(prm, cl.parameter_file);
      slump::dem::RunParameters parameters;
      slump::ResourceLimits     limits;
      try
      {
        parameters.parse_parameters(prm);
        limits.parse_parameters(prm);
      }
      catch (const std::invalid_argument &e)
      {
        throw slump::BadInput(e.what());
      }
      const auto estimate = slump::dem::check_case(prm, parameters);
      const auto input    = slump::dem::fingerprint(prm);
      if (cl.has_flag("validate"))
      {
        slump::RunContext::check_output_directory(prm,
                                                  parameters.output.directory,
                                                  "Output/Directory",
                                                  input);
        std::cout << cl.parameter_file << ": " << parameters.case_name << "\n";
        slump::print_estimate(std::cout, estimate);
        limits.check(estimate);
        std::cout << cl.parameter_file << ": valid\n";
        return 0;
      }
      limits.check(estimate);
      const slump::RunContext context("slump-dem",
                                      cl.parameter_file,
                                      prm,
                                      parameters.output.directory,
                                      "Output/Directory",
                                      input);
      return slump::dem::run_case(prm, parameters, context, std::cout);
    });
}
