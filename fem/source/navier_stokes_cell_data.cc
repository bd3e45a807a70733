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
    // Where the entries of the block matrix and the block vectors live: the
    // block of a global DoF, the position of entry (r, c) in its block's
    // CSR values (Epetra's optimised storage), and the local index of a DoF
    // in the ghosted and the owned vectors.
    class BlockLayout
    {
    public:
      using int_type = TrilinosWrappers::types::int_type;

      BlockLayout(const MatrixType &matrix,
                  const VectorType &ghosted_vector,
                  const VectorType &owned_vector)
          : n_blocks(ghosted_vector.n_blocks())
          , block_start(n_blocks + 1, 0)
          , csr(n_blocks * n_blocks)
          , ghosted(ghosted_vector)
          , owned(owned_vector)
      {
        AssertThrow(n_blocks <= 2, ExcNotImplemented());
        for (unsigned int b = 0; b < n_blocks; ++b)
          block_start[b + 1] = block_start[b] + ghosted.block(b).size();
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
      }

      /// Whether every block keeps its CSR values in one array.
      bool has_csr() const
      {
        return have_csr;
      }

      unsigned int block_of(const types::global_dof_index g) const
      {
        unsigned int b = 0;
        while (b + 1 < n_blocks && g >= block_start[b + 1])
          ++b;
        return b;
      }

      /// The position of global entry (r, c) in its block's CSR values
      /// (block = row block n_blocks + column block), or no_position.
      unsigned int position_of(const types::global_dof_index r,
                               const types::global_dof_index c,
                               unsigned int                 &block) const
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
      }

      int ghosted_index_of(const types::global_dof_index g) const
      {
        const unsigned int b = block_of(g);
        return ghosted.block(b).trilinos_vector().Map().LID(
          int_type(g - block_start[b]));
      }

      int owned_index_of(const types::global_dof_index g) const
      {
        const unsigned int b = block_of(g);
        return owned.block(b).trilinos_vector().Map().LID(
          int_type(g - block_start[b]));
      }

      static constexpr unsigned int no_position = ~0u;

    private:
      struct Csr
      {
        const Epetra_CrsMatrix *matrix = nullptr;
        int                    *offset = nullptr, *indices = nullptr;
        double                 *values = nullptr;
      };
      const unsigned int                   n_blocks;
      std::vector<types::global_dof_index> block_start;
      std::vector<Csr>                     csr;
      bool                                 have_csr = true;
      const VectorType                    &ghosted, &owned;
    };

    // Per local DoF of a cell: the global DoFs it adds to, with weights
    // (itself with 1, or a constraint's entries).
    template <int dim>
    using Targets
      = std::array<std::vector<std::pair<types::global_dof_index, double>>,
                   CellAssemblyData<dim>::n_dc>;

    // Whether local entries (i, j) are both pressure functions (entries the
    // pattern leaves out).
    template <int dim>
    bool pressure_pair(const FiniteElement<dim> &fe,
                       const unsigned int        i,
                       const unsigned int        j)
    {
      return fe.system_to_component_index(i).first == dim
             && fe.system_to_component_index(j).first == dim;
    }

    // The geometry, DoFs and their indices of one cell, and its targets;
    // returns whether any DoF is constrained, and in owned_targets whether
    // every target is owned (and the matrix has CSR storage).
    template <int dim>
    bool
    describe_cell(const typename DoFHandler<dim>::active_cell_iterator &cell,
                  const AffineConstraints<double>      &zero_constraints,
                  const BlockLayout                    &layout,
                  typename CellAssemblyData<dim>::Cell &c,
                  Targets<dim>                         &targets,
                  bool                                 &owned_targets)
    {
      constexpr unsigned int n_dc = CellAssemblyData<dim>::n_dc;
      c.cell                      = cell;
      c.affine                    = affine_map<dim>(cell, c.x0, c.jacobian);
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
      std::vector<types::global_dof_index> dofs(n_dc);
      cell->get_dof_indices(dofs);
      bool constrained = false;
      owned_targets    = layout.has_csr();
      for (unsigned int k = 0; k < n_dc; ++k)
      {
        const auto g = dofs[k];
        c.dofs[k]    = g;
        c.block[k]   = layout.block_of(g);
        const int lg = layout.ghosted_index_of(g);
        AssertThrow(lg >= 0, ExcInternalError());
        c.ghosted_index[k] = lg;
        const int lo       = layout.owned_index_of(g);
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
          owned_targets = owned_targets && layout.owned_index_of(t.first) >= 0;
      }
      return constrained;
    }

    // A cell without constraints: one CSR position per local entry, or
    // false (positions left as they were) when an entry other than a
    // pressure pair is missing from the pattern.
    template <int dim>
    bool add_direct_positions(const typename CellAssemblyData<dim>::Cell &c,
                              const FiniteElement<dim>                   &fe,
                              const BlockLayout         &layout,
                              std::vector<unsigned int> &positions)
    {
      constexpr unsigned int n_dc  = CellAssemblyData<dim>::n_dc;
      const std::size_t      first = positions.size();
      for (unsigned int i = 0; i < n_dc; ++i)
        for (unsigned int j = 0; j < n_dc; ++j)
        {
          unsigned int block;
          const auto   p = layout.position_of(c.dofs[i], c.dofs[j], block);
          if (p == BlockLayout::no_position && !pressure_pair(fe, i, j))
          {
            positions.resize(first);
            return false;
          }
          positions.push_back(p);
        }
      return true;
    }

    // A cell with constraints: the weighted positions of its matrix
    // entries, the diagonal entries of its constrained DoFs and its vector
    // entries (the ranges recorded in c), or false (entries left as they
    // were) when a position is missing from the pattern.
    template <int dim>
    bool add_condensed_entries(
      typename CellAssemblyData<dim>::Cell               &c,
      const Targets<dim>                                 &targets,
      const AffineConstraints<double>                    &zero_constraints,
      const FiniteElement<dim>                           &fe,
      const BlockLayout                                  &layout,
      std::vector<typename CellAssemblyData<dim>::Entry> &entries)
    {
      constexpr unsigned int n_dc = CellAssemblyData<dim>::n_dc;
      c.first_matrix              = entries.size();
      const auto missing          = [&]()
      {
        entries.resize(c.first_matrix);
        return false;
      };
      for (unsigned int i = 0; i < n_dc; ++i)
        for (unsigned int j = 0; j < n_dc; ++j)
        {
          if (pressure_pair(fe, i, j))
            continue;
          for (const auto &r : targets[i])
            for (const auto &s : targets[j])
            {
              unsigned int block;
              const auto   p = layout.position_of(r.first, s.first, block);
              if (p == BlockLayout::no_position)
                return missing();
              entries.push_back({i * n_dc + j, block, p, r.second * s.second});
            }
        }
      c.n_matrix       = entries.size() - c.first_matrix;
      c.first_diagonal = entries.size();
      for (unsigned int i = 0; i < n_dc; ++i)
        if (zero_constraints.is_constrained(c.dofs[i]))
        {
          unsigned int block;
          const auto   p = layout.position_of(c.dofs[i], c.dofs[i], block);
          if (p == BlockLayout::no_position)
            return missing();
          entries.push_back({i, block, p, 1.});
        }
      c.n_diagonal   = entries.size() - c.first_diagonal;
      c.first_vector = entries.size();
      for (unsigned int i = 0; i < n_dc; ++i)
        for (const auto &r : targets[i])
          entries.push_back({i,
                             layout.block_of(r.first),
                             unsigned(layout.owned_index_of(r.first)),
                             r.second});
      c.n_vector = entries.size() - c.first_vector;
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
    static_assert(BlockLayout::no_position == no_position);
    cell_data.clear();
    positions.clear();
    entries.clear();
    const BlockLayout         layout(matrix, ghosted, owned);
    const FiniteElement<dim> &fe = dof_handler.get_fe();
    Targets<dim>              targets;
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      Cell       c;
      bool       owned_targets = false;
      const bool constrained   = describe_cell<dim>(
        cell, zero_constraints, layout, c, targets, owned_targets);
      // The fastest scatter this cell allows (see Scatter).
      c.scatter = Scatter::generic;
      if (owned_targets && !constrained)
      {
        c.first_matrix = positions.size();
        if (add_direct_positions<dim>(c, fe, layout, positions))
          c.scatter = Scatter::direct;
      }
      else if (owned_targets
               && add_condensed_entries<dim>(
                 c, targets, zero_constraints, fe, layout, entries))
        c.scatter = Scatter::condensed;
      cell_data.push_back(c);
    }
  }

  template struct TaylorHoodReference<2>;
  template struct TaylorHoodReference<3>;
  template class CellAssemblyData<2>;
  template class CellAssemblyData<3>;
} // namespace slump::fem
