#include <deal.II/base/mpi.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/vector.h>

#include <slump/fem/interface_refinement.h>
#include <slump/fem/types.h>

#include <algorithm>
#include <cmath>

namespace slump
{
  namespace fem
  {
    using namespace dealii;

    void
    InterfaceRefinementParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Mesh refinement");
      {
        prm.declare_entry("Minimum level",
                          "2",
                          Patterns::Integer(0, 20),
                          "Refinement level of the air far from the interface "
                          "(number of refinements of the coarse mesh).");
        prm.declare_entry("Maximum level",
                          "6",
                          Patterns::Integer(0, 20),
                          "Finest level: the granular phase and the band "
                          "around the interface (the paper's finest cell is "
                          "L_D / 2^8). Must be >= Minimum level.");
        prm.declare_entry(
          "Band width",
          "4",
          Patterns::Double(0.),
          "Half-width of the band kept at the finest level on the air side "
          "of the interface, in finest cells. Must exceed CFL * Refinement "
          "interval so that the interface never leaves the band.");
        prm.declare_entry("Refine granular phase",
                          "true",
                          Patterns::Bool(),
                          "true: the whole granular phase (phi < band) at the "
                          "finest level (needed for the shear band in the "
                          "bulk); false: only the band |phi| < band.");
        prm.declare_entry("Refinement interval",
                          "5",
                          Patterns::Integer(1),
                          "Adapt the mesh every N time steps.");
        prm.declare_entry(
          "Static bulk level",
          "0",
          Patterns::Integer(0, 20),
          "0: the whole granular phase at the finest level (with 'Refine "
          "granular phase'). L between 1 and 'Maximum level' - 1: from "
          "'Static bulk start' on, the granular cells outside the interface "
          "band that do not flow (see 'Flowing strain rate') are kept at "
          "level L, the flowing ones and the band at the finest level "
          "(doc/column.md, the adaptive-mesh study).");
        prm.declare_entry(
          "Flowing strain rate",
          "0.01",
          Patterns::Double(0.),
          "A granular cell flows when gamma_dot = sqrt(2 D:D) exceeds this "
          "(in the units of the run, sqrt(g/H0) in the column's) at one of "
          "its Gauss points or a face neighbour's. Must lie above the creep "
          "of the regularised plug, about rho g H0 / eta_max (5e-3 at "
          "eta_max = 100), and below the shear band's rates (O(1)); the "
          "slow failure of a column near its threshold flows at 1e-2 to "
          "1e-1, and 0.05 stiffened it (doc/column.md).");
        prm.declare_entry(
          "Static bulk start",
          "0.5",
          Patterns::Double(0.),
          "Time from which the static bulk may coarsen: until then the whole "
          "phase stays at the finest level, so that the incipient failure "
          "surface, whose strain rates start from zero, is resolved.");
      }
      prm.leave_subsection();
    }


