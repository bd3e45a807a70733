// Verification of the interface-following mesh (d): after the initial
// adaptation to the column rectangle every granular cell and the band sit at
// the finest level and the far air at the minimum level; and the transfers
// (the level set's own and the generic VectorTransfer for a Taylor-Hood
// block vector) are exact for fields that lie in the finite-element space of
// every mesh (quadratic velocity and level set, linear pressure).

#include <deal.II/base/function.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/numerics/vector_tools.h>

#include <slump/fem/interface_refinement.h>
#include <slump/fem/level_set.h>
#include <slump/fem/solution_transfer_helper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <tuple>
#include <utility>

#include "mpi_environment.h"

using namespace dealii;
using namespace slump::fem;

namespace
{
  constexpr int dim = 2;

  // A quadratic level set (an ellipse), in the Q2 space of every mesh.
  double quadratic_phi(const Point<dim> &p)
  {
    return (p[0] - 1.2) * (p[0] - 1.2) + 2. * (p[1] - 0.6) * (p[1] - 0.6)
           - 0.16;
  }

  // Quadratic velocity and linear pressure: in the Q2^2-Q1 space.
  class TaylorHoodPolynomial : public Function<dim>
  {
  public:
    TaylorHoodPolynomial()
        : Function<dim>(dim + 1)
    {
    }
    double value(const Point<dim>  &p,
                 const unsigned int component) const override
    {
      switch (component)
      {
        case 0:
          return p[0] * p[1] - 0.5 * p[1] * p[1];
        case 1:
          return 1. + p[0] * p[0] - p[1];
        default:
          return 2. * p[0] - 3. * p[1] + 0.25;
      }
    }
  };

  // Velocity (0, (x - 1.5)^2) for x > 1.5, at rest elsewhere; no pressure.
  class ShearedStrip : public Function<dim>
  {
  public:
    ShearedStrip()
        : Function<dim>(dim + 1)
    {
    }
    double value(const Point<dim>  &p,
                 const unsigned int component) const override
    {
      const double s = std::max(p[0] - 1.5, 0.);
      return component == 1 ? s * s : 0.;
    }
  };

  // Distribute the Taylor-Hood DoFs, velocity block first, and return the
  // owned and the relevant (ghosted) partitionings of the two blocks.
  std::pair<std::vector<IndexSet>, std::vector<IndexSet>>
  distribute_taylor_hood(DoFHandler<dim> &dof_handler, const FESystem<dim> &fe)
  {
    dof_handler.distribute_dofs(fe);
    std::vector<unsigned int> block_component(dim + 1, 0);
    block_component[dim] = 1;
    DoFRenumbering::component_wise(dof_handler, block_component);
    const auto n
      = DoFTools::count_dofs_per_fe_block(dof_handler, block_component);
    const IndexSet owned = dof_handler.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    return {{owned.get_view(0, n[0]), owned.get_view(n[0], n[0] + n[1])},
            {relevant.get_view(0, n[0]), relevant.get_view(n[0], n[0] + n[1])}};
  }

  // Largest |v_h - I_h f| over the owned DoFs.
  template <typename VectorType>
  double interpolation_difference(const DoFHandler<dim> &dof_handler,
                                  const Function<dim>   &f,
                                  const VectorType      &ghosted,
                                  const VectorType      &owned_template)
  {
    VectorType exact(owned_template), transferred(owned_template);
    VectorTools::interpolate(dof_handler, f, exact);
    transferred = ghosted;
    exact -= transferred;
    return exact.linfty_norm();
  }
} // namespace


