#pragma once

// Precomputed data of the Taylor-Hood (Q2-Q1) assembly, so that a nonlinear
// iteration costs little more than its arithmetic:
//
//   TaylorHoodReference  the shape values and reference gradients of the
//                        scalar Q2 and Q1 functions at the Gauss points,
//                        tabulated once, and the map between the FESystem's
//                        local DoFs and (component, scalar function);
//   CellAssemblyData     per locally owned cell and mesh: whether the cell is
//                        affine (a parallelogram / parallelepiped: then the
//                        gradients are J^-T times the reference ones and JxW
//                        is |det J| w_q, with no FEValues), the cell's DoFs
//                        and their local indices in the ghosted vectors, and
//                        where its local matrix and vector entries go: for a
//                        cell whose DoFs and the DoFs they are constrained
//                        to are all owned, the position of every
//                        contribution in the CSR storage of the system
//                        matrix and in the owned vector, with the weights of
//                        the constraints (hanging nodes; Dirichlet rows get
//                        the diagonal AffineConstraints would give them), so
//                        that these cells add their contributions directly;
//                        the other cells go through
//                        AffineConstraints::distribute_local_to_global;
//   QuadratureState      the state at every quadrature point of the last
//                        residual evaluation (u, grad u, rho, eta and its
//                        derivatives), from which the matrix of that
//                        linearisation is assembled without evaluating the
//                        material again.
//
// Everything is rebuilt by NavierStokesSolver::setup_dofs() (a new mesh or
// a new matrix); the CSR positions refer to the matrix's storage, which a
// fixed sparsity pattern keeps in place.

#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>

#include <slump/fem/types.h>

#include <array>
#include <vector>

namespace slump::fem
{
  template <int dim> struct TaylorHoodReference
  {
    static constexpr unsigned int n_u  = dim == 2 ? 9 : 27; // Q2 per comp.
    static constexpr unsigned int n_p  = dim == 2 ? 4 : 8;  // Q1
    static constexpr unsigned int n_q  = dim == 2 ? 9 : 27; // QGauss(3)
    static constexpr unsigned int n_dc = dim * n_u + n_p;   // DoFs per cell

    TaylorHoodReference(const dealii::FESystem<dim>   &fe,
                        const dealii::Quadrature<dim> &quadrature);

    /// Local DoF k of the FESystem: component (0..dim-1 velocity, dim the
    /// pressure) and the index of its scalar shape function.
    std::array<unsigned int, n_dc> component, index;
    /// The local DoF of (component, scalar function).
    std::array<std::array<unsigned int, n_u>, dim> velocity_dof;
    std::array<unsigned int, n_p>                  pressure_dof;

    /// Values and reference gradients (component d, function a) at the
    /// quadrature points.
    std::array<std::array<double, n_u>, n_q>                  Nu;
    std::array<std::array<double, n_p>, n_q>                  Np;
    std::array<std::array<std::array<double, n_u>, dim>, n_q> dNu;
    std::array<std::array<std::array<double, n_p>, dim>, n_q> dNp;
    std::array<double, n_q>                                   weight;
    std::array<dealii::Point<dim>, n_q>                       point;
  };

  template <int dim> class CellAssemblyData
  {
  public:
    using Reference                    = TaylorHoodReference<dim>;
    static constexpr unsigned int n_dc = Reference::n_dc;

    /// How a cell's local matrix and vectors reach the global ones.
    enum class Scatter : unsigned char
    {
      direct,    // no constraint: one position per entry
      condensed, // constraints resolved into weighted positions
      generic    // AffineConstraints::distribute_local_to_global
    };

    struct Cell
    {
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      /// Affine: x = x0 + J xi; inverse_jacobian = J^-1, det = |det J|;
      /// diagonal: J is diagonal (an axis-aligned box).
      bool                   affine = false, diagonal = false;
      dealii::Point<dim>     x0;
      dealii::Tensor<2, dim> jacobian, inverse_jacobian;
      double                 det     = 0.;
      Scatter                scatter = Scatter::generic;
      /// direct: the first of n_dc^2 matrix positions; condensed: the range
      /// of matrix, diagonal and vector entries.
      unsigned int first_matrix = 0, n_matrix = 0;
      unsigned int first_diagonal = 0, n_diagonal = 0;
      unsigned int first_vector = 0, n_vector = 0;
      std::array<dealii::types::global_dof_index, n_dc> dofs;
      /// Block and local index of each DoF in the ghosted vectors, and in
      /// the owned vectors (direct cells).
      std::array<unsigned int, n_dc> block, ghosted_index, owned_index;
    };

    /// A weighted contribution of local entry `local` (i n_dc + j for the
    /// matrix, i for vectors) to position `position` of block `block`
    /// (bi n_blocks + bj for the matrix).
    struct Entry
    {
      unsigned int local, block, position;
      double       weight;
    };

    /// Collect the locally owned cells of dof_handler (in the order of its
    /// active-cell iterators) and their data, with the CSR positions of
    /// matrix (reinit'ed with its final pattern); ghosted / owned: vectors
    /// with the layouts used.
    void reinit(const dealii::DoFHandler<dim>           &dof_handler,
                const dealii::AffineConstraints<double> &zero_constraints,
                const MatrixType                        &matrix,
                const VectorType                        &ghosted,
                const VectorType                        &owned);

    const std::vector<Cell> &cells() const
    {
      return cell_data;
    }

    /// Direct cell c: positions of its n_dc x n_dc local entries
    /// (row-major, FESystem order) in the values of matrix block (block[i],
    /// block[j]); no_position for the pressure-pressure entries the pattern
    /// does not hold.
    const unsigned int *matrix_positions(const Cell &c) const
    {
      return positions.data() + c.first_matrix;
    }
    const Entry *matrix_entries(const Cell &c) const
    {
      return entries.data() + c.first_matrix;
    }
    /// Condensed cell: the constrained local DoFs (local = i) and the
    /// position of their diagonal entry.
    const Entry *diagonal_entries(const Cell &c) const
    {
      return entries.data() + c.first_diagonal;
    }
    const Entry *vector_entries(const Cell &c) const
    {
      return entries.data() + c.first_vector;
    }

    static constexpr unsigned int no_position = ~0u;

    /// The CSR values of block (row_block, column_block) when Epetra keeps
    /// them in one array (optimised storage), the positions refer to it.
    static bool csr_values(const MatrixType &matrix,
                           unsigned int      row_block,
                           unsigned int      column_block,
                           double          *&values);

  private:
    std::vector<Cell>         cell_data;
    std::vector<unsigned int> positions;
    std::vector<Entry>        entries;
  };

  /// The solution-dependent state at the quadrature points of every locally
  /// owned cell (in CellAssemblyData's order), from the last residual
  /// evaluation: the linearisation point of the next matrix.
  template <int dim> struct QuadratureState
  {
    static constexpr unsigned int n_q = TaylorHoodReference<dim>::n_q;
    struct Point
    {
      dealii::Tensor<1, dim> u;
      dealii::Tensor<2, dim> grad_u;
      double                 rho = 0., eta = 0.;
      double                 eta_strain_rate = 0.; // d eta / d gamma_dot
      double                 eta_pressure    = 0.; // d eta / d p
      double                 JxW             = 0.;
    };
    std::vector<std::array<Point, n_q>> cells;
    /// Set by a residual evaluation, cleared by a new mesh.
    bool valid = false;
  };
} // namespace slump::fem
