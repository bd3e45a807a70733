#pragma once

// The incompressible Navier-Stokes solver of the continuum side:
//
//   rho (du/dt + u.grad u) = -grad p + div(2 eta D(u)) + rho g + f,
//   div u = 0,
//
// with eta(gamma_dot, p) from a MaterialModel, on Taylor-Hood Q2-Q1
// elements (inf-sup stable), velocity and pressure solved together
// (monolithic, no projection), the viscous term implicit in its full tensor
// form 2 eta D(u) : D(v). Weak form, for all test functions (v, q):
//
//   (rho du/dt, v) + (rho u.grad u, v) + (2 eta D(u), D(v)) - (p, div v)
//     - (q, div u) = (rho g + f, v) - <p_0 n, v>_open.
//
// The class is driven by ContinuumProblem (continuum_problem.h) for every
// case: setup_dofs(), the initial state, then per step extrapolate(),
// solve() and advance(). The solution and the two BDF history vectors are
// members exposed through history_vectors(), so that mesh adaptation and
// checkpoints can transfer all of them
// (parallel::distributed::SolutionTransfer) and call setup_dofs() again.

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <slump/fem/anderson_acceleration.h>
#include <slump/fem/boundary_conditions.h>
#include <slump/fem/equations.h>
#include <slump/fem/linear_solver.h>
#include <slump/fem/material_model.h>
#include <slump/fem/navier_stokes_cell_data.h>
#include <slump/fem/nonlinear_solver_parameters.h>
#include <slump/fem/primal_dual_stress.h>
#include <slump/fem/time_stepping.h>
#include <slump/fem/types.h>

#include <functional>
#include <string>
#include <vector>

namespace slump::fem
{
  /// One nonlinear iteration, for the residual history.
  struct NonlinearIterationRecord
  {
    unsigned int iteration = 0;
    double       residual  = 0.; // |R| before the update
    /// |R| of the momentum and continuity blocks.
    double momentum_residual   = 0.;
    double continuity_residual = 0.;
    /// |D^-1 R|: the Jacobi-scaled residual (a velocity).
    double scaled_residual = 0.;
    /// Earlier corrections mixed in by Anderson acceleration.
    unsigned int anderson_columns  = 0;
    bool         newton            = false;
    double       step_length       = 1.; // line-search alpha
    unsigned int linear_iterations = 0;
    double       linear_tolerance  = 0.;    // relative to |R|
    bool         rebuilt           = false; // preconditioner (re)built
    double       linear_setup_s    = 0.;
    double       linear_solve_s    = 0.;
  };

  struct NonlinearSolveStatistics
  {
    bool                                  converged            = false;
    unsigned int                          nonlinear_iterations = 0;
    unsigned int                          linear_iterations    = 0;
    double                                initial_residual     = 0.;
    double                                final_residual       = 0.;
    double                                assembly_time        = 0.;
    double                                solve_time           = 0.;
    std::vector<NonlinearIterationRecord> history;
  };