TEST(InterfaceRefinement, ColumnAtFinestLevelAirCoarse)
{
  parallel::distributed::Triangulation<dim> tria(MPI_COMM_WORLD);
  // The half domain of the paper's case at reduced size: [0, 4] x [0, 2],
  // coarse cells of size 1, the column [0, 1] x [0, 0.5] at the origin.
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {4, 2},
                                            Point<dim>(0., 0.),
                                            Point<dim>(4., 2.));
  InterfaceRefinementParameters refinement;
  refinement.minimum_level = 1;
  refinement.maximum_level = 5;
  refinement.band_width    = 4.;
  const double h_finest    = 1. / 32.;
  const double band        = refinement.band_width * h_finest;

  const SignedDistanceBox<dim> column(Point<dim>(0., 0.), Point<dim>(1., 0.5));
  LevelSetParameters           parameters;
  LevelSet<dim>                level_set(tria, parameters);
  tria.refine_global(refinement.minimum_level);
  const unsigned int cycles
    = initial_interface_refinement(tria, level_set, column, refinement);

  // p4est's 2:1 balance grades the mesh from the band outwards, at most two
  // cells of each intermediate level: beyond band + 2 sum_l diam_l the air
  // must be at the minimum level.
  double grading = 0.;
  for (unsigned int l = refinement.minimum_level + 1;
       l <= refinement.maximum_level;
       ++l)
    grading += 2. * std::sqrt(2.) / std::pow(2., l);

  unsigned int n_granular = 0, n_granular_not_finest = 0, n_band_not_finest = 0,
               n_far = 0, n_far_not_coarse = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      bool granular = false;
      for (const unsigned int v : cell->vertex_indices())
        granular = granular || column.value(cell->vertex(v)) < 0.;
      const double phi_center = column.value(cell->center());
      const bool   finest
        = cell->level() == static_cast<int>(refinement.maximum_level);
      if (granular)
      {
        ++n_granular;
        n_granular_not_finest += !finest;
      }
      if (phi_center < band)
        n_band_not_finest += !finest;
      if (phi_center > band + grading)
      {
        ++n_far;
        n_far_not_coarse
          += cell->level() != static_cast<int>(refinement.minimum_level);
      }
    }
  const MPI_Comm comm   = MPI_COMM_WORLD;
  n_granular            = Utilities::MPI::sum(n_granular, comm);
  n_granular_not_finest = Utilities::MPI::sum(n_granular_not_finest, comm);
  n_band_not_finest     = Utilities::MPI::sum(n_band_not_finest, comm);
  n_far                 = Utilities::MPI::sum(n_far, comm);
  n_far_not_coarse      = Utilities::MPI::sum(n_far_not_coarse, comm);

  const unsigned int n_cells = tria.n_global_active_cells();
  const unsigned int n_uniform
    = 8 * Utilities::pow(4, refinement.maximum_level);
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "refinement: " << cycles << " cycles, " << n_cells
              << " cells (uniform finest: " << n_uniform << "), granular "
              << n_granular << ", far air " << n_far << std::endl;

  // The column [0,1] x [0,0.5] at h = 1/32 has 32 x 16 = 512 cells (plus
  // the row and column touching its sides through a vertex).
  EXPECT_GE(n_granular, 512u);
  EXPECT_EQ(n_granular_not_finest, 0u);
  EXPECT_EQ(n_band_not_finest, 0u);
  EXPECT_GT(n_far, 0u);
  EXPECT_EQ(n_far_not_coarse, 0u);
  // The fine region, (1 + b)(0.5 + b) = 0.70 of 8, is 9 % of the domain;
  // with the grading the mesh must stay below a quarter of the uniform one.
  EXPECT_LT(n_cells, n_uniform / 4);
  // The adapted mesh is a fixed point of the adaptation.
  adapt_mesh_to_interface(tria, level_set, refinement);
  EXPECT_EQ(tria.n_global_active_cells(), n_cells);
  // (mark_interface_cells is collective: called on every rank.) A few
  // coarsening flags in the graded zone survive deal.II's checks and are
  // refused by p4est's 2:1 balance.
  const unsigned int flags_left
    = mark_interface_cells(tria, level_set, refinement);
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "flags left after adaptation: " << flags_left << std::endl;
  EXPECT_LE(cycles, refinement.maximum_level - refinement.minimum_level + 1);
}


