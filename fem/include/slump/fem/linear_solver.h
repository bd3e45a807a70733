#pragma once

// Linear solvers of the Taylor-Hood saddle-point system
//   [ A  B^T ] [du]   [r_u]
//   [ B  0   ] [dp] = [r_p],   A = rho a0 M + C(u) + 2 eta D:D (+ Newton),
// selectable in the .prm:
//
//   direct  a sparse direct factorisation through Trilinos Amesos (MUMPS by
//           default; the system is one block).
//   fgmres  FGMRES, right-preconditioned by the block upper-triangular
//           P^-1 = [A B^T; 0 S]^-1 with S = -B A^-1 B^T approximated in the
//           Cahouet-Chabard form
//             S^-1 ~ -(M_p(1/eta)^-1 + L_p(1/(rho a0))^-1),
//           M_p(1/eta) the pressure mass matrix weighted by 1/eta (one
//           Jacobi sweep), L_p(1/rho) the 1/rho-weighted pressure
//           Laplacian (one AMG V-cycle, its result scaled by a0 = the BDF
//           coefficient ~ 1/dt, so that a change of dt does not invalidate
//           it; dropped for steady solves), and A^-1 by one AMG V-cycle
//           (Trilinos ML, elliptic, higher-order elements, the constant
//           modes of each velocity component).
//
// The direct solver analyses the sparsity pattern once per mesh and
// refactorises numerically for each new matrix ('Direct solver reuse =
// analysis'); with 'factorisation' it keeps the factors of an earlier matrix
// as the preconditioner of FGMRES on the new one, and refactorises when
// FGMRES needs more than 'Maximum reuse iterations' (the matrix has moved too
// far from the factorised one). The AMG hierarchies are
// rebuilt by policy ('Preconditioner rebuild'): every nonlinear iteration,
// at the first iteration of each time step, or adaptively (kept across
// iterations and time steps until the mesh changes - clear() - or the
// FGMRES iterations per decade of residual reduction grow past a threshold
// over those of the first solve after the last build; a stale AMG stays a
// good preconditioner for a slowly changing A). A solve that fails with a
// reused preconditioner is retried once with a fresh one. The Jacobi
// preconditioner of the 1/eta mass matrix is rebuilt for every solve
// (cheap, and eta changes in every nonlinear iteration).

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <slump/fem/direct_solver.h>
#include <slump/fem/types.h>

#include <memory>
#include <string>
#include <vector>

