#pragma once

// The dual (stress-direction) variable of the primal-dual Newton iteration
// for a yield-stress law, kept at every quadrature point.
//
// Where the material has yielded, the stress of the mu(I) law is
// 2 eta D = Y n with n = 2 D / gamma_dot (|n| = 1 in the norm
// |X| = sqrt(X:X / 2) for which gamma_dot = |2 D|) and a yield stress Y
// that hardly depends on gamma_dot. The exact Newton tangent of Y n,
//   (Y / gamma_dot) (I - n (x) n),
// is singular along n, and its model of the stress is good only within
// |dD| ~ gamma_dot of the linearisation point: where the yield surface
// moves, Newton's line search cuts the steps, and Picard (I alone)
// contracts only as eta / (rho a0 h^2 + eta) an iteration.
//
// The primal-dual iteration (Chan, Golub & Mulet 1999, for total
// variation; applied to Bingham flows by De los Reyes & Gonzalez Andrade
// 2010 and Saramito 2016) makes the direction Lambda an unknown of its own,
// with the equation gamma_dot Lambda - 2 D = 0, linearised jointly with the
// momentum balance; eliminated point by point, the tangent becomes
//   (Y / gamma_dot) (I - sym(Lambda (x) n)),
// positive semi-definite while |Lambda| <= 1, and the direction follows
//   Lambda <- Lambda + alpha (2 D / gamma_dot - Lambda)
//             + (2 dD - Lambda (2 D:dD) / gamma_dot) / gamma_dot,
// projected back onto |Lambda| <= 1, with D and gamma_dot at the
// linearisation point and dD = D(u + alpha du) - D(u). The residual stays
// the primal one, so the iteration converges to the same solution as
// Picard and Newton. Every time step starts from Lambda = 0 (a Picard
// step), and a point that has not yielded goes back to 0.

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <slump/fem/navier_stokes_cell_data.h>

#include <array>
#include <vector>

namespace slump::fem
{
  template <int dim> class PrimalDualStress
  {
  public:
    static constexpr unsigned int n_q = QuadratureState<dim>::n_q;
    using Direction                   = dealii::SymmetricTensor<2, dim>;

    /// Lambda = 0 at every point of @p n_cells cells (a new step or mesh).
    void reset(unsigned int n_cells);

    /// Lambda at the quadrature points of cell ci.
    const std::array<Direction, n_q> &cell(const unsigned int ci) const
    {
      return direction[ci];
    }

    /// Keep the linearisation point (D(u), and whether the point has
    /// yielded: d eta / d gamma_dot < 0) before the state moves on.
    void keep_linearisation_point(const QuadratureState<dim> &state);

    /// The update of Lambda for the accepted step U + alpha dU, whose
    /// strain rates @p state now holds.
    void update(const QuadratureState<dim> &state, double alpha);

  private:
    std::vector<std::array<Direction, n_q>> direction;
    std::vector<std::array<Direction, n_q>> linearisation_strain_rate;
    std::vector<std::array<bool, n_q>>      yielded;
  };
} // namespace slump::fem