TEST(InterfaceRefinement, TransfersAreExactForFieldsInTheSpace)
{
  parallel::distributed::Triangulation<dim> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {4, 2},
                                            Point<dim>(0., 0.),
                                            Point<dim>(4., 2.));
  InterfaceRefinementParameters refinement;
  refinement.minimum_level = 1;
  refinement.maximum_level = 4;
  refinement.band_width    = 3.;

  LevelSetParameters parameters;
  LevelSet<dim>      level_set(tria, parameters);
  tria.refine_global(refinement.minimum_level);
  // A mesh adapted to the column, then a level set (an ellipse elsewhere)
  // that makes the next adaptations refine and coarsen.
  initial_interface_refinement(tria,
                               level_set,
                               SignedDistanceBox<dim>(Point<dim>(0., 0.),
                                                      Point<dim>(1., 0.5)),
                               refinement);
  const ScalarFunctionFromFunctionObject<dim> ellipse(quadratic_phi);
  level_set.set_initial_condition(ellipse);

  // The flow field on its own DoFHandler, block 0 velocity, block 1
  // pressure.
  const FESystem<dim>   fe_flow(FE_Q<dim>(2), dim, FE_Q<dim>(1), 1);
  DoFHandler<dim>       flow_dof(tria);
  std::vector<IndexSet> owned_partitioning, relevant_partitioning;
  TrilinosWrappers::MPI::BlockVector flow, flow_owned;
  AffineConstraints<double>          flow_constraints;
  const auto                         setup_flow = [&]()
  {
    std::tie(owned_partitioning, relevant_partitioning)
      = distribute_taylor_hood(flow_dof, fe_flow);
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(flow_dof, relevant);
    flow.reinit(owned_partitioning, relevant_partitioning, MPI_COMM_WORLD);
    flow_owned.reinit(owned_partitioning, MPI_COMM_WORLD);
    flow_constraints.clear();
    flow_constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(flow_dof, flow_constraints);
    flow_constraints.close();
  };
  setup_flow();
  const TaylorHoodPolynomial polynomial;
  VectorTools::interpolate(flow_dof, polynomial, flow_owned);
  flow = flow_owned;

  unsigned int n_adaptations = 0;
  for (unsigned int cycle = 0; cycle < 4; ++cycle)
  {
    const unsigned int cells_before = tria.n_global_active_cells();
    if (mark_interface_cells(tria, level_set, refinement) == 0)
      break;
    tria.prepare_coarsening_and_refinement();
    level_set.prepare_for_coarsening_and_refinement();
    VectorTransfer<dim, TrilinosWrappers::MPI::BlockVector> flow_transfer(
      flow_dof);
    flow_transfer.prepare_for_coarsening_and_refinement({&flow});
    tria.execute_coarsening_and_refinement();
    level_set.finish_coarsening_and_refinement();
    setup_flow();
    flow_transfer.interpolate({&flow}, flow_constraints);
    n_adaptations += (tria.n_global_active_cells() != cells_before);

    // Exact to round-off: both fields lie in the FE space of the old and
    // of the new mesh.
    TrilinosWrappers::MPI::Vector ls_owned(
      level_set.get_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD);
    EXPECT_LT(interpolation_difference(level_set.get_dof_handler(),
                                       ellipse,
                                       level_set.solution(),
                                       ls_owned),
              1e-12);
    EXPECT_LT(interpolation_difference(level_set.get_dof_handler(),
                                       ellipse,
                                       level_set.old_solution(),
                                       ls_owned),
              1e-12);
    EXPECT_LT(interpolation_difference(flow_dof, polynomial, flow, flow_owned),
              1e-12);
  }
  // The test must really have changed the mesh (refining around the
  // ellipse and coarsening the column's region).
  EXPECT_GE(n_adaptations, 2u);
}


