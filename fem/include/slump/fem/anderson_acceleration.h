// Anderson acceleration of a fixed-point iteration x_{k+1} = G(x_k)
// (Anderson 1965; Walker & Ni 2011, "Anderson acceleration for fixed-point
// iterations", SIAM J. Numer. Anal. 49, Algorithm AA with the
// difference form): with f_k = G(x_k) - x_k and the last m differences
// dF_j = f_{j+1} - f_j, dG_j = G(x_{j+1}) - G(x_j),
//   gamma = argmin |f_k - dF gamma|_2,   x_{k+1} = G(x_k) - dG gamma.
// For the Picard iteration of the regularised mu(I) law, G is one Picard
// solve: in a yielded region eta ~ (tau_c + mu P) / gamma_dot and the
// stress hardly changes with the strain rate, so the plain iteration
// contracts at a rate close to 1; the least-squares mixing of the last
// corrections removes that slow mode (Walker & Ni: AA is GMRES on the
// linearised fixed-point map).

#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <deque>

namespace slump::fem
{
  template <typename VectorType> class AndersonAcceleration
  {
  public:
    /// @p depth: the number m of kept differences (0: plain iteration).
    explicit AndersonAcceleration(const unsigned int depth)
        : depth(depth)
    {
    }

    /// Forget the history (a new time step, a new mesh).
    void reset()
    {
      dF.clear();
      dG.clear();
      have_previous = false;
    }

    /// @p x is the iterate x_k on entry and x_{k+1} on return; @p f the
    /// correction G(x_k) - x_k. Returns the number of differences mixed.
    unsigned int next(VectorType &x, const VectorType &f)
    {
      VectorType g = x;
      g += f;
      if (depth > 0 && have_previous)
      {
        dF.emplace_back(f);
        dF.back() -= f_previous;
        dG.emplace_back(g);
        dG.back() -= g_previous;
        if (dF.size() > depth)
        {
          dF.pop_front();
          dG.pop_front();
        }
      }
      if (depth > 0)
      {
        f_previous    = f;
        g_previous    = g;
        have_previous = true;
      }
      x                    = g;
      const unsigned int m = least_squares(f);
      for (unsigned int j = 0; j < m; ++j)
        x.add(-gamma(j), dG[dG.size() - m + j]);
      return m;
    }

  private:
    // gamma of the least-squares problem on the newest m differences by
    // the normal equations (m <= depth is small; Eigen's Cholesky of the
    // Gram matrix), dropping the oldest differences while the Gram matrix
    // is too ill-conditioned for them: while a pivot of the factor keeps
    // less than 1e-10 of its diagonal (nearly dependent differences).
    unsigned int least_squares(const VectorType &f)
    {
      for (unsigned int m = dF.size(); m > 0; --m)
      {
        const unsigned int first = dF.size() - m;
        Eigen::MatrixXd    M(m, m);
        Eigen::VectorXd    b(m);
        for (unsigned int i = 0; i < m; ++i)
        {
          b(i) = dF[first + i] * f;
          for (unsigned int j = 0; j <= i; ++j)
            M(i, j) = M(j, i) = dF[first + i] * dF[first + j];
        }
        const Eigen::LLT<Eigen::MatrixXd> cholesky(M);
        const Eigen::MatrixXd             L = cholesky.matrixL();
        bool well_conditioned               = cholesky.info() == Eigen::Success;
        for (unsigned int i = 0; i < m && well_conditioned; ++i)
          well_conditioned
            = M(i, i) > 0. && L(i, i) * L(i, i) > 1e-10 * M(i, i);
        if (!well_conditioned)
        {
          dF.pop_front();
          dG.pop_front();
          continue;
        }
        gamma = cholesky.solve(b);
        return m;
      }
      return 0;
    }

    const unsigned int     depth;
    std::deque<VectorType> dF, dG;
    VectorType             f_previous, g_previous;
    bool                   have_previous = false;
    Eigen::VectorXd        gamma;
  };
} // namespace slump::fem
