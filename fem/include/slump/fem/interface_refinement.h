#pragma once

// Adaptive mesh for the two-phase column: the whole granular phase and a band
// around the interface at the finest level, the air coarsened to the minimum
// level (the reference Basilisk code's criterion, which refines the
// interface only, left the column's bulk under-resolved and halved the
// runout; the shear band lives inside the bulk, doc/column.md).
//
// Criterion for an active cell K with nodal level-set values phi_i (a signed
// distance, negative in the granular phase):
//   wants the finest level  <=>  min_i phi_i < b             (whole phase), or
//                                min_i phi_i < b and max_i phi_i > -b  (band
//                                only, "Refine granular phase = false"),
// with the band half-width b = w h_finest (w = "Band width" in finest
// cells). With a static bulk ("Static bulk level" L_s > 0), the granular
// cells outside the band that do not flow want only level L_s: a cell flows
// when the strain rate gamma_dot = sqrt(2 D:D) exceeds "Flowing strain
// rate" at one of its Gauss points, or a face neighbour's does (one cell of
// margin for the shear band's drift between two adaptations; flowing_cells()).
// The plug of the regularised law creeps at gamma_dot ~ |tau| / eta_max,
// below the threshold, so a column that stands, or the dead zone and the
// deposit of one that has collapsed, is resolved at L_s inside and at the
// finest level only along its surface. Each cell is refined or coarsened
// towards the level it wants (the finest, the static bulk's, or the minimum
// level for the air), one level per adaptation (p4est keeps the 2:1 balance).
// Between two adaptations the interface moves by at most CFL * n_steps finest
// cells, so the band must satisfy w > CFL * interval (checked by
// check_band_width()).
//
// Coupling with a flow solver (same triangulation):
//   mark_interface_cells(tria, level_set, parameters);  // + other flags
//   tria.prepare_coarsening_and_refinement();
//   level_set.prepare_for_coarsening_and_refinement();
//   flow_transfer.prepare_for_coarsening_and_refinement({...});
//   tria.execute_coarsening_and_refinement();
//   level_set.finish_coarsening_and_refinement();
//   flow setup + flow_transfer.interpolate({...}, constraints);

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/distributed/tria.h>

#include <slump/fem/level_set.h>
#include <slump/fem/solution_transfer_helper.h>

#include <vector>

namespace slump
{
  namespace fem
  {
    /// Parameters of the interface-following mesh; subsection "Mesh
    /// refinement". Levels count refinements of the coarse mesh.
    struct InterfaceRefinementParameters
    {
      unsigned int minimum_level         = 2;
      unsigned int maximum_level         = 6;
      double       band_width            = 4.;
      bool         refine_granular_phase = true;
      unsigned int interval              = 5;
      /// Level of the granular bulk that does not flow; 0: the whole phase
      /// at the finest level (no static bulk).
      unsigned int static_bulk_level   = 0;
      double       flowing_strain_rate = 0.01;
      /// Time from which the bulk may coarsen (the incipient failure surface
      /// is resolved at the finest level until then).
      double static_bulk_start = 0.5;

      bool has_static_bulk() const
      {
        return static_bulk_level > 0 && static_bulk_level < maximum_level;
      }

      static void declare_parameters(dealii::ParameterHandler &prm);

      void parse_parameters(dealii::ParameterHandler &prm);

      /// Throws unless the band is wider than the distance the interface
      /// travels between two adaptations at Courant number @p cfl
      /// (cfl * interval finest cells).
      void check_band_width(const double cfl) const;
    };


    /// Set refinement/coarsening flags on the locally owned cells from the
    /// level set (replacing flags already set on them). With @p flowing
    /// (indexed by active_cell_index(), from flowing_cells()) and a static
    /// bulk in @p parameters, granular cells outside the band that do not
    /// flow want the static bulk level; without it the whole phase wants
    /// the finest level. Returns the global number of flagged cells.
    template <int dim>
    unsigned int mark_interface_cells(
      dealii::parallel::distributed::Triangulation<dim> &tria,
      const LevelSet<dim>                               &level_set,
      const InterfaceRefinementParameters               &parameters,
      const std::vector<bool>                           *flowing = nullptr);


    /// The cells that flow: gamma_dot = sqrt(2 D(u):D(u)) of the velocity
    /// (components 0..dim-1 of @p solution, a ghosted vector on
    /// @p dof_handler) above @p strain_rate at a Gauss point of the cell or
    /// of a face neighbour. Evaluated on the locally owned and ghost cells;
    /// indexed by active_cell_index().
    template <int dim, typename VectorType>
    std::vector<bool> flowing_cells(const dealii::DoFHandler<dim> &dof_handler,
                                    const VectorType              &solution,
                                    const double                   strain_rate);


    /// One adaptation of a triangulation that carries only the level set
    /// (tests, stand-alone transport): mark, execute, transfer phi^n and
    /// phi^{n-1}. Returns false when no cell was flagged (mesh unchanged).
    template <int dim>
    bool adapt_mesh_to_interface(
      dealii::parallel::distributed::Triangulation<dim> &tria,
      LevelSet<dim>                                     &level_set,
      const InterfaceRefinementParameters               &parameters);


    /// Initial mesh: starting from the current (coarse) mesh, interpolate
    /// phi0 (optionally reinitialised), mark, refine, and repeat until the
    /// marks no longer change the mesh (at most maximum_level + 1 cycles).
    /// Resets the level set's time history. Returns the number of cycles.
    template <int dim>
    unsigned int initial_interface_refinement(
      dealii::parallel::distributed::Triangulation<dim> &tria,
      LevelSet<dim>                                     &level_set,
      const dealii::Function<dim>                       &phi0,
      const InterfaceRefinementParameters               &parameters,
      const bool                                         reinitialize = false);
  } // namespace fem
} // namespace slump
