// The nonlinear iteration of one time step (or steady solve): Picard or
// Newton as defect corrections J dU = R(U), with a backtracking line search
// for Newton steps and the residual history recorded.

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <slump/common/errors.h>
#include <slump/fem/navier_stokes.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    // The norms of the velocity (momentum) and pressure (continuity)
    // entries of @p v, over all ranks; @p pressure marks the pressure
    // entries among the locally owned ones of the blocks, in order.
    template <typename VectorType>
    std::array<double, 2> block_norms(const VectorType        &v,
                                      const std::vector<bool> &pressure,
                                      MPI_Comm                 comm)
    {
      double      s[2] = {0., 0.}, total[2] = {0., 0.};
      std::size_t k = 0;
      for (unsigned int b = 0; b < v.n_blocks(); ++b)
      {
        const auto *x = v.block(b).begin();
        const auto  n = v.block(b).locally_owned_size();
        for (std::size_t j = 0; j < n; ++j, ++k)
          s[pressure[k] ? 1 : 0] += x[j] * x[j];
      }
      Utilities::MPI::sum(s, comm, total);
      return {{std::sqrt(total[0]), std::sqrt(total[1])}};
    }
  } // namespace

  template <int dim>
  NonlinearSolveStatistics
  NavierStokesSolver<dim>::solve(const TimeDiscretisation &td)
  {
    NonlinearSolveStatistics stats;
    Timer                    assembly_timer, solve_timer;
    assembly_timer.stop();
    solve_timer.stop();
    assembly_timer.reset();
    solve_timer.reset();

    const bool nonlinear_problem
      = material.is_nonlinear() || equations.convection;
    VectorType trial(owned_partitioning, comm), base(owned_partitioning, comm);
    AndersonAcceleration<VectorType> anderson(
      nonlinear.method == NonlinearSolverParameters::Method::picard
        ? nonlinear.anderson_depth
        : 0);

    double residual = 0., tolerance = 0., scaled_tolerance = 0.;
    double previous_residual = 0., previous_forcing = 0.;
    assembly_timer.start();
    residual = assemble_residual(current, td);
    assembly_timer.stop();
    for (unsigned int k = 0;; ++k)
    {
      const bool primal_dual
        = nonlinear.method == NonlinearSolverParameters::Method::primal_dual;
      const bool use_newton
        = (nonlinear.method == NonlinearSolverParameters::Method::newton
           || primal_dual)
          && (k > 0 || nonlinear.newton_switch_tolerance >= 1.)
          && (k == 0
              || residual <= nonlinear.newton_switch_tolerance
                               * stats.initial_residual);
      if (!std::isfinite(residual))
        throw slump::RunFailure(
          "nonlinear solver: the residual is not finite (NaN or inf) at "
          "iteration "
          + std::to_string(k) + ", t = " + std::to_string(td.time));
      if (k == 0)
      {
        stats.initial_residual = residual;
        // Relative to the larger of the initial residual and the load
        // |(rho g + f, v) + <t, v>|: a time step that starts from a good
        // extrapolation is not asked for digits below the problem's scale.
        tolerance = std::max(nonlinear.absolute_tolerance,
                             nonlinear.relative_tolerance
                               * std::max(residual, load_norm));
        // The same test on the Jacobi-scaled residual, which weighs every
        // phase alike (see NonlinearSolverParameters).
        scaled_tolerance
          = std::max(nonlinear.absolute_tolerance,
                     nonlinear.relative_tolerance
                       * std::max(scaled_residual_norm, scaled_load_norm));
      }
      NonlinearIterationRecord record;
      record.iteration = k;
      record.residual  = residual;
      record.newton    = use_newton;
      {
        const auto norms = block_norms(system_rhs, local_pressure_mask, comm);
        record.momentum_residual   = norms[0];
        record.continuity_residual = norms[1];
      }
      record.scaled_residual = scaled_residual_norm;
      const bool residual_small
        = residual <= tolerance
          && (!nonlinear.jacobi_scaled_test
              || scaled_residual_norm <= scaled_tolerance);

      // A linear problem is solved exactly by one step; its second
      // residual then only checks that.
      if (residual_small || (!nonlinear_problem && k == 1))
      {
        stats.converged = residual_small || !nonlinear_problem;
        stats.history.push_back(record);
        break;
      }
      if (k == nonlinear.maximum_iterations)
      {
        stats.history.push_back(record);
        break;
      }

      const bool use_primal_dual = use_newton && primal_dual;
      assembly_timer.start();
      // Every time step starts from Lambda = 0 (a Picard step): the
      // directions are then a function of the step's solution alone, so a
      // run resumed from a checkpoint repeats the uninterrupted one.
      if (primal_dual && k == 0)
        dual_stress.reset(state.cells.size());
      assemble_matrix(td,
                      use_primal_dual ? Linearisation::primal_dual
                      : use_newton    ? Linearisation::newton
                                      : Linearisation::picard);
      if (use_primal_dual)
        dual_stress.keep_linearisation_point(state);
      assembly_timer.stop();
      solve_timer.start();
      solve_linearisation(td,
                          k,
                          use_newton,
                          residual,
                          tolerance,
                          previous_residual,
                          previous_forcing,
                          record,
                          stats);
      zero_constraints.distribute(update);
      solve_timer.stop();

      residual
        = apply_update(td,
                       use_newton && nonlinear.line_search && nonlinear_problem,
                       residual,
                       base,
                       trial,
                       record,
                       assembly_timer,
                       use_newton ? nullptr : &anderson);
      if (use_primal_dual)
        dual_stress.update(state, record.step_length);
      // Restarted Anderson acceleration: a mixed iterate that raised the
      // residual ends the history (the mixing extrapolates the corrections
      // only while they are in their linear regime; after a jump of the
      // phase, a reinitialisation say, they are not).
      if (record.anderson_columns > 0 && residual > record.residual)
        anderson.reset();
      stats.history.push_back(record);
    }

    stats.nonlinear_iterations
      = stats.history.empty() ? 0 : stats.history.back().iteration;
    stats.final_residual = residual;
    stats.assembly_time  = assembly_timer.wall_time();
    stats.solve_time     = solve_timer.wall_time();

    check_nonlinear_solve(stats, td, tolerance);
    return stats;
  }

  template <int dim>
  void
  NavierStokesSolver<dim>::solve_linearisation(const TimeDiscretisation &td,
                                               const unsigned int        k,
                                               const bool   use_newton,
                                               const double residual,
                                               const double tolerance,
                                               double      &previous_residual,
                                               double      &previous_forcing,
                                               NonlinearIterationRecord &record,
                                               NonlinearSolveStatistics &stats)
  {
    // J dU = R(U) to the forcing term's relative tolerance (Eisenstat-
    // Walker for Newton), and no digits below what the nonlinear iteration
    // asks for.
    update = 0.;
    TimerOutput::Scope    t(timer, "linear solve");
    LinearSolver::Request request;
    request.first_iteration    = k == 0;
    request.relative_tolerance = linear_solver.forcing_term(k,
                                                            residual,
                                                            previous_residual,
                                                            previous_forcing);
    // The floor is also below the residual itself: an iteration that the
    // Jacobi-scaled test asks for, with |R| already below the tolerance,
    // still gets a solve (an inexact one, with kept factors, would stop at
    // once on |R| and leave the light phase as it is).
    request.absolute_tolerance
      = linear_solver.parameters().nonlinear_tolerance_fraction
        * std::min(tolerance, residual);
    request.laplace_scale = td.a0;
    previous_forcing      = request.relative_tolerance;
    previous_residual     = residual;
    LinearSolver::Result result;
    try
    {
      result = linear_solver.solve(
        system_matrix,
        linear_solver.needs_pressure_matrices() ? &pressure_mass : nullptr,
        (linear_solver.needs_pressure_matrices() && !td.steady)
          ? &pressure_laplace
          : nullptr,
        update,
        system_rhs,
        request);
    }
    catch (const slump::RunFailure &e)
    {
      std::ostringstream s;
      s << e.what() << " (nonlinear iteration " << k << ", "
        << (use_newton ? "Newton" : "Picard") << ", |R| = " << residual
        << ", t = " << td.time << ")";
      throw slump::RunFailure(s.str());
    }
    record.linear_iterations = result.iterations;
    record.linear_tolerance  = residual > 0. ? result.tolerance / residual : 0.;
    record.rebuilt           = result.rebuilt;
    record.linear_setup_s    = result.setup_time;
    record.linear_solve_s    = result.solve_time;
    stats.linear_iterations += result.iterations;
  }

  template <int dim>
  double NavierStokesSolver<dim>::apply_update(
    const TimeDiscretisation         &td,
    const bool                        line_search,
    const double                      residual,
    VectorType                       &base,
    VectorType                       &trial,
    NonlinearIterationRecord         &record,
    Timer                            &assembly_timer,
    AndersonAcceleration<VectorType> *anderson)
  {
    base                = current;
    double new_residual = residual;
    if (line_search)
    {
      // Backtracking on |R|: accept alpha when |R(U + alpha dU)| <=
      // (1 - 1e-4 alpha) |R(U)|, halving alpha otherwise. The last
      // residual evaluated is the accepted one (and its state the next
      // linearisation point).
      double alpha = 1.;
      for (unsigned int l = 0;; ++l)
      {
        trial = base;
        trial.add(alpha, update);
        evaluation_point = trial;
        assembly_timer.start();
        const double r_trial = assemble_residual(evaluation_point, td);
        assembly_timer.stop();
        if ((std::isfinite(r_trial)
             && r_trial <= (1. - 1e-4 * alpha) * residual)
            || l >= nonlinear.maximum_line_search_steps)
        {
          new_residual = r_trial;
          break;
        }
        alpha *= 0.5;
      }
      record.step_length = alpha;
      current            = trial;
    }
    else
    {
      // Picard: x_{k+1} = x_k + dU, or its Anderson mixing with the
      // earlier corrections of the step.
      trial = base;
      if (anderson)
        record.anderson_columns = anderson->next(trial, update);
      else
        trial += update;
      current = trial;
      assembly_timer.start();
      new_residual = assemble_residual(current, td);
      assembly_timer.stop();
    }
    return new_residual;
  }

  template <int dim>
  void NavierStokesSolver<dim>::check_nonlinear_solve(
    const NonlinearSolveStatistics &stats,
    const TimeDiscretisation       &td,
    const double                    tolerance) const
  {
    const double residual = stats.final_residual;
    if (nonlinear.verbose)
    {
      std::ostringstream s;
      s << "    nonlinear: |R| ";
      for (const auto &r : stats.history)
        s << std::setprecision(3) << std::scientific << r.residual << "("
          << r.momentum_residual << "," << r.continuity_residual << ";"
          << r.scaled_residual << ")" << (r.newton ? "N" : "P")
          << (r.anderson_columns > 0 ? "A" + std::to_string(r.anderson_columns)
                                     : "")
          << (r.step_length < 1.
                ? "(a=" + std::to_string(r.step_length).substr(0, 5) + ")"
                : "")
          << (r.linear_iterations > 1
                ? "[" + std::to_string(r.linear_iterations) + "]"
                : "")
          << " ";
      s << (stats.converged ? "converged" : "NOT converged");
      pcout << s.str() << std::endl;
    }

    if (!stats.converged && nonlinear.fail_on_non_convergence)
    {
      std::ostringstream s;
      s << "nonlinear solver did not converge in "
        << nonlinear.maximum_iterations << " iterations at t = " << td.time
        << " (|R| = " << residual << ", initial " << stats.initial_residual
        << ", target " << tolerance
        << "); see 'Nonlinear solver/Maximum iterations'";
      throw slump::RunFailure(s.str());
    }
    const double umax = max_velocity();
    if (!std::isfinite(umax) || umax > nonlinear.divergence_velocity)
    {
      std::ostringstream s;
      s << "diverged: max |u| = " << umax << " exceeds 'Nonlinear "
        << "solver/Divergence velocity' = " << nonlinear.divergence_velocity
        << " at t = " << td.time;
      throw slump::RunFailure(s.str());
    }
  }

  template NonlinearSolveStatistics
  NavierStokesSolver<2>::solve(const TimeDiscretisation &);
  template NonlinearSolveStatistics
  NavierStokesSolver<3>::solve(const TimeDiscretisation &);
} // namespace slump::fem