  template <int dim> class NavierStokesSolver
  {
  public:
    NavierStokesSolver(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const MaterialModel<dim>                                &material,
      const BoundaryConditions<dim>                           &boundary,
      const Equations<dim>                                    &equations,
      const NonlinearSolverParameters                         &nonlinear,
      const LinearSolverParameters                            &linear,
      dealii::TimerOutput                                     &timer);

    /// Releases the factorisation before the matrix it refers to.
    ~NavierStokesSolver();

    /// Distribute the degrees of freedom, build the constraints at time t,
    /// the sparsity patterns and the vectors (keeping nothing).
    void setup_dofs(double time = 0.);

    /// Interpolate velocity and pressure (dim + 1 components) into the
    /// solution and both history vectors.
    void set_initial_state(const dealii::Function<dim> &initial);

    /// Solve the nonlinear equations of the step ending at td.time, from the
    /// initial guess in the solution (extrapolate() for a time step).
    /// The result stays in solution(); the history is unchanged.
    NonlinearSolveStatistics solve(const TimeDiscretisation &td);

    /// u* = u^n + (dt/dt_old)(u^n - u^(n-1)) as initial guess of the step,
    /// with the Dirichlet values of time t imposed.
    void extrapolate(double dt, double dt_old, double time);

    /// Shift the history: u^(n-1) <- u^n <- u^(n+1).
    void advance();

    /// CFL time step: CFL min_K h_K / (2 max_K |u|) (Q2 node spacing h/2),
    /// +infinity at rest.
    double cfl_time_step(double cfl) const;

    /// max |u| over the velocity degrees of freedom.
    double max_velocity() const;
    /// |u^(n+1) - u^n|_inf over the velocity degrees of freedom.
    double max_velocity_change() const;
    /// 1/2 int rho |u|^2 and the domain's measure.
    double kinetic_energy() const;

    /// Subtract the mean of p (when no open boundary fixes its level).
    void normalise_pressure();

    const dealii::DoFHandler<dim> &get_dof_handler() const
    {
      return dof_handler;
    }
    const dealii::Mapping<dim> &get_mapping() const
    {
      return mapping;
    }
    const dealii::FESystem<dim> &get_fe() const
    {
      return fe;
    }
    const VectorType &solution() const
    {
      return current;
    }
    const MaterialModel<dim> &material_model() const
    {
      return material;
    }
    /// Solution, u^n, u^(n-1) (ghosted), for solution transfer.
    std::vector<VectorType *> history_vectors()
    {
      return {&current, &old, &old_old};
    }
    bool pressure_is_pinned() const
    {
      return pressure_pinned;
    }
    dealii::types::global_dof_index n_dofs() const
    {
      return dof_handler.n_dofs();
    }
    /// The direct solver's analyses and factorisations since construction.
    DirectSolver::Statistics direct_statistics() const
    {
      return linear_solver.direct_statistics();
    }

    /// Two-phase hook: fills MaterialInputs::phase at the points
    /// of a quadrature on a cell before every material evaluation of the
    /// assembly and of kinetic_energy(). Unset: phase = 1 everywhere.
    using PhaseEvaluator = std::function<
      void(const typename dealii::DoFHandler<dim>::active_cell_iterator &,
           const dealii::Quadrature<dim> &,
           std::vector<double> &)>;
    void set_phase_evaluator(PhaseEvaluator evaluator)
    {
      phase_evaluator = std::move(evaluator);
    }

  private:
    enum class Linearisation
    {
      residual_only,
      picard,
      newton,
      primal_dual
    };

    /// Assemble the residual R(U) and the load vector, keeping the state
    /// and the material at every quadrature point (the linearisation point
    /// of the next assemble_matrix()); returns |R| with constrained entries
    /// zero; sets load_norm, and the Jacobi-scaled norms scaled_residual_norm
    /// and scaled_load_norm (D the diagonal of the Picard operator there).
    double assemble_residual(const VectorType &U, const TimeDiscretisation &td);

    /// |D^-1 v| over the entries with a diagonal (the constrained ones have
    /// none), D = residual_diagonal.
    double jacobi_scaled_norm(const VectorType &v) const;

    /// The matrix of the linearisation at the state of the last
    /// assemble_residual() (and the Schur-complement matrices for FGMRES).
    void assemble_matrix(const TimeDiscretisation &td,
                         Linearisation             linearisation);

    /// One linear solve J dU = R(U) of nonlinear iteration @p k into
    /// update, recorded in @p record and @p stats.
    void solve_linearisation(const TimeDiscretisation &td,
                             unsigned int              k,
                             bool                      use_newton,
                             double                    residual,
                             double                    tolerance,
                             double                   &previous_residual,
                             double                   &previous_forcing,
                             NonlinearIterationRecord &record,
                             NonlinearSolveStatistics &stats);

    /// current += alpha update (alpha = 1, or by backtracking when
    /// @p line_search), and the residual there.
    double apply_update(const TimeDiscretisation         &td,
                        bool                              line_search,
                        double                            residual,
                        VectorType                       &base,
                        VectorType                       &trial,
                        NonlinearIterationRecord         &record,
                        dealii::Timer                    &assembly_timer,
                        AndersonAcceleration<VectorType> *anderson);

    /// The residual history (when verbose), and RunFailure for a solve that
    /// did not converge (when asked) or a velocity that diverged.
    void check_nonlinear_solve(const NonlinearSolveStatistics &stats,
                               const TimeDiscretisation       &td,
                               double                          tolerance) const;

    /// The prescribed normal stress -p_0 n on the open faces of @p cell,
    /// added to its residual and load.
    void add_open_boundary_traction(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
      double                                                        time,
      dealii::FEFaceValues<dim> &fe_face_values,
      dealii::Vector<double>    &local_rhs,
      dealii::Vector<double>    &local_load) const;

    /// The weak Dirichlet term of the pressure Laplacian on the open faces
    /// of @p cell (mean 1/rho = inv_rho / volume).
    void add_open_boundary_penalty(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
      double                                                        inv_rho,
      double                                                        volume,
      dealii::FEFaceValues<dim>  &fe_face_values,
      dealii::FullMatrix<double> &local_laplace) const;

    void make_constraints(double time);

    MPI_Comm                                                 comm;
    const dealii::parallel::distributed::Triangulation<dim> &triangulation;
    const MaterialModel<dim>                                &material;
    const BoundaryConditions<dim>                           &boundary;
    const Equations<dim>                                    &equations;
    const NonlinearSolverParameters                          nonlinear;
    /// The SPD safety factor in use (auto resolved by the linear solver).
    double                     spd_safety = 0.9;
    LinearSolver               linear_solver;
    dealii::TimerOutput       &timer;
    dealii::ConditionalOStream pcout;

    const dealii::FESystem<dim>   fe;
    dealii::DoFHandler<dim>       dof_handler;
    const dealii::MappingQ1<dim>  mapping;
    const dealii::QGauss<dim>     quadrature;
    const dealii::QGauss<dim - 1> face_quadrature;

    std::vector<dealii::IndexSet> owned_partitioning, relevant_partitioning;
    dealii::IndexSet              owned_dofs, relevant_dofs;
    dealii::IndexSet              owned_pressure_dofs, owned_velocity_dofs;
    /// Whether each locally owned entry of the solution's blocks (in
    /// their storage order) is a pressure DoF: the block norms of the
    /// residual in one pass.
    std::vector<bool>                 local_pressure_mask;
    dealii::AffineConstraints<double> constraints, zero_constraints;
    bool                              pressure_pinned = false;
    dealii::types::global_dof_index   pinned_dof      = 0;

    MatrixType system_matrix, pressure_mass, pressure_laplace;
    VectorType current, old, old_old; // ghosted
    VectorType system_rhs, update;    // owned
    /// The load (rho g + f, v) + <traction, v>: the scale of the residual.
    VectorType load_vector;
    double     load_norm = 0.;
    /// The diagonal D of the Picard operator at the last residual's state
    /// (rho a0 |N_a|^2 + eta (|grad N_a|^2 + (d_c N_a)^2) for the velocity,
    /// sum |M_a| / h for the pressure), and |D^-1 R|, |D^-1 L| there.
    VectorType     residual_diagonal;
    double         scaled_residual_norm = 0., scaled_load_norm = 0.;
    VectorType     evaluation_point; // ghosted (line search)
    PhaseEvaluator phase_evaluator;  // empty: single phase

    /// Tabulated shape data, per-cell data of the mesh, and the quadrature
    /// state of the last residual evaluation (navier_stokes_cell_data.h).
    const TaylorHoodReference<dim> reference;
    CellAssemblyData<dim>          cell_data;
    QuadratureState<dim>           state;
    /// The stress directions of the primal-dual iteration (within a time
    /// step).
    PrimalDualStress<dim> dual_stress;
  };
} // namespace slump::fem
