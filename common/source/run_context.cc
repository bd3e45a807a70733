#include <deal.II/base/mpi.h>

#include <slump/common/run_context.h>
#include <slump/common/run_io.h>

namespace slump
{
  RunContext::RunContext(const std::string              &program,
                         const std::string              &parameter_file,
                         const dealii::ParameterHandler &parameters,
                         const std::string              &output_directory,
                         const std::string              &output_entry,
                         MPI_Comm                        comm)
      : program_name(program)
      , file(parameter_file)
      , directory(output_directory)
      , prm(parameters)
      , comm(comm)
  {
    prepare_output_directory(directory, output_entry, comm);
  }

  std::string RunContext::output_file(const std::string &name) const
  {
    return directory + "/" + name;
  }

  bool RunContext::is_root() const
  {
    return !dealii::Utilities::MPI::job_supports_mpi()
           || dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }

  void RunContext::write_summary(const Summary &figures) const
  {
    if (!is_root())
      return;
    Summary summary;
    summary.set("program", program_name);
    summary.append(figures);
    summary.write(output_file("summary.json"));
  }
} // namespace slump
