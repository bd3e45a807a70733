#pragma once

// Parameters of the nonlinear (rheology) iteration of one time step.
//
// Both methods are written as defect corrections J dU = R(U), U += alpha dU
// with the residual R of the full nonlinear equations:
//   Picard: J = A(U) with the lagged viscosity eta(U) and the Oseen
//           linearisation (u_k.grad) du of the convective term;
//   Newton: J adds the derivative of 2 eta(gamma_dot, p) D(u) with respect
//           to the strain rate and the pressure and the full convective
//           derivative. The strain-rate part d eta/d gamma_dot < 0 of a
//           yield-stress law makes the viscous block indefinite; as in
//           ASPECT it is scaled by alpha <= 1 so that the tangent viscosity
//           eta + alpha gamma_dot d eta/d gamma_dot stays >= (1 - safety)
//           eta. A backtracking line search on |R| globalises the step.
//   primal-dual: Newton with the direction of the yield stress as an
//           unknown of its own at each quadrature point (PrimalDualStress):
//           the tangent (Y / gamma_dot)(I - sym(Lambda (x) n)) instead of
//           the exact (Y / gamma_dot)(I - n (x) n).
// The iteration stops when |R| <= max(absolute tolerance, relative
// tolerance max(|R_0|, |L|)), with R_0 the residual of the initial guess
// and L the load vector (rho g + f, v) + <t, v>, and (by default) when the
// same holds for the Jacobi-scaled residual |D^-1 R|: |R| weighs each
// node by its density and viscosity, so in a two-phase flow it hardly sees
// the light phase; D^-1 R, with D the diagonal of the Picard operator, is
// the velocity correction each node's own equation asks for, in every
// phase alike.

#include <deal.II/base/parameter_handler.h>

namespace slump::fem
{
  struct NonlinearSolverParameters
  {
    enum class Method
    {
      picard,
      newton,
      primal_dual
    };
    Method       method                    = Method::newton;
    unsigned int maximum_iterations        = 50;
    double       relative_tolerance        = 1e-8;
    double       absolute_tolerance        = 1e-12;
    double       newton_switch_tolerance   = 1.;
    bool         jacobi_scaled_test        = true;
    bool         line_search               = true;
    unsigned int maximum_line_search_steps = 8;
    unsigned int anderson_depth            = 0;
    double       spd_safety_factor         = -1.; // < 0: auto
    bool         fail_on_non_convergence   = true;
    double       divergence_velocity       = 1e4;
    bool         verbose                   = true;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace slump::fem
