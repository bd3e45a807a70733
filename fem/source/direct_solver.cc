#include <deal.II/base/timer.h>

#include <slump/common/application.h>
#include <slump/fem/direct_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_LinearProblem.h>

#include <Epetra_CrsMatrix.h>

#include <map>

namespace slump::fem
{
  using namespace dealii;

  DirectSolver::DirectSolver(const std::string &package,
                             const std::string &ordering,
                             TimerOutput       *timer)
      : package(package)
      , ordering(ordering)
      , timer(timer)
  {
  }

  DirectSolver::~DirectSolver()
  {
    clear();
  }

  void DirectSolver::clear()
  {
    solver.reset(); // before the problem it refers to
    problem.reset();
    analysed_matrix = nullptr;
    factorised      = false;
  }

  void DirectSolver::factorise(const TrilinosWrappers::SparseMatrix &A)
  {
    Timer clock;
    if (analysed_matrix != &A.trilinos_matrix())
    {
      std::unique_ptr<TimerOutput::Scope> scope;
      if (timer)
        scope = std::make_unique<TimerOutput::Scope>(*timer, "direct analysis");
      clear();
      problem = std::make_unique<Epetra_LinearProblem>();
      problem->SetOperator(
        const_cast<Epetra_CrsMatrix *>(&A.trilinos_matrix()));
      Amesos factory;
      solver.reset(factory.Create(package.c_str(), *problem));
      if (!solver)
        throw slump::RunFailure("linear solver: Amesos has no solver '"
                                + package + "' in this build");
      if (auto *mumps = dynamic_cast<Amesos_Mumps *>(solver.get()))
      {
        // MUMPS ICNTL(7): the fill-reducing ordering of the analysis.
        static const std::map<std::string, int> icntl7 = {{"amd", 0},
                                                          {"amf", 2},
                                                          {"scotch", 3},
                                                          {"pord", 4},
                                                          {"metis", 5},
                                                          {"qamd", 6},
                                                          {"automatic", 7}};
        mumps->SetICNTL(7, icntl7.at(ordering));
      }
      if (solver->SymbolicFactorization() != 0)
        throw slump::RunFailure("linear solver: the analysis (symbolic "
                                "factorisation) with "
                                + package + " failed");
      analysed_matrix = &A.trilinos_matrix();
      ++stats.analyses;
      stats.analysis_time += clock.wall_time();
      clock.restart();
    }
    std::unique_ptr<TimerOutput::Scope> scope;
    if (timer)
      scope
        = std::make_unique<TimerOutput::Scope>(*timer, "direct factorisation");
    factorised = false;
    if (solver->NumericFactorization() != 0)
      throw slump::RunFailure("linear solver: the factorisation with " + package
                              + " failed (singular matrix?)");
    factorised = true;
    ++stats.factorisations;
    stats.factorise_time += clock.wall_time();
  }

  void DirectSolver::solve(TrilinosWrappers::MPI::Vector       &x,
                           const TrilinosWrappers::MPI::Vector &b) const
  {
    Assert(factorised, ExcInternalError());
    Timer clock;
    problem->SetLHS(&x.trilinos_vector());
    problem->SetRHS(const_cast<Epetra_MultiVector *>(
      static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
    if (solver->Solve() != 0)
      throw slump::RunFailure("linear solver: the triangular solves with "
                              + package + " failed");
    ++stats.solves;
    stats.solve_time += clock.wall_time();
  }
} // namespace slump::fem