    void InterfaceRefinementParameters::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Mesh refinement");
      {
        minimum_level         = prm.get_integer("Minimum level");
        maximum_level         = prm.get_integer("Maximum level");
        band_width            = prm.get_double("Band width");
        refine_granular_phase = prm.get_bool("Refine granular phase");
        interval              = prm.get_integer("Refinement interval");
        static_bulk_level     = prm.get_integer("Static bulk level");
        flowing_strain_rate   = prm.get_double("Flowing strain rate");
        static_bulk_start     = prm.get_double("Static bulk start");
      }
      prm.leave_subsection();
      AssertThrow(static_bulk_level == 0
                    || (static_bulk_level >= minimum_level
                        && static_bulk_level < maximum_level),
                  ExcMessage("Mesh refinement: 'Static bulk level' must be 0 "
                             "or lie between 'Minimum level' and 'Maximum "
                             "level' - 1."));
      AssertThrow(minimum_level <= maximum_level,
                  ExcMessage("Mesh refinement: 'Minimum level' must not "
                             "exceed 'Maximum level'."));
      AssertThrow(band_width > 0.,
                  ExcMessage("Mesh refinement: 'Band width' must be > 0."));
    }


    void InterfaceRefinementParameters::check_band_width(const double cfl) const
    {
      AssertThrow(band_width > cfl * interval,
                  ExcMessage(
                    "Mesh refinement: 'Band width' ("
                    + std::to_string(band_width)
                    + " cells) must exceed CFL * 'Refinement interval' "
                      "("
                    + std::to_string(cfl * interval)
                    + ") or the interface can leave the band."));
    }


    template <int dim>
    unsigned int
    mark_interface_cells(parallel::distributed::Triangulation<dim> &tria,
                         const LevelSet<dim>                       &level_set,
                         const InterfaceRefinementParameters       &parameters,
                         const std::vector<bool>                   *flowing)
    {
      const bool static_bulk = flowing && parameters.has_static_bulk();
      const int  finest      = static_cast<int>(parameters.maximum_level);
      const int  coarsest    = static_cast<int>(parameters.minimum_level);
      AssertThrow(&level_set.get_dof_handler().get_triangulation() == &tria,
                  ExcMessage("mark_interface_cells: the level set lives on "
                             "another triangulation."));
      Vector<double> values(level_set.get_fe().n_dofs_per_cell());
      unsigned int   n_flagged = 0;
      for (const auto &cell :
           level_set.get_dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
        {
          cell->get_dof_values(level_set.solution(), values);
          const double min_value
            = *std::min_element(values.begin(), values.end());
          const double max_value
            = *std::max_element(values.begin(), values.end());
          // Finest cell size below this cell.
          const int    level = cell->level();
          const double h_finest
            = cell->minimum_vertex_distance()
              * std::pow(2.,
                         level - static_cast<int>(parameters.maximum_level));
          const double band = parameters.band_width * h_finest;
          // For a distance function phi varies by at most the distance
          // to the nearest node, <= diameter / (2 p), between nodes: the
          // cell meets {phi < band} if min_i phi_i - slack < band. This
          // keeps coarse cells that a small inclusion crosses without a
          // node inside it from being missed.
          const bool whole_phase
            = parameters.refine_granular_phase
              && (!static_bulk || (*flowing)[cell->active_cell_index()]);
          const auto meets_band = [&](const double slack)
          {
            return whole_phase
                     ? (min_value - slack < band)
                     : (min_value - slack < band && max_value + slack > -band);
          };
          const double slack
            = cell->diameter() / (2. * level_set.get_fe().degree);
          // The level this cell wants, and the one its parent would want
          // (twice the slack): coarsen only to a parent that would not be
          // refined again at the next adaptation (hysteresis).
          const auto wanted = [&](const double s)
          {
            if (meets_band(s))
              return finest;
            if (static_bulk && min_value - s < band)
              return static_cast<int>(parameters.static_bulk_level);
            return coarsest;
          };
          const int target        = wanted(slack);
          const int parent_target = wanted(2. * slack);

          cell->clear_refine_flag();
          cell->clear_coarsen_flag();
          if (level < target)
          {
            cell->set_refine_flag();
            ++n_flagged;
          }
          else if (level > target && level > parent_target)
          {
            cell->set_coarsen_flag();
            ++n_flagged;
          }
        }
      // Let the triangulation drop the flags it cannot honour (coarsening of
      // incomplete families, level-difference smoothing), and count what
      // remains: 0 means the mesh is already adapted.
      (void)n_flagged;
      tria.prepare_coarsening_and_refinement();
      unsigned int n_remaining = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned()
            && (cell->refine_flag_set() || cell->coarsen_flag_set()))
          ++n_remaining;
      return Utilities::MPI::sum(n_remaining, tria.get_communicator());
    }


    template <int dim, typename VectorType>
    std::vector<bool> flowing_cells(const DoFHandler<dim> &dof_handler,
                                    const VectorType      &solution,
                                    const double           strain_rate)
    {
      const auto                      &tria = dof_handler.get_triangulation();
      const QGauss<dim>                quadrature(dof_handler.get_fe().degree);
      FEValues<dim>                    fe_values(dof_handler.get_fe(),
                              quadrature,
                              update_gradients);
      const FEValuesExtractors::Vector velocity(0);
      std::vector<SymmetricTensor<2, dim>> D(quadrature.size());
      std::vector<bool>                    above(tria.n_active_cells(), false);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (!cell->is_artificial())
        {
          fe_values.reinit(cell);
          fe_values[velocity].get_function_symmetric_gradients(solution, D);
          for (const auto &d : D)
            if (std::sqrt(2. * (d * d)) > strain_rate)
            {
              above[cell->active_cell_index()] = true;
              break;
            }
        }
      // One cell of margin: a cell flows if it or a face neighbour is above
      // the threshold (finer neighbours across a hanging face included).
      std::vector<bool> flowing(above);
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned() && !above[cell->active_cell_index()])
          for (const unsigned int f : cell->face_indices())
          {
            if (cell->at_boundary(f))
              continue;
            const auto neighbor = cell->neighbor(f);
            bool       hit      = false;
            if (neighbor->has_children())
            {
              for (unsigned int c = 0; c < cell->face(f)->n_children(); ++c)
              {
                const auto child = cell->neighbor_child_on_subface(f, c);
                hit              = hit || above[child->active_cell_index()];
              }
            }
            else
              hit = above[neighbor->active_cell_index()];
            if (hit)
            {
              flowing[cell->active_cell_index()] = true;
              break;
            }
          }
      return flowing;
    }


    template <int dim>
    bool
    adapt_mesh_to_interface(parallel::distributed::Triangulation<dim> &tria,
                            LevelSet<dim>                       &level_set,
                            const InterfaceRefinementParameters &parameters)
    {
      if (mark_interface_cells(tria, level_set, parameters) == 0)
        return false;
      tria.prepare_coarsening_and_refinement();
      level_set.prepare_for_coarsening_and_refinement();
      tria.execute_coarsening_and_refinement();
      level_set.finish_coarsening_and_refinement();
      return true;
    }


    template <int dim>
    unsigned int initial_interface_refinement(
      parallel::distributed::Triangulation<dim> &tria,
      LevelSet<dim>                             &level_set,
      const Function<dim>                       &phi0,
      const InterfaceRefinementParameters       &parameters,
      const bool                                 reinitialize)
    {
      unsigned int cycle = 0;
      level_set.setup_dofs();
      level_set.set_initial_condition(phi0, reinitialize);
      for (; cycle <= parameters.maximum_level + 1; ++cycle)
      {
        const types::global_cell_index n_before = tria.n_global_active_cells();
        if (mark_interface_cells(tria, level_set, parameters) == 0)
          break;
        tria.execute_coarsening_and_refinement();
        level_set.setup_dofs();
        level_set.set_initial_condition(phi0, reinitialize);
        // p4est may reject coarsening flags (families split over ranks,
        // 2:1 balance): stop when the mesh no longer changes.
        if (tria.n_global_active_cells() == n_before)
          break;
      }
      return cycle;
    }


    template unsigned int
    mark_interface_cells(parallel::distributed::Triangulation<2> &,
                         const LevelSet<2> &,
                         const InterfaceRefinementParameters &,
                         const std::vector<bool> *);
    template unsigned int
    mark_interface_cells(parallel::distributed::Triangulation<3> &,
                         const LevelSet<3> &,
                         const InterfaceRefinementParameters &,
                         const std::vector<bool> *);
    template std::vector<bool>
    flowing_cells(const DoFHandler<2> &, const VectorType &, const double);
    template std::vector<bool>
    flowing_cells(const DoFHandler<3> &, const VectorType &, const double);
    template bool
    adapt_mesh_to_interface(parallel::distributed::Triangulation<2> &,
                            LevelSet<2> &,
                            const InterfaceRefinementParameters &);
    template bool
    adapt_mesh_to_interface(parallel::distributed::Triangulation<3> &,
                            LevelSet<3> &,
                            const InterfaceRefinementParameters &);
    template unsigned int
    initial_interface_refinement(parallel::distributed::Triangulation<2> &,
                                 LevelSet<2> &,
                                 const Function<2> &,
                                 const InterfaceRefinementParameters &,
                                 const bool);
    template unsigned int
    initial_interface_refinement(parallel::distributed::Triangulation<3> &,
                                 LevelSet<3> &,
                                 const Function<3> &,
                                 const InterfaceRefinementParameters &,
                                 const bool);
  } // namespace fem
} // namespace slump