namespace slump::fem
{
  struct LinearSolverParameters
  {
    enum class Type
    {
      direct,
      fgmres
    };
    Type        type            = Type::direct;
    std::string direct_package  = "Amesos_Mumps";
    std::string direct_ordering = "amd";
    enum class DirectReuse
    {
      none,
      analysis,
      factorisation
    };
    DirectReuse  direct_reuse              = DirectReuse::analysis;
    unsigned int maximum_reuse_iterations  = 8;
    double       relative_tolerance        = 1e-8;
    unsigned int maximum_iterations        = 1000;
    unsigned int restart                   = 100;
    unsigned int amg_smoother_sweeps       = 2;
    double       amg_aggregation_threshold = 0.02;
    std::string  amg_smoother_type         = "Chebyshev";
    bool         amg_w_cycle               = false;
    std::string  amg_coarse_type           = "Amesos-KLU";
    enum class Rebuild
    {
      every_iteration,
      every_step,
      adaptive
    };
    Rebuild rebuild           = Rebuild::adaptive;
    double  rebuild_threshold = 1.5;
    enum class Forcing
    {
      fixed,
      eisenstat_walker
    };
    Forcing forcing = Forcing::eisenstat_walker;
    /// Largest relative tolerance the Eisenstat-Walker choice may give.
    double maximum_relative_tolerance = 1e-2;
    /// FGMRES also stops at |r| <= this fraction of the nonlinear tolerance.
    double nonlinear_tolerance_fraction = 0.1;
    /// c of the weak Dirichlet term c/h (p, q)/rho of the Schur-complement
    /// Laplacian on open boundaries (0: none).
    double laplace_open_penalty = 10.;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  class LinearSolver
  {
  public:
    struct Result
    {
      unsigned int iterations     = 0;
      double       final_residual = 0.;
      bool         rebuilt        = false;
      double       setup_time     = 0.; // preconditioner / factorisation s
      double       solve_time     = 0.; // iterations / triangular solves s
      double       tolerance      = 0.; // absolute target of |b - A x|
    };

    /// What the caller knows about one solve.
    struct Request
    {
      /// First nonlinear iteration of a time step (or of a steady solve).
      bool first_iteration = true;
      /// Relative tolerance |b - A x| <= rel |b| (< 0: the parameter).
      double relative_tolerance = -1.;
      /// Also stop at |b - A x| <= this (0: none).
      double absolute_tolerance = 0.;
      /// a0 (BDF, ~1/dt) multiplying the Laplacian part of S^-1.
      double laplace_scale = 1.;
    };

    /// timer (optional): sections for the direct solver's phases.
    LinearSolver(const LinearSolverParameters &parameters,
                 MPI_Comm                      comm,
                 dealii::TimerOutput          *timer = nullptr);

    const LinearSolverParameters &parameters() const
    {
      return prm;
    }
    /// 2 blocks (velocity, pressure) for FGMRES, 1 for the direct solver.
    unsigned int n_blocks() const
    {
      return prm.type == LinearSolverParameters::Type::fgmres ? 2 : 1;
    }
    bool needs_pressure_matrices() const
    {
      return n_blocks() == 2;
    }

    /// Constant modes of the velocity components (DoFTools::
    /// extract_constant_modes), needed by the velocity AMG.
    void set_velocity_constant_modes(std::vector<std::vector<bool>> modes);

    /// Forget factorisations and preconditioners (after a mesh change).
    void clear();

    /// The direct solver's analyses, factorisations and their seconds.
    DirectSolver::Statistics direct_statistics() const
    {
      return direct ? direct->statistics() : DirectSolver::Statistics();
    }

    /// Solve system x = b from x = 0. pressure_mass / pressure_laplace are
    /// the Schur-complement matrices (FGMRES only; laplace null for steady
    /// solves). Throws slump::RunFailure when the solver fails.
    Result solve(const MatrixType &system,
                 const MatrixType *pressure_mass,
                 const MatrixType *pressure_laplace,
                 VectorType       &x,
                 const VectorType &b,
                 const Request    &request);

    /// The relative tolerance for nonlinear iteration k (Eisenstat-Walker
    /// choice 2 with Kelley's safeguards, or the fixed one), from the
    /// residual norms of this and the previous iteration and the previous
    /// relative tolerance; iteration 0 gets 'Maximum relative tolerance'.
    double forcing_term(unsigned int k,
                        double       residual,
                        double       previous_residual,
                        double       previous_forcing) const;

  private:
    LinearSolverParameters         prm;
    MPI_Comm                       comm;
    dealii::TimerOutput           *timer;
    std::vector<std::vector<bool>> velocity_modes;
    /// FGMRES iterations per decade of residual reduction of the first solve
    /// after the last AMG build (adaptive rebuild), and of the last solve.
    double reference_rate = 0., last_rate = 0.;
    bool   fresh = false; // no solve yet with the current AMG

    void   build_amg(const MatrixType &system, const MatrixType *laplace);
    Result solve_direct(const MatrixType &system,
                        VectorType       &x,
                        const VectorType &b,
                        const Request    &request);

    std::unique_ptr<DirectSolver> direct;
    /// The last FGMRES solve with kept factors needed more than half the
    /// allowed iterations: refactorise for the next one.
    bool direct_stale = false;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG>    velocity_amg;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionJacobi> mass_jacobi;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG>    laplace_amg;
  };
} // namespace slump::fem
