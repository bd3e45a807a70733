// slump-fem: the continuum solver. Reads a .prm file, runs the case its
// "Problem" entry names (serially or under mpirun) and writes its output
// directory; see doc/fem.md, doc/column.md and doc/code_map.md.

#include <deal.II/base/mpi.h>

#include <slump/common/application.h>
#include <slump/common/build_info.h>
#include <slump/common/run_context.h>
#include <slump/fem/continuum_problem.h>

#include <iostream>

namespace
{
  void print_help()
  {
    std::cout
      << "Usage: slump-fem [--print-parameters [prm|short|json|xml|latex|"
         "markdown]] FILE.prm\n"
         "       slump-fem --validate FILE.prm\n"
         "       mpirun -np N slump-fem FILE.prm\n\n"
         "Incompressible Navier-Stokes with the regularised cohesive mu(I)\n"
         "rheology (Taylor-Hood Q2-Q1, BDF2, Picard/Newton, MUMPS or\n"
         "FGMRES-AMG). The entry 'Problem' of the parameter file selects the\n"
         "case: 'single phase' (the default: a box mesh, boundary conditions\n"
         "by id, one material, steady or transient) or 'column collapse'\n"
         "(the two-phase granular column, doc/column.md); 'Dimension' the\n"
         "space dimension.\n\n"
         "  --print-parameters FORMAT  every parameter of the case with its\n"
         "                             default and documentation (give the\n"
         "                             file for its case and dimension)\n"
         "  --validate                 check the file (every entry, the\n"
         "                             output directory) and print the\n"
         "                             estimated cells, unknowns and memory;\n"
         "                             exit 0 or 2, nothing written\n"
         "  --version                  the version, build type, compiler and\n"
         "                             instruction sets of this build\n"
         "  --help                     this text\n"
         "Exit codes: 0 success, 2 bad input, 3 divergence / solver failure,\n"
         "4 interrupted (a checkpoint is written first; running the same\n"
         "file again resumes).\n";
  }

  template <int dim> int run(const slump::CommandLine &cl, const bool root)
  {
    using Problem = slump::fem::ContinuumProblem<dim>;
    const auto selection
      = cl.parameter_file.empty()
          ? slump::fem::ProblemSelection()
          : slump::fem::ProblemSelection::read(cl.parameter_file);
    dealii::ParameterHandler prm;
    Problem::declare_parameters(prm, selection.problem);
    if (!cl.print_format.empty())
    {
      if (root)
        slump::print_parameters(prm, cl.print_format, std::cout);
      return 0;
    }
    if (cl.parameter_file.empty())
      throw slump::BadInput("no parameter file given (see --help)");
    slump::parse_parameter_file(prm,
                                cl.parameter_file,
                                Problem::removed_entries());
    Problem problem(prm);
    if (cl.has_flag("validate"))
    {
      slump::RunContext::check_output_directory(prm,
                                                problem.output_directory(),
                                                "Output/Directory",
                                                problem.fingerprint(prm),
                                                MPI_COMM_WORLD);
      const auto estimate = problem.estimate_resources();
      if (root)
      {
        std::cout << cl.parameter_file << ": " << selection.problem << ", "
                  << dim << "-D\n";
        slump::print_estimate(std::cout, estimate);
      }
      problem.check_resources();
      if (root)
        std::cout << cl.parameter_file << ": valid\n";
      return 0;
    }
    problem.check_resources();
    const slump::RunContext context("slump-fem",
                                    cl.parameter_file,
                                    prm,
                                    problem.output_directory(),
                                    "Output/Directory",
                                    problem.fingerprint(prm),
                                    MPI_COMM_WORLD);
    return problem.run(context);
  }
} // namespace

int
main(int argc, char **argv)
{
  // One thread per MPI rank: TBB threads would compete with the ranks on a
  // small machine.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               root
    = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  return slump::run_program(
    "slump-fem",
    [&]()
    {
      const auto cl
        = slump::CommandLine::parse(argc, argv, {}, {"validate", "version"});
      if (cl.help || cl.has_flag("version"))
      {
        if (root && cl.help)
          print_help();
        else if (root)
          slump::BuildInfo::print(std::cout, "slump-fem");
        return 0;
      }
      if (!cl.parameter_file.empty())
        slump::check_parameter_file(cl.parameter_file);
      const unsigned int dim
        = cl.parameter_file.empty()
            ? 2
            : slump::fem::ProblemSelection::read(cl.parameter_file).dimension;
      return dim == 3 ? run<3>(cl, root) : run<2>(cl, root);
    });
}
