// The cases of slump-fem, by the name "Problem" gives them. A new case is a
// class derived from ContinuumCase (one file, see doc/code_map.md) and one
// line here.

#include <slump/common/errors.h>
#include <slump/fem/column_case.h>
#include <slump/fem/continuum_case.h>
#include <slump/fem/single_phase_case.h>

namespace slump::fem
{
  namespace
  {
    template <typename Case, int dim> std::unique_ptr<ContinuumCase<dim>> make()
    {
      return std::make_unique<Case>();
    }
  } // namespace

  template <> const std::vector<CaseEntry<2>> &registered_cases<2>()
  {
    static const std::vector<CaseEntry<2>> cases
      = {{"single phase",
          "one material in a box, boundary conditions by id, initial state and "
          "exact solution as expressions (the verification flows).",
          &SinglePhaseCase<2>::declare_parameters,
          &make<SinglePhaseCase<2>, 2>},
         {"column collapse",
          "the two-phase granular column of the paper's Section II (2-D).",
          &ColumnCase<2>::declare_parameters,
          &make<ColumnCase<2>, 2>}};
    return cases;
  }

  template <> const std::vector<CaseEntry<3>> &registered_cases<3>()
  {
    static const std::vector<CaseEntry<3>> cases
      = {{"single phase",
          "one material in a box, boundary conditions by id, initial state and "
          "exact solution as expressions (the verification flows).",
          &SinglePhaseCase<3>::declare_parameters,
          &make<SinglePhaseCase<3>, 3>}};
    return cases;
  }

  template <int dim> const CaseEntry<dim> &find_case(const std::string &name)
  {
    std::string names;
    for (const auto &c : registered_cases<dim>())
    {
      if (c.name == name)
        return c;
      names += (names.empty() ? "'" : ", '") + c.name + "'";
    }
    throw slump::BadInput("Problem = " + name + ": no such case in "
                          + std::to_string(dim) + "-D (the cases: " + names
                          + ")");
  }

  template const CaseEntry<2> &find_case<2>(const std::string &);
  template const CaseEntry<3> &find_case<3>(const std::string &);
} // namespace slump::fem
