#pragma once

// A sparse direct factorisation (Trilinos Amesos, MUMPS by default) that
// separates the three phases of a direct solve:
//
//   analysis       the fill-reducing ordering and the symbolic factorisation
//                  (depends only on the sparsity pattern),
//   factorisation  the numerical LU factors (depends on the values),
//   solve          the triangular solves with the factors.
//
// On a fixed mesh the pattern of the Taylor-Hood system does not change
// between nonlinear iterations and time steps, so the analysis is done once
// per mesh (analyse() again only after clear(), i.e. after setup_dofs()),
// and every new matrix only refactorises numerically. The factors can also
// be kept after the matrix has changed and be used as the preconditioner of
// a Krylov iteration (LinearSolver does this): solve() then applies the
// inverse of the matrix that was last factorised.

#include <deal.II/base/timer.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <string>

class Amesos_BaseSolver;
class Epetra_LinearProblem;

namespace slump::fem
{
  class DirectSolver
  {
  public:
    /// package: an Amesos solver name (Amesos_Mumps, Amesos_Klu, ...);
    /// ordering (MUMPS only, ICNTL(7)): automatic, amd, amf, scotch, pord,
    /// metis, qamd. With a timer, the analysis and the factorisation are
    /// timed in its sections "direct analysis" and "direct factorisation".
    DirectSolver(const std::string   &package,
                 const std::string   &ordering,
                 dealii::TimerOutput *timer = nullptr);
    ~DirectSolver();

    /// Forget the analysis and the factors (the pattern changes).
    void clear();

    /// Numerical factorisation of A; the analysis is done first when there
    /// is none for this matrix object (the first call after clear()).
    void factorise(const dealii::TrilinosWrappers::SparseMatrix &A);

    bool has_factors() const
    {
      return factorised;
    }

    /// x = A_f^-1 b with A_f the matrix of the last factorise().
    void solve(dealii::TrilinosWrappers::MPI::Vector       &x,
               const dealii::TrilinosWrappers::MPI::Vector &b) const;

    /// dealii preconditioner interface: dst = A_f^-1 src.
    void vmult(dealii::TrilinosWrappers::MPI::Vector       &dst,
               const dealii::TrilinosWrappers::MPI::Vector &src) const
    {
      solve(dst, src);
    }

    /// Counters and wall seconds since construction.
    struct Statistics
    {
      unsigned int analyses       = 0;
      unsigned int factorisations = 0;
      double       analysis_time  = 0.;
      double       factorise_time = 0.;
      unsigned int solves         = 0;
      double       solve_time     = 0.;
    };
    const Statistics &statistics() const
    {
      return stats;
    }

  private:
    mutable Statistics                    stats;
    std::string                           package, ordering;
    dealii::TimerOutput                  *timer;
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    solver;
    const void                           *analysed_matrix = nullptr;
    bool                                  factorised      = false;
  };
} // namespace slump::fem
