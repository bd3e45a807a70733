#include <slump/fem/primal_dual_stress.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  template <int dim> void PrimalDualStress<dim>::reset(const unsigned int n)
  {
    direction.assign(n, std::array<Direction, n_q>{});
    linearisation_strain_rate.clear();
    yielded.clear();
  }

  template <int dim>
  void PrimalDualStress<dim>::keep_linearisation_point(
    const QuadratureState<dim> &state)
  {
    const std::size_t n = state.cells.size();
    linearisation_strain_rate.resize(n);
    yielded.resize(n);
    for (std::size_t ci = 0; ci < n; ++ci)
      for (unsigned int q = 0; q < n_q; ++q)
      {
        const auto &s                    = state.cells[ci][q];
        linearisation_strain_rate[ci][q] = symmetrize(s.grad_u);
        yielded[ci][q]                   = s.eta_strain_rate < 0.;
      }
  }

  template <int dim>
  void PrimalDualStress<dim>::update(const QuadratureState<dim> &state,
                                     const double                alpha)
  {
    AssertThrow(linearisation_strain_rate.size() == state.cells.size()
                  && direction.size() == state.cells.size(),
                ExcInternalError());
    for (std::size_t ci = 0; ci < state.cells.size(); ++ci)
      for (unsigned int q = 0; q < n_q; ++q)
      {
        Direction   &lambda = direction[ci][q];
        const auto  &D0     = linearisation_strain_rate[ci][q];
        const double gd     = std::sqrt(2. * (D0 * D0));
        if (!yielded[ci][q] || !(gd > 0.))
        {
          // Below the yield surface (or at rest) the stress is viscous and
          // the direction plays no part; a point that yields later starts
          // from a Picard step.
          lambda = Direction();
          continue;
        }
        const Direction dD = symmetrize(state.cells[ci][q].grad_u) - D0;
        lambda += alpha * (2. / gd * D0 - lambda)
                  + (2. * dD - (2. * (D0 * dD) / gd) * lambda) / gd;
        const double norm = std::sqrt(0.5 * (lambda * lambda));
        if (norm > 1.)
          lambda /= norm;
      }
  }

  template class PrimalDualStress<2>;
  template class PrimalDualStress<3>;
} // namespace slump::fem
