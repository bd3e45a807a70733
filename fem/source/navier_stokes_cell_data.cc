#include <deal.II/base/geometry_info.h>

#include <slump/fem/navier_stokes_cell_data.h>

#include <Epetra_CrsMatrix.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  TaylorHoodReference<dim>::TaylorHoodReference(
    const FESystem<dim>   &fe,
    const Quadrature<dim> &quadrature)
  {
    AssertThrow(fe.n_dofs_per_cell() == n_dc && quadrature.size() == n_q
                  && fe.base_element(0).degree == 2
                  && fe.base_element(1).degree == 1,
                ExcMessage("the tabulated assembly expects Taylor-Hood Q2-Q1 "
                           "with QGauss(3)"));
    for (unsigned int k = 0; k < n_dc; ++k)
    {
      const auto ci = fe.system_to_component_index(k);
      component[k]  = ci.first;
      index[k]      = ci.second;
      if (ci.first < dim)
        velocity_dof[ci.first][ci.second] = k;
      else
        pressure_dof[ci.second] = k;
    }
    const auto &q2 = fe.base_element(0), &q1 = fe.base_element(1);
    for (unsigned int q = 0; q < n_q; ++q)
    {
      point[q]  = quadrature.point(q);
      weight[q] = quadrature.weight(q);
      for (unsigned int a = 0; a < n_u; ++a)
      {
        Nu[q][a]               = q2.shape_value(a, point[q]);
        const Tensor<1, dim> g = q2.shape_grad(a, point[q]);
        for (unsigned int d = 0; d < dim; ++d)
          dNu[q][d][a] = g[d];
      }
      for (unsigned int a = 0; a < n_p; ++a)
      {
        Np[q][a]               = q1.shape_value(a, point[q]);
        const Tensor<1, dim> g = q1.shape_grad(a, point[q]);
        for (unsigned int d = 0; d < dim; ++d)
          dNp[q][d][a] = g[d];
      }
    }
  }

  template <int dim>
  bool CellAssemblyData<dim>::csr_values(const MatrixType  &matrix,
                                         const unsigned int row_block,
                                         const unsigned int column_block,
                                         double           *&values)
  {
    const Epetra_CrsMatrix &m
      = matrix.block(row_block, column_block).trilinos_matrix();
    int *offset = nullptr, *indices = nullptr;
    values = nullptr;
    return m.StorageOptimized()
           && m.ExtractCrsDataPointers(offset, indices, values) == 0;
  }

  namespace
  {
    // Affine cell: x = x0 + J xi, with the columns of J the edges from
    // vertex 0 along each unit direction; every vertex must sit where the
    // map puts it.
    template <int dim>
    bool affine_map(const typename DoFHandler<dim>::active_cell_iterator &cell,
                    Point<dim>                                           &x0,
                    Tensor<2, dim>                                       &J)
    {
      x0 = cell->vertex(0);
      for (unsigned int d = 0; d < dim; ++d)
      {
        const Tensor<1, dim> edge = cell->vertex(1u << d) - x0;
        for (unsigned int e = 0; e < dim; ++e)
          J[e][d] = edge[e];
      }
      const double tolerance = 1e-12 * cell->diameter();
      for (const unsigned int v : GeometryInfo<dim>::vertex_indices())
      {
        Point<dim> xi;
        for (unsigned int d = 0; d < dim; ++d)
          xi[d] = (v >> d) & 1u;
        if ((cell->vertex(v) - (x0 + J * xi)).norm() > tolerance)
          return false;
      }
      return true;
    }
  } // namespace

  template <int dim>
  void CellAssemblyData<dim>::reinit(
    const DoFHandler<dim>           &dof_handler,
    const AffineConstraints<double> &zero_constraints,
    const MatrixType                &matrix,
    const VectorType                &ghosted,
    const VectorType                &owned)
  {
    using int_type = TrilinosWrappers::types::int_type;
    cell_data.clear();
    positions.clear();
    entries.clear();
    const unsigned int n_blocks = ghosted.n_blocks();
    AssertThrow(n_blocks <= 2, ExcNotImplemented());
    std::vector<types::global_dof_index> block_start(n_blocks + 1, 0);
    for (unsigned int b = 0; b < n_blocks; ++b)
      block_start[b + 1] = block_start[b] + ghosted.block(b).size();
    const auto block_of = [&](const types::global_dof_index g)
    {
      unsigned int b = 0;
      while (b + 1 < n_blocks && g >= block_start[b + 1])
        ++b;
      return b;
    };

    // CSR row offsets and local column indices of every block.
    struct Csr
    {
      const Epetra_CrsMatrix *matrix = nullptr;
      int                    *offset = nullptr, *indices = nullptr;
      double                 *values = nullptr;
    };
    std::vector<Csr> csr(n_blocks * n_blocks);
    bool             have_csr = true;
    for (unsigned int b = 0; b < n_blocks * n_blocks; ++b)
    {
      csr[b].matrix
        = &matrix.block(b / n_blocks, b % n_blocks).trilinos_matrix();
      have_csr = have_csr && csr[b].matrix->StorageOptimized()
                 && csr[b].matrix->ExtractCrsDataPointers(csr[b].offset,
                                                          csr[b].indices,
                                                          csr[b].values)
                      == 0;
    }
    // The position of global entry (r, c) in its block's CSR values.
    const auto position_of = [&](const types::global_dof_index r,
                                 const types::global_dof_index c,
                                 unsigned int                 &block)
    {
      const unsigned int br = block_of(r), bc = block_of(c);
      block          = br * n_blocks + bc;
      const Csr &m   = csr[block];
      const int  row = m.matrix->RowMap().LID(int_type(r - block_start[br]));
      const int  col = m.matrix->ColMap().LID(int_type(c - block_start[bc]));
      if (row < 0 || col < 0)
        return no_position;
      // Epetra keeps the column indices of a row sorted; the linear search
      // only guards against an unsorted row.
      const int *begin = m.indices + m.offset[row];
      const int *end   = m.indices + m.offset[row + 1];
      const int *p     = std::lower_bound(begin, end, col);
      if (p == end || *p != col)
        p = std::find(begin, end, col);
      return p == end ? no_position : unsigned(p - m.indices);
    };
    const auto owned_index_of = [&](const types::global_dof_index g)
    {
      const unsigned int b = block_of(g);
      return owned.block(b).trilinos_vector().Map().LID(
        int_type(g - block_start[b]));
    };

    const FiniteElement<dim>            &fe = dof_handler.get_fe();
    std::vector<types::global_dof_index> dofs(n_dc);
    // Per local DoF: the global DoFs it adds to, with their weights.
    std::array<std::vector<std::pair<types::global_dof_index, double>>, n_dc>
      targets;
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      Cell c;
      c.cell   = cell;
      c.affine = affine_map<dim>(cell, c.x0, c.jacobian);
      if (c.affine)
      {
        c.det              = std::abs(determinant(c.jacobian));
        c.inverse_jacobian = invert(c.jacobian);
        c.diagonal         = true;
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int e = 0; e < dim; ++e)
            if (d != e && c.jacobian[d][e] != 0.)
              c.diagonal = false;
      }
      cell->get_dof_indices(dofs);
      bool constrained = false, owned_targets = have_csr;
      for (unsigned int k = 0; k < n_dc; ++k)
      {
        const auto g = dofs[k];
        c.dofs[k]    = g;
        c.block[k]   = block_of(g);
        const int lg = ghosted.block(c.block[k])
                         .trilinos_vector()
                         .Map()
                         .LID(int_type(g - block_start[c.block[k]]));
        AssertThrow(lg >= 0, ExcInternalError());
        c.ghosted_index[k] = lg;
        const int lo       = owned_index_of(g);
        c.owned_index[k]   = lo >= 0 ? lo : 0;
        targets[k].clear();
        if (zero_constraints.is_constrained(g))
        {
          constrained = true;
          if (const auto *line = zero_constraints.get_constraint_entries(g))
            for (const auto &e : *line)
              targets[k].emplace_back(e.first, e.second);
        }
        else
          targets[k].emplace_back(g, 1.);
        for (const auto &t : targets[k])
          owned_targets = owned_targets && owned_index_of(t.first) >= 0;
      }

      const auto pressure_pair = [&](unsigned int i, unsigned int j)
      {
        return fe.system_to_component_index(i).first == dim
               && fe.system_to_component_index(j).first == dim;
      };
      c.scatter = Scatter::generic;
      if (owned_targets && !constrained)
      {
        c.scatter      = Scatter::direct;
        c.first_matrix = positions.size();
        for (unsigned int i = 0; i < n_dc && c.scatter == Scatter::direct; ++i)
          for (unsigned int j = 0; j < n_dc; ++j)
          {
            unsigned int block;
            const auto   p = position_of(dofs[i], dofs[j], block);
            // Pressure-pressure entries are not in the pattern (and stay
            // zero); any other missing entry forbids this path.
            if (p == no_position && !pressure_pair(i, j))
            {
              c.scatter = Scatter::generic;
              break;
            }
            positions.push_back(p);
          }
        if (c.scatter != Scatter::direct)
          positions.resize(c.first_matrix);
      }
      else if (owned_targets)
      {
        c.scatter      = Scatter::condensed;
        c.first_matrix = entries.size();
        for (unsigned int i = 0; i < n_dc && c.scatter != Scatter::generic; ++i)
          for (unsigned int j = 0; j < n_dc; ++j)
          {
            if (pressure_pair(i, j))
              continue;
            for (const auto &r : targets[i])
              for (const auto &s : targets[j])
              {
                unsigned int block;
                const auto   p = position_of(r.first, s.first, block);
                if (p == no_position)
                {
                  c.scatter = Scatter::generic;
                  break;
                }
                entries.push_back(
                  {i * n_dc + j, block, p, r.second * s.second});
              }
          }
        c.n_matrix       = entries.size() - c.first_matrix;
        c.first_diagonal = entries.size();
        for (unsigned int i = 0; i < n_dc && c.scatter != Scatter::generic; ++i)
          if (zero_constraints.is_constrained(dofs[i]))
          {
            unsigned int block;
            const auto   p = position_of(dofs[i], dofs[i], block);
            if (p == no_position)
              c.scatter = Scatter::generic;
            entries.push_back({i, block, p, 1.});
          }
        c.n_diagonal   = entries.size() - c.first_diagonal;
        c.first_vector = entries.size();
        for (unsigned int i = 0; i < n_dc; ++i)
          for (const auto &r : targets[i])
            entries.push_back({i,
                               block_of(r.first),
                               unsigned(owned_index_of(r.first)),
                               r.second});
        c.n_vector = entries.size() - c.first_vector;
        if (c.scatter == Scatter::generic)
          entries.resize(c.first_matrix);
      }
      cell_data.push_back(c);
    }
  }

  template struct TaylorHoodReference<2>;
  template struct TaylorHoodReference<3>;
  template class CellAssemblyData<2>;
  template class CellAssemblyData<3>;
} // namespace slump::fem
