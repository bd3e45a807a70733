#include <deal.II/base/utilities.h>

#include <slump/common/errors.h>
#include <slump/fem/nonlinear_solver_parameters.h>

namespace slump::fem
{
  using namespace dealii;

  void NonlinearSolverParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Method",
                      "newton",
                      Patterns::Selection("picard|newton|primal-dual"),
                      "picard: lagged viscosity (and Oseen convection); "
                      "newton: with the derivatives of eta w.r.t. strain "
                      "rate and pressure, SPD-stabilised, with line search; "
                      "primal-dual: Newton whose yield-stress direction "
                      "Lambda is an unknown of its own at every quadrature "
                      "point (tangent (Y / gamma_dot)(I - sym(Lambda (x) n)) "
                      "instead of the exact, singular (Y / gamma_dot)(I - n "
                      "(x) n); Chan, Golub & Mulet 1999), every time step "
                      "started from a Picard step (Lambda = 0).");
    prm.declare_entry("Maximum iterations",
                      "50",
                      Patterns::Integer(1),
                      "Nonlinear iterations per time step (or steady solve).");
    prm.declare_entry("Relative tolerance",
                      "1e-8",
                      Patterns::Double(0.),
                      "Converged when |R| <= max(absolute, relative "
                      "max(|R_0|, |L|)), R_0 the initial residual, L the "
                      "load vector (rho g + f, v) + <t, v>; the same for "
                      "the Jacobi-scaled residual (see Jacobi-scaled test).");
    prm.declare_entry("Absolute tolerance",
                      "1e-12",
                      Patterns::Double(0.),
                      "Absolute floor of the residual norm.");
    prm.declare_entry(
      "Jacobi-scaled test",
      "true",
      Patterns::Bool(),
      "Converged only when, in addition, the Jacobi-scaled residual |D^-1 R| "
      "(D: the diagonal of the Picard operator, rho a0 |N|^2 + eta "
      "|grad N|^2 for the velocity, the cell's |M| / h for the pressure) "
      "satisfies the same test against max(|D^-1 R_0|, |D^-1 L|). |R| weighs "
      "each node by its phase's density and viscosity (the air's are 1e-3 "
      "and 1e-6 of the grains' in the column): a step can pass on |R| with "
      "the air's velocity wrong by the whole extrapolation error, so a "
      "standing column's air drifts (to 2e-2 by t = 5 at level 5, against "
      "2.6e-3 converged); D^-1 R is the velocity correction each node asks "
      "for, in every phase alike. false: the |R| test alone.");
    prm.declare_entry("Newton switch tolerance",
                      "1",
                      Patterns::Double(0.),
                      "With Method = newton or primal-dual, take Picard "
                      "steps until "
                      "|R| / |R_0| falls below this (1: Newton from the "
                      "first iteration; the first one is a Picard step "
                      "anyway when the initial guess is at rest).");
    prm.declare_entry("Line search",
                      "true",
                      Patterns::Bool(),
                      "Backtracking (halving) line search on |R| for Newton "
                      "steps, Armijo constant 1e-4.");
    prm.declare_entry(
      "Anderson depth",
      "0",
      Patterns::Integer(0, 20),
      "Anderson acceleration of the Picard iteration (Walker & Ni 2011): the "
      "next iterate mixes the last Picard solutions with the weights that "
      "minimise the l2 norm of the combined correction, over this many "
      "earlier corrections of the same step (0: plain Picard). For a "
      "yield-stress law the plain Picard iteration contracts at a rate "
      "close to 1 where the material has yielded (the stress hardly "
      "changes with the strain rate there).");
    prm.declare_entry("Maximum line search steps",
                      "8",
                      Patterns::Integer(0),
                      "Halvings of the step before it is accepted anyway.");
    prm.declare_entry(
      "SPD safety factor",
      "auto",
      Patterns::Anything(),
      "Largest fraction of eta the strain-rate derivative term may remove "
      "from the tangent viscosity eta + gamma_dot d eta/d gamma_dot (a number "
      "in [0, 1], or auto). For the mu(I) law at small I the true tangent is "
      "only ~5% of eta (~0.3% at I = 1e-3, a layer coming to rest): ASPECT's "
      "0.9 clips it and Newton converges only linearly (rate ~0.5), while "
      "0.999 keeps it exact down to I ~ 4e-4. The near-singular exact tangent "
      "is fine for the direct solver but defeats the velocity AMG of FGMRES "
      "(no convergence in 1000 iterations on the Bagnold layer, 78 with 0.9). "
      "auto: 0.999 with the direct solver, 0.9 with FGMRES.");
    prm.declare_entry("Fail on non-convergence",
                      "true",
                      Patterns::Bool(),
                      "Stop the run (exit code 3, no summary.json) when the "
                      "iteration does not converge; otherwise warn and go "
                      "on.");
    prm.declare_entry("Divergence velocity",
                      "1e4",
                      Patterns::Double(0.),
                      "Stop the run as diverged when max |u| exceeds this.");
    prm.declare_entry("Verbose",
                      "true",
                      Patterns::Bool(),
                      "Print the residual history of every nonlinear solve.");
    prm.leave_subsection();
  }

  void NonlinearSolverParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Nonlinear solver");
    {
      const std::string m = prm.get("Method");
      method              = m == "picard"   ? Method::picard
                            : m == "newton" ? Method::newton
                                            : Method::primal_dual;
    }
    maximum_iterations        = prm.get_integer("Maximum iterations");
    relative_tolerance        = prm.get_double("Relative tolerance");
    absolute_tolerance        = prm.get_double("Absolute tolerance");
    newton_switch_tolerance   = prm.get_double("Newton switch tolerance");
    jacobi_scaled_test        = prm.get_bool("Jacobi-scaled test");
    line_search               = prm.get_bool("Line search");
    maximum_line_search_steps = prm.get_integer("Maximum line search steps");
    anderson_depth            = prm.get_integer("Anderson depth");
    {
      const std::string v = prm.get("SPD safety factor");
      if (v == "auto")
        spd_safety_factor = -1.;
      else
      {
        double x = -1.;
        try
        {
          x = Utilities::string_to_double(v);
        }
        catch (...)
        {
          x = -1.;
        }
        if (!(x >= 0. && x <= 1.))
          throw slump::BadInput("Nonlinear solver/SPD safety factor = '" + v
                                + "': must be auto or a number in [0, 1]");
        spd_safety_factor = x;
      }
    }
    fail_on_non_convergence = prm.get_bool("Fail on non-convergence");
    divergence_velocity     = prm.get_double("Divergence velocity");
    verbose                 = prm.get_bool("Verbose");
    prm.leave_subsection();
  }
} // namespace slump::fem
