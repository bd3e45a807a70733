#pragma once

// Boundary conditions by boundary id, from the .prm:
//
//   no-slip              u = 0                       (Dirichlet)
//   free slip            u.n = 0, tangential traction zero (symmetry plane)
//   prescribed velocity  u = g(x, t)                 (Dirichlet)
//   periodic             pairs of opposite faces, all components
//   open                 (2 eta D(u) - p I) n = -p_0(x, t) n
//                        (traction-free for p_0 = 0, otherwise a prescribed
//                        normal stress, e.g. the air's hydrostatic pressure)
//
// Every boundary id of the mesh must receive exactly one condition; an id
// that is named but absent from the mesh is an error. Without an open
// boundary the pressure is fixed only up to a constant: one pressure
// degree of freedom is pinned for the solve and the pressure is then
// normalised to mean zero.

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/parsed_function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <memory>
#include <set>
#include <utility>
#include <vector>

namespace slump::fem
{
  template <int dim> class BoundaryConditions
  {
  public:
    struct PeriodicPair
    {
      dealii::types::boundary_id first, second;
      unsigned int               direction;
    };

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);

    /// Check the ids against the mesh (throws slump::BadInput naming the
    /// entry) and find the direction of each periodic pair.
    void check_and_connect(
      dealii::parallel::distributed::Triangulation<dim> &triangulation);

    /// Add the periodic face pairs to the (coarse) triangulation; call
    /// before refining it.
    void add_periodicity(
      dealii::parallel::distributed::Triangulation<dim> &triangulation) const;

    /// Constraints of the velocity (components 0..dim-1 of a dim+1
    /// component Taylor-Hood element): periodicity, Dirichlet values at time
    /// t (zero if homogeneous) and no-normal-flux. The caller adds hanging
    /// node constraints before and closes after.
    void make_constraints(const dealii::Mapping<dim>        &mapping,
                          const dealii::DoFHandler<dim>     &dof_handler,
                          dealii::AffineConstraints<double> &constraints,
                          double                             time,
                          bool                               homogeneous) const;

    bool has_open_boundary() const
    {
      return !open.empty();
    }
    bool is_open(const dealii::types::boundary_id id) const
    {
      return open.count(id) > 0;
    }
    /// p_0(x, t) of an open boundary.
    double open_pressure(const dealii::Point<dim> &p, double time) const;

  private:
    std::set<dealii::types::boundary_id> no_slip, free_slip, prescribed, open;
    std::vector<PeriodicPair>            periodic;
    std::unique_ptr<dealii::Functions::ParsedFunction<dim>> velocity_function;
    std::unique_ptr<dealii::Functions::ParsedFunction<dim>> pressure_function;
  };
} // namespace slump::fem