TEST(InterfaceRefinement, Parameters)
{
  ParameterHandler prm;
  InterfaceRefinementParameters::declare_parameters(prm);
  prm.parse_input_from_string("subsection Mesh refinement\n"
                              "  set Minimum level = 3\n"
                              "  set Maximum level = 8\n"
                              "  set Band width = 6\n"
                              "  set Refinement interval = 4\n"
                              "end\n");
  InterfaceRefinementParameters parameters;
  parameters.parse_parameters(prm);
  EXPECT_EQ(parameters.minimum_level, 3u);
  EXPECT_EQ(parameters.maximum_level, 8u);
  EXPECT_DOUBLE_EQ(parameters.band_width, 6.);
  EXPECT_NO_THROW(parameters.check_band_width(1.));  // 4 cells < 6
  EXPECT_ANY_THROW(parameters.check_band_width(2.)); // 8 cells > 6

  ParameterHandler bad;
  InterfaceRefinementParameters::declare_parameters(bad);
  bad.parse_input_from_string("subsection Mesh refinement\n"
                              "  set Minimum level = 5\n"
                              "  set Maximum level = 4\n"
                              "end\n");
  EXPECT_ANY_THROW(parameters.parse_parameters(bad));

  // The static bulk must lie strictly between the two levels (0: none).
  for (const auto &[level, valid] : std::vector<std::pair<std::string, bool>>{
         {"0", true}, {"4", true}, {"2", false}, {"6", false}})
  {
    ParameterHandler bulk;
    InterfaceRefinementParameters::declare_parameters(bulk);
    bulk.parse_input_from_string("subsection Mesh refinement\n"
                                 "  set Minimum level = 3\n"
                                 "  set Maximum level = 6\n"
                                 "  set Static bulk level = "
                                 + level + "\nend\n");
    InterfaceRefinementParameters p;
    if (valid)
      EXPECT_NO_THROW(p.parse_parameters(bulk)) << level;
    else
      EXPECT_ANY_THROW(p.parse_parameters(bulk)) << level;
  }
}


TEST(InterfaceRefinement, Column3D)
{
  // A 3-D quarter column [0, 1]^2 x [0, 0.5] in [0, 2]^2 x [0, 1], coarse
  // cells of size 1, levels 0 .. 3 (h = 1/8).
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {2, 2, 1},
                                            Point<3>(0., 0., 0.),
                                            Point<3>(2., 2., 1.));
  InterfaceRefinementParameters refinement;
  refinement.minimum_level = 0;
  refinement.maximum_level = 3;
  refinement.band_width    = 2.;
  const SignedDistanceBox<3> column(Point<3>(0., 0., 0.),
                                    Point<3>(1., 1., 0.5));
  LevelSetParameters         parameters;
  LevelSet<3>                level_set(tria, parameters);
  initial_interface_refinement(tria, level_set, column, refinement);

  unsigned int n_granular_not_finest = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      bool granular = false;
      for (const unsigned int v : cell->vertex_indices())
        granular = granular || column.value(cell->vertex(v)) < 0.;
      n_granular_not_finest += granular && cell->level() != 3;
    }
  EXPECT_EQ(Utilities::MPI::sum(n_granular_not_finest, MPI_COMM_WORLD), 0u);
  // The column's volume 0.5 is exact for the box (its faces are mesh
  // planes, where the Q2 interpolant of the distance vanishes exactly).
  EXPECT_NEAR(level_set.granular_area(), 0.5, 1e-10);
  // Fewer cells than the uniform level-3 mesh (2 x 2 x 1 x 8^3 = 2048).
  EXPECT_LT(tria.n_global_active_cells(), 2048u);

  // A quadratic level set elsewhere: transfers through the adaptations
  // are exact.
  const ScalarFunctionFromFunctionObject<3> ellipsoid(
    [](const Point<3> &p)
    {
      return (p[0] - 1.2) * (p[0] - 1.2) + (p[1] - 1.) * (p[1] - 1.)
             + 2. * (p[2] - 0.5) * (p[2] - 0.5) - 0.2;
    });
  level_set.set_initial_condition(ellipsoid);
  const auto cells_column = tria.n_global_active_cells();
  for (unsigned int cycle = 0; cycle < 2; ++cycle)
    adapt_mesh_to_interface(tria, level_set, refinement);
  EXPECT_NE(tria.n_global_active_cells(), cells_column);
  TrilinosWrappers::MPI::Vector exact(
    level_set.get_dof_handler().locally_owned_dofs(), MPI_COMM_WORLD),
    transferred(exact);
  VectorTools::interpolate(level_set.get_dof_handler(), ellipsoid, exact);
  transferred = level_set.solution();
  exact -= transferred;
  EXPECT_LT(exact.linfty_norm(), 1e-12);
}


