#include <deal.II/base/timer.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>

#include <slump/common/errors.h>
#include <slump/fem/linear_solver.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    // The solver type and the direct solver's entries.
    void declare_direct_entries(ParameterHandler &prm)
    {
      prm.declare_entry("Type",
                        "direct",
                        Patterns::Selection("direct|fgmres"),
                        "direct: sparse direct solver through Trilinos Amesos "
                        "(robust; the choice for 2-D mu(I) problems, where "
                        "FGMRES needs the clipped Newton tangent and many "
                        "more Newton steps); fgmres: FGMRES with the "
                        "block-triangular AMG / Cahouet-Chabard "
                        "preconditioner (large or parallel runs; 20-40 % "
                        "less solve time per step than direct on the "
                        "1e5-contrast Stokes/Oseen benchmark at 1.8e4 and 1e5 "
                        "unknowns).");
      prm.declare_entry("Direct solver package",
                        "Amesos_Mumps",
                        Patterns::Selection("Amesos_Mumps|Amesos_Klu|"
                                            "Amesos_Superludist|Amesos_Lapack"),
                        "Amesos package of the direct solver.");
      prm.declare_entry(
        "Direct solver ordering",
        "amd",
        Patterns::Selection("automatic|amd|amf|scotch|pord|metis|qamd"),
        "Fill-reducing ordering of the MUMPS analysis (ICNTL(7); other "
        "packages ignore it; an ordering the MUMPS build lacks is replaced by "
        "MUMPS). amd measured fastest on the 2-D Taylor-Hood systems here "
        "(6.5k unknowns: analysis 15 ms against 48 ms for PORD, which "
        "Debian's MUMPS uses for metis and automatic, the same factorisation "
        "and solve times).");
      prm.declare_entry(
        "Direct solver reuse",
        "analysis",
        Patterns::Selection("none|analysis|factorisation"),
        "What the direct solver keeps from one solve to the next on the same "
        "mesh. none: analysis (ordering, symbolic factorisation) and numerical "
        "factorisation for every solve; analysis: the analysis is done once "
        "per mesh (the sparsity pattern is fixed), every new matrix is "
        "refactorised numerically; factorisation: in addition the factors of "
        "an earlier matrix precondition FGMRES on the new one (solving to the "
        "nonlinear iteration's forcing tolerance) until FGMRES would need more "
        "than 'Maximum reuse iterations', when the current matrix is "
        "refactorised. factorisation pays with Picard iterations (the "
        "column: 138 factorisations for 450 linear solves); Newton to 1e-6 "
        "with these inexact solves failed to converge on a stopping Bagnold "
        "layer, hence analysis by default.");
      prm.declare_entry(
        "Maximum reuse iterations",
        "8",
        Patterns::Integer(1),
        "With 'Direct solver reuse = factorisation': the FGMRES "
        "iterations allowed with kept factors before the "
        "matrix is refactorised (and refactorised for the "
        "next solve already once a solve needed more than half "
        "of them).");
    }

    // FGMRES and its block preconditioner's AMG.
    void declare_krylov_entries(ParameterHandler &prm)
    {
      prm.declare_entry("Relative tolerance",
                        "1e-8",
                        Patterns::Double(0., 1.),
                        "FGMRES stops at |b - A x| <= tolerance |b| (b: the "
                        "nonlinear residual of the iteration) with 'Forcing "
                        "term = fixed'; the smallest relative tolerance with "
                        "eisenstat-walker.");
      prm.declare_entry("Maximum iterations",
                        "1000",
                        Patterns::Integer(1),
                        "FGMRES iteration limit; reaching it stops the run "
                        "(exit code 3).");
      prm.declare_entry("Restart",
                        "100",
                        Patterns::Integer(1),
                        "FGMRES restart length (Krylov vectors kept).");
      prm.declare_entry("AMG smoother sweeps",
                        "2",
                        Patterns::Integer(1),
                        "Smoother sweeps (pre and post) per level of the "
                        "velocity AMG.");
      prm.declare_entry("AMG smoother type",
                        "Chebyshev",
                        Patterns::Selection("Chebyshev|symmetric Gauss-Seidel|"
                                            "Jacobi|ILU"),
                        "Smoother of the velocity AMG (Trilinos ML). Chebyshev "
                        "measured fastest (symmetric Gauss-Seidel and ILU: "
                        "~20 % fewer iterations, ~1.5x the time per "
                        "iteration) and is the same in serial and in "
                        "parallel; the Gauss-Seidel and ILU variants work "
                        "rank-locally.");
      prm.declare_entry("AMG aggregation threshold",
                        "0.02",
                        Patterns::Double(0.),
                        "ML aggregation threshold of the velocity AMG (drop "
                        "weak connections below this relative size).");
      prm.declare_entry("AMG w-cycle",
                        "false",
                        Patterns::Bool(),
                        "W-cycle instead of a V-cycle in the velocity AMG.");
      prm.declare_entry("AMG coarse solver",
                        "Amesos-KLU",
                        Patterns::Selection("Amesos-KLU|symmetric Gauss-Seidel|"
                                            "Chebyshev"),
                        "Solver on the coarsest level of the velocity AMG.");
    }

    // When the preconditioner is rebuilt and how accurately each linear
    // solve of the nonlinear iteration is made.
    void declare_schedule_entries(ParameterHandler &prm)
    {
      prm.declare_entry(
        "Preconditioner rebuild",
        "adaptive",
        Patterns::Selection("every iteration|every step|adaptive"),
        "When FGMRES rebuilds the AMG hierarchies: at every nonlinear "
        "iteration; at the first iteration of each time step; or adaptive: "
        "keep them across iterations and time steps and rebuild only after a "
        "mesh change or when the FGMRES iterations per decade of residual "
        "reduction exceed 'Rebuild threshold' times those of the first solve "
        "after the last build (a failed solve with a kept preconditioner is "
        "retried with a fresh one). For the direct solver see 'Direct solver "
        "reuse'.");
      prm.declare_entry("Rebuild threshold",
                        "1.5",
                        Patterns::Double(1.),
                        "With 'Preconditioner rebuild = adaptive': the growth "
                        "factor of the iterations per decade that triggers a "
                        "rebuild for the next solve.");
      prm.declare_entry(
        "Forcing term",
        "eisenstat-walker",
        Patterns::Selection("fixed|eisenstat-walker"),
        "Relative tolerance of FGMRES in the nonlinear iteration (inexact "
        "Newton). fixed: 'Relative tolerance' for every solve. "
        "eisenstat-walker: Eisenstat-Walker choice 2 with Kelley's safeguards, "
        "eta_k = 0.9 (|R_k|/|R_k-1|)^2, at least 0.9 eta_k-1^2 when that is "
        "above 0.1, bounded by 'Relative tolerance' below and 'Maximum "
        "relative tolerance' above (the first iteration of a step gets the "
        "maximum): early iterations are not over-solved, late ones are solved "
        "as accurately as Newton's convergence needs. In both cases FGMRES "
        "also stops at |r| <= 'Nonlinear tolerance fraction' times the "
        "nonlinear tolerance. Ignored by the direct solver.");
      prm.declare_entry("Maximum relative tolerance",
                        "1e-2",
                        Patterns::Double(0., 1.),
                        "Upper bound of the Eisenstat-Walker relative "
                        "tolerance (the tolerance of a step's first solve). "
                        "1e-2 measured fastest (benchmarks/fem_solver.sh); "
                        "0.1 over-relaxes the mu(I) Newton iteration (more "
                        "nonlinear iterations and line-search cuts).");
      prm.declare_entry(
        "Pressure Laplacian open-boundary penalty",
        "10",
        Patterns::Double(0.),
        "The pressure is fixed by the traction on open boundaries, so the "
        "Cahouet-Chabard Laplacian of the preconditioner gets a weak Dirichlet "
        "condition there: the face term c/h (p, q) / rho. 0 leaves it pure "
        "Neumann (singular without a pinned pressure; 1.5-2x the FGMRES "
        "iterations on the 1e5-contrast benchmark, 10 and 100 give the same "
        "counts).");
      prm.declare_entry(
        "Nonlinear tolerance fraction",
        "0.1",
        Patterns::Double(0., 1.),
        "FGMRES stops once |b - A x| <= this fraction of the nonlinear "
        "tolerance (see 'Nonlinear solver/Relative tolerance'): digits below "
        "what the nonlinear iteration asks for are not computed. 0 disables "
        "this.");
    }
  } // namespace

  void LinearSolverParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    declare_direct_entries(prm);
    declare_krylov_entries(prm);
    declare_schedule_entries(prm);
    prm.leave_subsection();
  }

  void LinearSolverParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    type            = prm.get("Type") == "direct" ? Type::direct : Type::fgmres;
    direct_package  = prm.get("Direct solver package");
    direct_ordering = prm.get("Direct solver ordering");
    maximum_reuse_iterations = prm.get_integer("Maximum reuse iterations");
    {
      const std::string r = prm.get("Direct solver reuse");
      direct_reuse        = r == "none"       ? DirectReuse::none
                            : r == "analysis" ? DirectReuse::analysis
                                              : DirectReuse::factorisation;
    }
    relative_tolerance        = prm.get_double("Relative tolerance");
    maximum_iterations        = prm.get_integer("Maximum iterations");
    restart                   = prm.get_integer("Restart");
    amg_smoother_sweeps       = prm.get_integer("AMG smoother sweeps");
    amg_smoother_type         = prm.get("AMG smoother type");
    amg_aggregation_threshold = prm.get_double("AMG aggregation threshold");
    amg_w_cycle               = prm.get_bool("AMG w-cycle");
    amg_coarse_type           = prm.get("AMG coarse solver");
    {
      const std::string r = prm.get("Preconditioner rebuild");
      rebuild             = r == "every iteration" ? Rebuild::every_iteration
                            : r == "every step"    ? Rebuild::every_step
                                                   : Rebuild::adaptive;
    }
    rebuild_threshold = prm.get_double("Rebuild threshold");
    forcing           = prm.get("Forcing term") == "fixed" ? Forcing::fixed
                                                           : Forcing::eisenstat_walker;
    maximum_relative_tolerance = prm.get_double("Maximum relative tolerance");
    nonlinear_tolerance_fraction
      = prm.get_double("Nonlinear tolerance fraction");
    laplace_open_penalty
      = prm.get_double("Pressure Laplacian open-boundary penalty");
    if (forcing == Forcing::eisenstat_walker
        && maximum_relative_tolerance < relative_tolerance)
      throw slump::BadInput("Linear solver/Maximum relative tolerance = "
                            + std::to_string(maximum_relative_tolerance)
                            + " is below 'Relative tolerance' = "
                            + std::to_string(relative_tolerance));
    prm.leave_subsection();
  }

  namespace
  {
    // The block upper-triangular preconditioner
    //   P^-1 [f; g] = [A^-1 (f - B^T p); p],  p = S_hat^-1 g,
    // with S_hat^-1 = -(M_p(1/eta)^-1 + a0 L_p(1/rho)^-1) (Cahouet-Chabard).
    class BlockSchurPreconditioner
    {
    public:
      BlockSchurPreconditioner(
        const MatrixType                           &system,
        const TrilinosWrappers::PreconditionAMG    &a_inverse,
        const TrilinosWrappers::PreconditionJacobi &mass_inverse,
        const TrilinosWrappers::PreconditionAMG    *laplace_inverse,
        const double                                laplace_scale)
          : system(system)
          , a_inverse(a_inverse)
          , mass_inverse(mass_inverse)
          , laplace_inverse(laplace_inverse)
          , laplace_scale(laplace_scale)
      {
      }

      void vmult(VectorType &dst, const VectorType &src) const
      {
        mass_inverse.vmult(dst.block(1), src.block(1));
        if (laplace_inverse)
        {
          tmp_p.reinit(src.block(1), /*omit_zeroing=*/true);
          laplace_inverse->vmult(tmp_p, src.block(1));
          dst.block(1).add(laplace_scale, tmp_p);
        }
        dst.block(1) *= -1.;
        tmp_u.reinit(src.block(0), true);
        system.block(0, 1).vmult(tmp_u, dst.block(1));
        tmp_u.sadd(-1., 1., src.block(0));
        a_inverse.vmult(dst.block(0), tmp_u);
      }

    private:
      const MatrixType                           &system;
      const TrilinosWrappers::PreconditionAMG    &a_inverse;
      const TrilinosWrappers::PreconditionJacobi &mass_inverse;
      const TrilinosWrappers::PreconditionAMG    *laplace_inverse;
      const double                                laplace_scale;
      mutable TrilinosWrappers::MPI::Vector       tmp_u, tmp_p;
    };
  } // namespace

  LinearSolver::LinearSolver(const LinearSolverParameters &parameters,
                             MPI_Comm                      comm,
                             TimerOutput                  *timer)
      : prm(parameters)
      , comm(comm)
      , timer(timer)
  {
  }

  void LinearSolver::set_velocity_constant_modes(
    std::vector<std::vector<bool>> modes)
  {
    velocity_modes = std::move(modes);
  }

  void LinearSolver::clear()
  {
    if (direct)
      direct->clear();
    direct_stale = false;
    velocity_amg.reset();
    mass_jacobi.reset();
    laplace_amg.reset();
    reference_rate = last_rate = 0.;
    fresh                      = false;
  }

  double LinearSolver::forcing_term(const unsigned int k,
                                    const double       residual,
                                    const double       previous_residual,
                                    const double       previous_forcing) const
  {
    if (prm.forcing == LinearSolverParameters::Forcing::fixed)
      return prm.relative_tolerance;
    const double eta_max = prm.maximum_relative_tolerance;
    if (k == 0 || !(previous_residual > 0.))
      return eta_max;
    // Eisenstat & Walker (1996) choice 2, gamma = 0.9, alpha = 2, with the
    // safeguard of Kelley (1995, Sec. 6.3) against a too sudden decrease.
    const double gamma = 0.9;
    const double ratio = residual / previous_residual;
    double       eta   = gamma * ratio * ratio;
    const double safe  = gamma * previous_forcing * previous_forcing;
    if (safe > 0.1)
      eta = std::max(eta, safe);
    return std::clamp(eta, prm.relative_tolerance, eta_max);
  }

  void LinearSolver::build_amg(const MatrixType &system,
                               const MatrixType *pressure_laplace)
  {
    // A fresh hierarchy each time: ML's ReComputePreconditioner (deal.II's
    // PreconditionAMG::reinit(), keeping the aggregates) halved the set-up
    // time here but made FGMRES fail on the mu(I) Bagnold layer.
    TrilinosWrappers::PreconditionAMG::AdditionalData amg;
    amg.elliptic              = true;
    amg.higher_order_elements = true;
    amg.smoother_sweeps       = prm.amg_smoother_sweeps;
    amg.aggregation_threshold = prm.amg_aggregation_threshold;
    amg.w_cycle               = prm.amg_w_cycle;
    amg.smoother_type         = prm.amg_smoother_type.c_str();
    amg.coarse_type           = prm.amg_coarse_type.c_str();
    amg.constant_modes        = velocity_modes;
    velocity_amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
    velocity_amg->initialize(system.block(0, 0), amg);

    laplace_amg.reset();
    if (pressure_laplace)
    {
      TrilinosWrappers::PreconditionAMG::AdditionalData lap;
      lap.elliptic              = true;
      lap.higher_order_elements = false;
      lap.smoother_sweeps       = 2;
      lap.aggregation_threshold = 0.02;
      laplace_amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
      laplace_amg->initialize(pressure_laplace->block(1, 1), lap);
    }
    fresh          = true;
    reference_rate = last_rate = 0.;
  }

  namespace
  {
    // FGMRES with kept factors, given up as soon as its rate so far says
    // it will not reach the tolerance within the allowed iterations: the
    // triangular solves of a failing attempt are wasted (a refactorisation
    // follows), and with a Newton-type linearisation, whose matrix changes
    // more between iterations than Picard's, most failing attempts show it
    // after two or three iterations. The prediction assumes the mean rate
    // of the iterations so far (GMRES's rate grows, so it errs towards
    // going on).
    class KeptFactorsControl : public SolverControl
    {
    public:
      KeptFactorsControl(const unsigned int n, const double tolerance)
          : SolverControl(n, tolerance, false, false)
      {
      }
      State check(const unsigned int step, const double value) override
      {
        const State state = SolverControl::check(step, value);
        if (step == 0)
          initial = value;
        if (state != iterate || step < 2 || !(initial > 0.))
          return state;
        const double mean_rate = std::pow(value / initial, 1. / step);
        if (mean_rate >= 1.
            || step + std::log(tolerance() / value) / std::log(mean_rate)
                 > max_steps())
          return failure;
        return state;
      }

    private:
      double initial = 0.;
    };
  } // namespace

  LinearSolver::Result LinearSolver::solve_direct(const MatrixType &system,
                                                  VectorType       &x,
                                                  const VectorType &b,
                                                  const Request    &request)
  {
    using Reuse = LinearSolverParameters::DirectReuse;
    Result result;
    Timer  clock;
    if (!direct)
      direct = std::make_unique<DirectSolver>(prm.direct_package,
                                              prm.direct_ordering,
                                              timer);
    const auto &A = system.block(0, 0);

    // Kept factors of an earlier matrix: FGMRES on the current one,
    // preconditioned by them, to the requested tolerance.
    if (prm.direct_reuse == Reuse::factorisation && direct->has_factors()
        && !direct_stale)
    {
      const double rel = request.relative_tolerance >= 0.
                           ? request.relative_tolerance
                           : prm.relative_tolerance;
      result.tolerance
        = std::max(rel * b.block(0).l2_norm(), request.absolute_tolerance);
      KeptFactorsControl control(prm.maximum_reuse_iterations,
                                 result.tolerance);
      SolverFGMRES<TrilinosWrappers::MPI::Vector> fgmres(
        control,
        SolverFGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(
          prm.maximum_reuse_iterations + 1));
      x = 0.;
      try
      {
        fgmres.solve(A, x.block(0), b.block(0), *direct);
        result.iterations     = control.last_step();
        result.final_residual = control.last_value();
        result.solve_time     = clock.wall_time();
        direct_stale = 2 * control.last_step() > prm.maximum_reuse_iterations;
        return result;
      }
      catch (const SolverControl::NoConvergence &e)
      {
        result.iterations = e.last_step; // refactorise below
      }
      catch (const slump::RunFailure &)
      {
        // refactorise below
      }
    }

    clock.restart();
    if (prm.direct_reuse == Reuse::none)
      direct->clear();
    direct->factorise(A);
    direct_stale      = false;
    result.rebuilt    = true;
    result.setup_time = clock.wall_time();
    clock.restart();
    direct->solve(x.block(0), b.block(0));
    result.solve_time += clock.wall_time();
    result.iterations += 1;
    return result;
  }

  LinearSolver::Result LinearSolver::solve(const MatrixType &system,
                                           const MatrixType *pressure_mass,
                                           const MatrixType *pressure_laplace,
                                           VectorType       &x,
                                           const VectorType &b,
                                           const Request    &request)
  {
    Result result;
    Timer  timer;
    if (prm.type == LinearSolverParameters::Type::direct)
      return solve_direct(system, x, b, request);

    Assert(pressure_mass, ExcInternalError());
    using R = LinearSolverParameters::Rebuild;
    // A kept Laplacian AMG must match the presence of the Laplacian.
    bool rebuild = !velocity_amg
                   || (pressure_laplace != nullptr) != bool(laplace_amg)
                   || prm.rebuild == R::every_iteration
                   || (prm.rebuild == R::every_step && request.first_iteration)
                   || (prm.rebuild == R::adaptive && reference_rate > 0.
                       && last_rate > prm.rebuild_threshold * reference_rate);

    const double b_norm = b.l2_norm();
    const double rel    = request.relative_tolerance >= 0.
                            ? request.relative_tolerance
                            : prm.relative_tolerance;
    result.tolerance    = std::max(rel * b_norm, request.absolute_tolerance);

    for (unsigned int attempt = 0;; ++attempt)
    {
      timer.restart();
      if (rebuild)
      {
        build_amg(system, pressure_laplace);
        result.rebuilt = true;
      }
      mass_jacobi = std::make_unique<TrilinosWrappers::PreconditionJacobi>();
      mass_jacobi->initialize(pressure_mass->block(1, 1));
      result.setup_time += timer.wall_time();

      timer.restart();
      x = 0.;
      SolverControl control(prm.maximum_iterations, result.tolerance);
      SolverFGMRES<VectorType> fgmres(
        control, SolverFGMRES<VectorType>::AdditionalData(prm.restart));
      const BlockSchurPreconditioner preconditioner(system,
                                                    *velocity_amg,
                                                    *mass_jacobi,
                                                    pressure_laplace
                                                      ? laplace_amg.get()
                                                      : nullptr,
                                                    request.laplace_scale);
      try
      {
        fgmres.solve(system, x, b, preconditioner);
      }
      catch (const SolverControl::NoConvergence &e)
      {
        result.solve_time += timer.wall_time();
        result.iterations += e.last_step;
        if (!rebuild && attempt == 0)
        {
          rebuild = true; // a kept preconditioner: retry with a fresh one
          continue;
        }
        std::ostringstream s;
        s << "linear solver: FGMRES did not converge in " << e.last_step
          << " iterations (residual " << e.last_residual << ", target "
          << control.tolerance() << "); see 'Linear solver/Maximum iterations'";
        throw slump::RunFailure(s.str());
      }
      result.solve_time += timer.wall_time();
      result.iterations += control.last_step();
      result.final_residual = control.last_value();

      // Iterations per decade of reduction, for the adaptive rebuild.
      const double decades = b_norm > 0. && result.final_residual > 0.
                               ? std::log10(b_norm / result.final_residual)
                               : 0.;
      if (decades > 0.5 && control.last_step() > 0)
      {
        last_rate = control.last_step() / decades;
        if (fresh)
          reference_rate = last_rate, fresh = false;
      }
      return result;
    }
  }
} // namespace slump::fem
