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
// cells). Cells that want the finest level are refined up to the maximum
// level, all others coarsened down to the minimum level, one level per
// adaptation (p4est keeps the 2:1 balance). Between two adaptations the
// interface moves by at most CFL * n_steps finest cells, so the band must
// satisfy w > CFL * interval (checked by check_band_width()).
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

      static void declare_parameters(dealii::ParameterHandler &prm);

      void parse_parameters(dealii::ParameterHandler &prm);

      /// Throws unless the band is wider than the distance the interface
      /// travels between two adaptations at Courant number @p cfl
      /// (cfl * interval finest cells).
      void check_band_width(const double cfl) const;
    };


    /// Set refinement/coarsening flags on the locally owned cells from the
    /// level set (replacing flags already set on them). Returns the global
    /// number of flagged cells.
    template <int dim>
    unsigned int mark_interface_cells(
      dealii::parallel::distributed::Triangulation<dim> &tria,
      const LevelSet<dim>                               &level_set,
      const InterfaceRefinementParameters               &parameters);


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
