#pragma once

// The continuum driver of slump-fem, shaped like deal.II's step-32 or
// Lethe's solvers: one time-stepping problem for every case (a
// ContinuumCase plugin chosen by "Problem": the single-phase verification
// flows, the two-phase column collapse). run() is the list of its steps:
//
//   set_up()                      output, coarse mesh, boundary conditions
//   for each refinement cycle:
//     initialise_or_resume()      a fresh flow solver; the case's initial
//                                 state, or the last checkpoint
//     steady: solve_steady()
//     else, until the end time, a stop of the case or a signal:
//       do_time_step()            dt from the CFL condition, one BDF2 step
//                                 of the flow (BDF1 first), the case's
//                                 fields moved along
//       record_measurements()     a row of time_series.csv, progress
//       write_fields_if_due()     VTU/PVD
//       adapt_mesh_if_due()       the case's criterion, every vector moved
//       checkpoint_if_due()       every N steps, and on SIGINT/SIGTERM
//                                 (then exit code 4)
//   finish()                      final fields and outputs, summary.json
//
// Exit paths: bad parameters throw slump::BadInput (exit 2) before anything
// is computed; divergence or a solver failure throws slump::RunFailure
// (exit 3) and no summary.json is written.

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>

#include <slump/common/fingerprint.h>
#include <slump/common/parameter_file.h>
#include <slump/common/resources.h>
#include <slump/common/run_context.h>
#include <slump/common/run_io.h>
#include <slump/common/signal_guard.h>
#include <slump/fem/boundary_conditions.h>
#include <slump/fem/continuum_case.h>
#include <slump/fem/continuum_checkpoint.h>
#include <slump/fem/equations.h>
#include <slump/fem/linear_solver.h>
#include <slump/fem/navier_stokes.h>
#include <slump/fem/nonlinear_solver_parameters.h>
#include <slump/fem/output.h>
#include <slump/fem/time_stepping.h>

#include <memory>
#include <optional>
#include <string>

namespace slump::fem
{
  /// The top-level entries "Problem" and "Dimension" of a parameter file
  /// (the defaults when they are absent or the file cannot be read: the
  /// full parse then reports).
  struct ProblemSelection
  {
    std::string  problem   = "single phase";
    unsigned int dimension = 2;

    static ProblemSelection read(const std::string &parameter_file);
  };

  /// Subsection "Output", the part every case has.
  struct RunOutputParameters
  {
    std::string directory      = "output-fem";
    bool        write_fields   = true;
    double      field_interval = 0.; // simulated time; 0: initial and final

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  template <int dim> class ContinuumProblem
  {
  public:
    /// Every entry of a run of the case @p case_name: the driver's, then
    /// the case's (which may change the defaults of the driver's).
    static void declare_parameters(dealii::ParameterHandler &prm,
                                   const std::string        &case_name);

    /// Entries slump-fem no longer reads, with their replacements.
    static const slump::RemovedEntries &removed_entries();

    /// Read the driver's entries, make the case "Problem" names and let it
    /// read its own (BadInput naming the entry on a bad value).
    explicit ContinuumProblem(dealii::ParameterHandler &prm);
    ~ContinuumProblem();

    const std::string &output_directory() const
    {
      return output.directory;
    }

    /// The input's fingerprint: every entry of @p prm but the run-control
    /// ones (output, checkpoint, resources, the case's own): what a
    /// checkpoint and the output directory's original.prm are compared
    /// with.
    slump::Fingerprint fingerprint(const dealii::ParameterHandler &prm) const;

    /// Cells, unknowns and memory of the run at its finest mesh.
    slump::ResourceEstimate estimate_resources() const;

    /// Throws BadInput when the estimate exceeds Resources/Maximum memory
    /// fraction of the machine's memory.
    void check_resources() const;

    /// Run (or resume) the case; returns the exit code (0, or
    /// slump::exit_interrupted after SIGINT/SIGTERM).
    int run(const slump::RunContext &context);

    // ---- what a case sees of the driver --------------------------------
    dealii::parallel::distributed::Triangulation<dim> &get_triangulation()
    {
      return triangulation;
    }
    NavierStokesSolver<dim> &get_flow()
    {
      return *flow;
    }
    const NavierStokesSolver<dim> &get_flow() const
    {
      return *flow;
    }
    dealii::TimerOutput &get_timer()
    {
      return timer;
    }
    dealii::ConditionalOStream &log()
    {
      return pcout;
    }
    const Equations<dim> &get_equations() const
    {
      return equations;
    }
    const TimeSteppingParameters &get_time_stepping() const
    {
      return time_stepping;
    }
    const slump::RunContext &run_context() const
    {
      return *context;
    }
    double time() const
    {
      return state.time;
    }
    unsigned long step_number() const
    {
      return state.step;
    }
    /// The size of the last time step.
    double time_step() const
    {
      return state.dt_old;
    }
    bool resumed() const
    {
      return resumed_run;
    }

  private:
    void set_up();
    void initialise_or_resume(unsigned int cycle);
    void open_series();
    void solve_steady();
    bool at_end() const;
    void do_time_step();
    void account(const NonlinearSolveStatistics &s);
    void record_measurements(const NonlinearSolveStatistics *s);
    void write_fields();
    void write_fields_if_due();
    void adapt_mesh_if_due();
    bool can_checkpoint() const;
    void write_checkpoint();
    void checkpoint_if_due();
    bool interrupted();
    std::optional<std::string> stop_reason() const;
    void                       finish();
    void                       fill_summary(slump::Summary &summary) const;
    slump::Fingerprint         fingerprint() const;

    MPI_Comm                   comm;
    dealii::ConditionalOStream pcout;
    dealii::TimerOutput        timer;
    dealii::Timer              wall;

    std::string                         case_name;
    std::unique_ptr<ContinuumCase<dim>> problem_case;
    Equations<dim>                      equations;
    BoundaryConditions<dim>             boundary;
    TimeSteppingParameters              time_stepping;
    NonlinearSolverParameters           nonlinear;
    LinearSolverParameters              linear;
    CheckpointParameters                checkpoint_parameters;
    RunOutputParameters                 output;
    slump::ResourceLimits               limits;
    std::vector<std::string>            outside_fingerprint;

    const slump::RunContext                          *context = nullptr;
    dealii::parallel::distributed::Triangulation<dim> triangulation;
    std::unique_ptr<NavierStokesSolver<dim>>          flow;
    std::unique_ptr<FieldWriter<dim>>                 fields;
    std::unique_ptr<ContinuumCheckpoint<dim>>         checkpoint;
    std::unique_ptr<slump::SignalGuard>               signals;
    std::unique_ptr<slump::ProgressReporter>          progress;
    slump::CsvWriter                                  series, iterations;

    RunState                 state;
    unsigned int             cycle                   = 0;
    unsigned long            steps_of_earlier_cycles = 0;
    bool                     resumed_run             = false;
    std::string              end_reason              = "end time";
    NonlinearSolveStatistics last_step;
    double                   last_velocity_change = 0., last_max_velocity = 0.;
    double final_max_velocity = 0., final_energy = 0., final_wall_time = 0.;
  };
} // namespace slump::fem
