#pragma once

// Interface capturing for the two-phase (granular + air) continuum column: a
// signed-distance level set phi (negative in the granular phase, positive in
// the air, see phase_indicator.h) on the flow's
// parallel::distributed::Triangulation, advected by the flow velocity.
//
// Method (doc/level_set.md has the details and the test figures):
//
// * Transport  d phi/dt + u . grad phi = 0  with continuous FE_Q(p) elements
//   (p = 2 by default, the velocity's degree) and residual-based SUPG
//   stabilisation: the Galerkin test function v is replaced by
//   v + tau u . grad v, tau = ((2/dt)^2 + (2|u|/h_K)^2)^(-1/2), h_K = cell
//   size / p (Tezduyar's transient tau). Since the whole strong residual
//   (time derivative included) multiplies the stabilisation, the scheme is
//   consistent.
// * Time: BDF2 with variable step and a BDF1 start,
//     d phi/dt ~ a0 phi^{n+1} + a1 phi^n + a2 phi^{n-1},
//     a0 = (1 + 2 r)/((1 + r) dt), a1 = -(1 + r)/dt, a2 = r^2/((1 + r) dt),
//     r = dt / dt_old (BDF1: a0 = 1/dt, a1 = -1/dt, a2 = 0),
//   the same coefficients as the flow's BDF scheme (Lethe's bdf
//   coefficients). The velocity is the one at t^{n+1}.
// * Linear solve: GMRES (Trilinos matrix) with ILU or AMG.
// * Reinitialisation (every N steps): geometric. The zero contour of the FE
//   field is sampled in every cut cell by Newton projection of a lattice of
//   points onto phi_h = 0; each sample carries its unit normal. Every DoF
//   then receives sign(phi_h) times its distance to the sampled interface,
//   measured to the small tangent disks (segments in 2-D) centred at the
//   samples (found by an R-tree query of the nearest samples, gathered over
//   all MPI ranks). The sign is never changed, so a DoF cannot cross the
//   interface; the values near the interface are exact distances to the
//   old zero contour up to the tangent-disk error kappa r^2/2 (r ~ h/5).
//   By default the DoFs of the cells the contour cuts keep their values
//   (only the others receive their distance): phi_h on a cut cell is then
//   unchanged, so the zero contour, which lies in the cut cells only, does
//   not move at all. Resetting the cut cells too (the other choice) moves
//   the contour by the interpolation error of the distance function, which
//   is small on a smooth interface but not at a corner: there the distance
//   has a kink that no polynomial follows, and a convex corner (the top of
//   a standing column) bulges outwards by about 3e-3 of its height at
//   every reinitialisation (doc/level_set.md). The BDF history vector is
//   shifted by the same correction (phi^{n-1} += phi^n_new - phi^n) so
//   that the discrete time derivative is not polluted by the
//   reinitialisation.
//   Limitation: cells must be parallelograms/parallelepipeds (affine
//   mapping), as produced by subdivided hyper-rectangles and their
//   refinements.
// * Measures: the sharp granular area/volume int 1{phi_h < 0} with Saye's
//   high-order quadrature on cut cells (NonMatching::
//   DiscreteQuadratureGenerator), its first moments (centroid), and the
//   smoothed int H_eps(phi_h).

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <slump/fem/phase_indicator.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace slump
{
  namespace fem
  {
    /// Parameters of the level set; subsection "Level set".
    struct LevelSetParameters
    {
      enum class Preconditioner
      {
        ilu,
        amg
      };

      unsigned int fe_degree                 = 2;
      unsigned int bdf_order                 = 2;
      double       supg_factor               = 1.;
      unsigned int reinitialization_interval = 10;
      unsigned int reinitialization_samples  = 0; // 0: 2 fe_degree + 1
      /// Keep the values of phi on the cells the zero contour cuts when
      /// reinitialising (only the other DoFs receive their distance), so
      /// that the contour does not move at all.
      bool           reinitialization_keeps_cut_cells = true;
      Preconditioner preconditioner                   = Preconditioner::ilu;
      double         linear_solver_tolerance          = 1e-10;
      unsigned int   max_linear_iterations            = 1000;
      PhaseIndicator phase;

      /// Declares the subsection "Level set" and its entries.
      static void declare_parameters(dealii::ParameterHandler &prm);

      /// Reads the subsection "Level set".
      void parse_parameters(dealii::ParameterHandler &prm);
    };


    /// Exact signed distance to the box [lower, upper] (the column
    /// rectangle [0, R0] x [0, H0] of the paper), negative inside.
    template <int dim> class SignedDistanceBox : public dealii::Function<dim>
    {
    public:
      SignedDistanceBox(const dealii::Point<dim> &lower,
                        const dealii::Point<dim> &upper);

      double value(const dealii::Point<dim> &p,
                   const unsigned int        component = 0) const override;

    private:
      const dealii::Point<dim> lower, upper;
    };


    /// Exact signed distance to a sphere (circle in 2-D), negative inside.
    template <int dim> class SignedDistanceSphere : public dealii::Function<dim>
    {
    public:
      SignedDistanceSphere(const dealii::Point<dim> &center,
                           const double              radius);

      double value(const dealii::Point<dim> &p,
                   const unsigned int        component = 0) const override;

    private:
      const dealii::Point<dim> center;
      const double             radius;
    };


    /// Sharp granular area (volume in 3-D) and its centroid.
    template <int dim> struct GranularMoments
    {
      double             area = 0.;
      dealii::Point<dim> centroid;
    };


    template <int dim> class LevelSet
    {
    public:
      using VectorType = dealii::TrilinosWrappers::MPI::Vector;
      using CellIterator =
        typename dealii::DoFHandler<dim>::active_cell_iterator;
      /// Fills the velocities at the quadrature points of a cell.
      using VelocityEvaluator
        = std::function<void(const CellIterator &,
                             const std::vector<dealii::Point<dim>> &,
                             std::vector<dealii::Tensor<1, dim>> &)>;

      LevelSet(const dealii::parallel::distributed::Triangulation<dim> &tria,
               const LevelSetParameters &parameters);

      /// Distribute the DoFs on the current mesh, build the hanging-node
      /// constraints, the sparsity pattern and the vectors (zeroed).
      void setup_dofs();

      /// Interpolate phi0 (setup_dofs() first), reset the time history (the
      /// next step is BDF1) and optionally reinitialise it to a signed
      /// distance.
      void set_initial_condition(const dealii::Function<dim> &phi0,
                                 const bool reinitialize = false);

      /// BDF coefficients {a0, a1, a2} of d phi/dt ~ a0 phi^{n+1} + a1 phi^n
      /// + a2 phi^{n-1} for order 1 or 2, step dt and previous step dt_old.
      static std::array<double, 3> bdf_coefficients(const unsigned int order,
                                                    const double       dt,
                                                    const double       dt_old);

      /// Advance from t^n to t^{n+1} = t^n + dt with a velocity given as a
      /// Function with dim components (its time is set to t^{n+1}).
      /// Reinitialises when the step number is a multiple of the interval.
      /// Returns the number of GMRES iterations.
      unsigned int advance(const double dt, dealii::Function<dim> &velocity);

      /// Same with the velocity of a finite-element flow field on the same
      /// triangulation: the first dim components of flow_dof_handler's
      /// FESystem (Taylor-Hood: block 0), @p flow_solution with ghosts, taken
      /// as the velocity at t^{n+1}.
      unsigned int
      advance(const double                   dt,
              const dealii::DoFHandler<dim> &flow_dof_handler,
              const dealii::TrilinosWrappers::MPI::BlockVector &flow_solution);

      /// Generic version: any evaluator of the velocity at the quadrature
      /// points of a cell.
      unsigned int advance(const double dt, const VelocityEvaluator &velocity);

      /// Geometric reinitialisation to a signed distance (see above).
      void reinitialize();

      /// Sharp granular area/volume int 1{phi_h < 0} dx and its centroid.
      GranularMoments<dim> granular_moments() const;

      double granular_area() const
      {
        return granular_moments().area;
      }

      /// int H_eps(phi_h) dx.
      double smoothed_granular_area() const;

      /// Absolute half-width eps of the smoothed Heaviside.
      double smoothing_width() const
      {
        return parameters.phase.smoothing_width * minimal_cell_size;
      }

      /// H_eps(phi) with the current eps.
      double heaviside(const double phi) const
      {
        return smoothed_heaviside(phi, smoothing_width());
      }

      /// Points on the zero contour of phi_h (sampled as for the
      /// reinitialisation), gathered from all ranks.
      std::vector<dealii::Point<dim>> interface_points() const;

      /// The largest x of interface_points(), sampling only the cut cells
      /// that can hold it (collective; -infinity without an interface).
      double rightmost_interface_x() const;

      /// Register phi^n and phi^{n-1} for transfer; call after the
      /// refinement flags are set, before
      /// Triangulation::execute_coarsening_and_refinement().
      void prepare_for_coarsening_and_refinement();

      /// After execute_coarsening_and_refinement(): setup_dofs() and
      /// interpolate the history into the new mesh.
      void finish_coarsening_and_refinement();

      /// Replace phi^n by @p phi (a vector with the owned layout of this
      /// level set, ghosted or not). With @p reset_history the next step is
      /// BDF1 (phi^{n-1} = phi^n); otherwise phi^{n-1} is kept.
      void set_solution(const VectorType &phi, const bool reset_history = true);

      /// Checkpointing, step 1: register phi^n and phi^{n-1} with the
      /// triangulation's next save() (after any other
      /// prepare_for_serialization() of the caller; deserialize() must then
      /// be called in the same order).
      void prepare_for_serialization() const;

      /// Checkpointing, step 2: after Triangulation::load(), set up the DoFs
      /// and read phi^n and phi^{n-1} back. Restore the time state with
      /// set_time_state().
      void deserialize();

      /// {time, previous step, step number, steps since the initial
      /// condition}: everything besides the two vectors that the BDF2
      /// restart needs to continue exactly.
      std::array<double, 4> get_time_state() const;

      void set_time_state(const std::array<double, 4> &state);

      const dealii::DoFHandler<dim> &get_dof_handler() const
      {
        return dof_handler;
      }

      const dealii::FE_Q<dim> &get_fe() const
      {
        return fe;
      }

      const dealii::Mapping<dim> &get_mapping() const
      {
        return mapping;
      }

      const dealii::AffineConstraints<double> &get_constraints() const
      {
        return constraints;
      }

      /// phi^n with ghost values.
      const VectorType &solution() const
      {
        return current;
      }

      /// phi^{n-1} with ghost values (BDF2 history).
      const VectorType &old_solution() const
      {
        return old;
      }

      double time() const
      {
        return current_time;
      }

      unsigned int step_number() const
      {
        return n_steps;
      }

      /// Smallest cell edge of the mesh (used for eps).
      double minimal_cell_edge() const
      {
        return minimal_cell_size;
      }

      const LevelSetParameters &get_parameters() const
      {
        return parameters;
      }

    private:
      struct InterfaceSample
      {
        dealii::Point<dim>     point;
        dealii::Tensor<1, dim> normal;
        double                 radius;
      };

      /// Starting points of the contour samples per cell direction.
      unsigned int samples_per_direction() const;

      /// The starting points in the unit cell (cell-centred lattice).
      std::vector<dealii::Point<dim>> sample_lattice() const;

      /// Appends the samples of the zero contour in a cut cell: the
      /// Newton projections onto phi_h = 0 of the starting points @p lattice
      /// (sample_lattice()).
      void sample_cut_cell(
        const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
        const std::vector<dealii::Point<dim>>                        &lattice,
        std::vector<InterfaceSample> &samples) const;

      /// Samples of the zero contour on the locally owned cut cells; with
      /// @p rightmost_only, on those cells only that can hold the sample of
      /// largest x (the cells whose right edge lies beyond it).
      std::vector<InterfaceSample> local_interface_samples(bool rightmost_only
                                                           = false) const;

      /// All ranks' samples.
      std::vector<InterfaceSample> gather_interface_samples() const;

      /// Copies phi into `updated` on every locally owned DoF of a cell cut
      /// by the zero contour and marks it done (reinitialisation that keeps
      /// the contour).
      void keep_cut_cell_values(VectorType        &updated,
                                std::vector<bool> &done) const;

      void assemble_system(const double dt, const VelocityEvaluator &velocity);

      unsigned int solve();

      MPI_Comm                                                 mpi_communicator;
      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const LevelSetParameters                                 parameters;
      const dealii::FE_Q<dim>                                  fe;
      const dealii::MappingQ<dim>                              mapping;
      dealii::DoFHandler<dim>                                  dof_handler;
      dealii::IndexSet                                         locally_owned;
      dealii::IndexSet                                         locally_relevant;
      dealii::AffineConstraints<double>                        constraints;
      dealii::TrilinosWrappers::SparseMatrix                   system_matrix;
      VectorType                                               system_rhs;
      VectorType current; // phi^n, ghosted
      VectorType old;     // phi^{n-1}, ghosted

      double       current_time      = 0.;
      double       previous_dt       = 0.;
      unsigned int n_steps           = 0;
      unsigned int steps_since_start = 0; // 0: next step BDF1
      double       minimal_cell_size = 0.;

      mutable std::unique_ptr<
        dealii::parallel::distributed::SolutionTransfer<dim, VectorType>>
        transfer;
    };
  } // namespace fem
} // namespace slump
