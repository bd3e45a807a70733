#pragma once

// Two fields of the column collapse besides the flow and the level set: the
// initial state of the flow (at rest, the hydrostatic pressure of the two
// layers) and the velocity that transports the level set (the flow's, with
// the numerical slip of half a cell on the no-slip base).

#include <deal.II/base/function.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/vector.h>

#include <slump/fem/column_parameters.h>
#include <slump/fem/navier_stokes.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace slump::fem
{
  /// Initial state: at rest, hydrostatic pressure of the two layers
  /// (open top at y = Hd with p = 0): p = rho_a g (Hd - y) in the air
  /// above, p = rho_a g (Hd - H0) + rho g (H0 - y) in the column.
  template <int dim> class HydrostaticState : public dealii::Function<dim>
  {
  public:
    HydrostaticState(const ColumnGeometry &geometry,
                     const double          rho,
                     const double          rho_air,
                     const double          g)
        : dealii::Function<dim>(dim + 1)
        , geometry(geometry)
        , rho(rho)
        , rho_air(rho_air)
        , g(g)
    {
    }
    double value(const dealii::Point<dim> &p,
                 const unsigned int        c) const override
    {
      if (c < dim)
        return 0.;
      const double y     = p[dim - 1];
      const double Hd    = geometry.domain_height;
      const double H0    = geometry.column_height;
      const bool   below = p[0] <= geometry.column_width && y <= H0;
      return below ? rho_air * g * (Hd - H0) + rho * g * (H0 - y)
                   : rho_air * g * (Hd - y);
    }

  private:
    const ColumnGeometry geometry;
    const double         rho, rho_air, g;
  };

  /// The velocity that transports the level set. In the bulk it is the
  /// flow's velocity. On the no-slip base every velocity node is at rest,
  /// so the interface would never move along the base: the granular
  /// front would ride on a film of air trapped at the wall (it did, and
  /// slid on it like on a lubricant). A finite-volume VOF scheme (the
  /// reference Basilisk code) advects the volume fraction with
  /// cell-centred velocities, i.e. with a numerical slip of half a cell.
  /// The same is done here: in the cells on the base, the points of the
  /// lower half take the velocity at mid-height of the cell (same x), so
  /// the contact line moves with the material half a cell above the
  /// wall. Elsewhere (and with "Contact line slip = false") the flow's
  /// velocity itself.
  template <int dim> class TransportVelocity
  {
  public:
    TransportVelocity(const NavierStokesSolver<dim>   &flow,
                      const dealii::types::boundary_id base,
                      const bool                       slip)
        : flow(flow)
        , base(base)
        , slip(slip)
        , local(flow.get_fe().n_dofs_per_cell())
    {
    }

    void
    operator()(const typename dealii::DoFHandler<dim>::active_cell_iterator &ls,
               const std::vector<dealii::Point<dim>> &points,
               std::vector<dealii::Tensor<1, dim>>   &u) const
    {
      const auto &fe = flow.get_fe();
      const typename dealii::DoFHandler<dim>::active_cell_iterator cell(
        &ls->get_triangulation(),
        ls->level(),
        ls->index(),
        &flow.get_dof_handler());
      bool on_base = false;
      if (slip && cell->at_boundary())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary()
              && cell->face(f)->boundary_id() == base)
            on_base = true;
      const dealii::Point<dim> lo = cell->vertex(0);
      const dealii::Point<dim> hi
        = cell->vertex(dealii::GeometryInfo<dim>::vertices_per_cell - 1);
      std::vector<dealii::Point<dim>> unit(points.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        for (unsigned int d = 0; d < dim; ++d)
        {
          unit[q][d] = (points[q][d] - lo[d]) / (hi[d] - lo[d]);
          if (on_base && d == dim - 1)
            unit[q][d] = std::max(unit[q][d], 0.5);
        }
      const auto &table = shape_table(unit);
      cell->get_dof_values(flow.solution(), local);
      u.assign(points.size(), dealii::Tensor<1, dim>());
      for (unsigned int q = 0; q < points.size(); ++q)
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        {
          const unsigned int c = fe.system_to_component_index(i).first;
          if (c < dim)
            u[q][c] += local[i] * table[q][i];
        }
    }

  private:
    // Shape values of the velocity components at unit points, cached per
    // point set (the cells are affine: two sets, bulk and base cells).
    const std::vector<std::vector<double>> &
    shape_table(const std::vector<dealii::Point<dim>> &unit) const
    {
      for (const auto &entry : cache)
        if (entry.first.size() == unit.size()
            && std::equal(unit.begin(),
                          unit.end(),
                          entry.first.begin(),
                          [](const dealii::Point<dim> &a,
                             const dealii::Point<dim> &b)
                          { return a.distance(b) < 1e-12; }))
          return entry.second;
      const auto                      &fe = flow.get_fe();
      std::vector<std::vector<double>> table(
        unit.size(), std::vector<double>(fe.n_dofs_per_cell(), 0.));
      for (unsigned int q = 0; q < unit.size(); ++q)
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        {
          const unsigned int c = fe.system_to_component_index(i).first;
          if (c < dim)
            table[q][i] = fe.shape_value_component(i, unit[q], c);
        }
      if (cache.size() > 8)
        cache.clear();
      cache.emplace_back(unit, std::move(table));
      return cache.back().second;
    }

    const NavierStokesSolver<dim>   &flow;
    const dealii::types::boundary_id base;
    const bool                       slip;
    mutable dealii::Vector<double>   local;
    mutable std::vector<std::pair<std::vector<dealii::Point<dim>>,
                                  std::vector<std::vector<double>>>>
      cache;
  };
} // namespace slump::fem