// The static bulk ("Static bulk level"): under a velocity that shears only
// a strip of the column, u = (0, (x - 1.5)^2) for x > 1.5 (gamma_dot =
// 2 (x - 1.5), above the threshold 0.05 from x = 1.525; rigid elsewhere,
// D = 0), the bulk away from the strip and from the band coarsens to the
// static level while the strip and the band stay at the finest level; the
// whole phase returns to the finest level once the flow indicator is
// dropped.
TEST(InterfaceRefinement, StaticBulkFollowsTheFlow)
{
  parallel::distributed::Triangulation<dim> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {4, 2},
                                            Point<dim>(0., 0.),
                                            Point<dim>(4., 2.));
  InterfaceRefinementParameters refinement;
  refinement.minimum_level       = 1;
  refinement.maximum_level       = 5; // h = 1/32
  refinement.band_width          = 2.;
  refinement.static_bulk_level   = 3;
  refinement.flowing_strain_rate = 0.05;
  ASSERT_TRUE(refinement.has_static_bulk());

  const SignedDistanceBox<dim> column(Point<dim>(0., 0.), Point<dim>(2., 1.));
  LevelSetParameters           parameters;
  LevelSet<dim>                level_set(tria, parameters);
  tria.refine_global(refinement.minimum_level);
  initial_interface_refinement(tria, level_set, column, refinement);

  const FESystem<dim> fe_flow(FE_Q<dim>(2), dim, FE_Q<dim>(1), 1);
  DoFHandler<dim>     flow_dof(tria);
  const auto          sheared_strip = [&]()
  {
    const auto [owned, relevant] = distribute_taylor_hood(flow_dof, fe_flow);
    TrilinosWrappers::MPI::BlockVector flow(owned, relevant, MPI_COMM_WORLD),
      flow_owned(owned, MPI_COMM_WORLD);
    VectorTools::interpolate(flow_dof, ShearedStrip(), flow_owned);
    flow = flow_owned;
    return flowing_cells(flow_dof, flow, refinement.flowing_strain_rate);
  };

  for (unsigned int cycle = 0; cycle < 4; ++cycle)
  {
    const auto flowing = sheared_strip();
    if (mark_interface_cells(tria, level_set, refinement, &flowing) == 0)
      break;
    level_set.prepare_for_coarsening_and_refinement();
    tria.execute_coarsening_and_refinement();
    level_set.finish_coarsening_and_refinement();
  }

  unsigned int n_bulk = 0, n_bulk_not_static = 0, n_strip = 0,
               n_strip_not_finest = 0, n_band_not_finest = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      const Point<dim> c   = cell->center();
      const double     phi = column.value(c);
      // Away from the band (2 cells) and from the level-4 grading (two
      // cells of 1/16) on either side.
      if (c[0] > 0.3 && c[0] < 1.2 && c[1] > 0.3 && c[1] < 0.7)
      {
        ++n_bulk;
        n_bulk_not_static += cell->level() != 3;
      }
      if (phi < 0. && c[0] > 1.56)
      {
        ++n_strip;
        n_strip_not_finest += cell->level() != 5;
      }
      if (std::abs(phi) < 2. / 32.)
        n_band_not_finest += cell->level() != 5;
    }
  const MPI_Comm comm = MPI_COMM_WORLD;
  EXPECT_GT(Utilities::MPI::sum(n_bulk, comm), 0u);
  EXPECT_EQ(Utilities::MPI::sum(n_bulk_not_static, comm), 0u);
  // The strip x in [1.56, 2] x [0, 1] at h = 1/32: at least 14 x 32 cells.
  EXPECT_GE(Utilities::MPI::sum(n_strip, comm), 14u * 32u);
  EXPECT_EQ(Utilities::MPI::sum(n_strip_not_finest, comm), 0u);
  EXPECT_EQ(Utilities::MPI::sum(n_band_not_finest, comm), 0u);

  // Without the indicator the whole phase wants the finest level again.
  for (unsigned int cycle = 0; cycle < 4; ++cycle)
    if (!adapt_mesh_to_interface(tria, level_set, refinement))
      break;
  unsigned int n_granular_not_finest = 0;
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->is_locally_owned() && column.value(cell->center()) < 0.)
      n_granular_not_finest += cell->level() != 5;
  EXPECT_EQ(Utilities::MPI::sum(n_granular_not_finest, comm), 0u);
}
