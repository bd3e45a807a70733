// Verification of the level set: phase indicator and BDF coefficients
// (exact identities), geometric reinitialisation of a non-distance function,
// a circle in solid-body rotation for one turn on an adapted mesh, and the
// translation of the column rectangle by a Taylor-Hood velocity field.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/numerics/vector_tools.h>

#include <slump/fem/interface_refinement.h>
#include <slump/fem/level_set.h>
#include <slump/fem/phase_indicator.h>
#include <slump/fem/solution_transfer_helper.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

#include "mpi_environment.h"
#include "scratch_directory.h"

using namespace dealii;
using namespace slump::fem;

namespace
{
  constexpr double pi = numbers::PI;

  // Largest and mean |f| of an exact signed distance f over the sampled zero
  // contour of phi_h: how far the computed interface is from the exact one.
  template <int dim>
  std::pair<double, double>
  contour_deviation(const std::vector<Point<dim>> &points,
                    const Function<dim>           &exact_distance)
  {
    double max_dev = 0., sum = 0.;
    for (const auto &p : points)
    {
      const double d = std::abs(exact_distance.value(p));
      max_dev        = std::max(max_dev, d);
      sum += d;
    }
    return {max_dev, points.empty() ? 0. : sum / points.size()};
  }

  // L1 shape error int |1{phi_h < 0} - 1{phi_exact < 0}| dx, sampled with
  // 16^dim midpoints per cell (sampling error ~ h/16 per cut cell, random in
  // sign, far below the tolerances used here).
  template <int dim>
  double l1_shape_error(const LevelSet<dim> &level_set,
                        const Function<dim> &exact)
  {
    const QIterated<dim> quadrature(QMidpoint<1>(), 16);
    FEValues<dim>        fe_values(level_set.get_mapping(),
                            level_set.get_fe(),
                            quadrature,
                            update_values | update_quadrature_points
                              | update_JxW_values);
    std::vector<double>  phi(quadrature.size());
    double               error = 0.;
    for (const auto &cell : level_set.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values.get_function_values(level_set.solution(), phi);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          error += std::abs(sharp_indicator(phi[q])
                            - sharp_indicator(
                              exact.value(fe_values.quadrature_point(q))))
                   * fe_values.JxW(q);
      }
    return Utilities::MPI::sum(error, MPI_COMM_WORLD);
  }

  bool root()
  {
    return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  // Waits for all ranks at the end of its scope (so that a scratch
  // directory declared before it is removed after the last rank's read).
  struct BarrierAtEnd
  {
    MPI_Comm comm;
    ~BarrierAtEnd()
    {
      MPI_Barrier(comm);
    }
  };

  // Solid-body rotation about (0.5, 0.5), one turn per unit time.
  class RotationVelocity : public Function<2>
  {
  public:
    RotationVelocity()
        : Function<2>(2)
    {
    }
    double value(const Point<2> &p, const unsigned int component) const override
    {
      return component == 0 ? -2. * pi * (p[1] - 0.5) : 2. * pi * (p[0] - 0.5);
    }
  };
} // namespace


// ---------------------------------------------------------------------------
// Exact identities
// ---------------------------------------------------------------------------

TEST(PhaseIndicator, HeavisideIdentities)
{
  const double eps = 0.3;
  EXPECT_DOUBLE_EQ(smoothed_heaviside(-eps, eps), 1.);
  EXPECT_DOUBLE_EQ(smoothed_heaviside(eps, eps), 0.);
  EXPECT_DOUBLE_EQ(smoothed_heaviside(0., eps), 0.5);
  // int_{-eps}^{eps} (H_eps - H_sharp) dphi = 0 (oddness) and the derivative
  // integrates to -1; Gauss quadrature on the two halves is exact to
  // round-off for these smooth integrands at 40 points.
  const QGauss<1> gauss(40);
  double          excess = 0., derivative = 0.;
  for (const double sign : {-1., 1.})
    for (unsigned int q = 0; q < gauss.size(); ++q)
    {
      const double phi = sign * eps * gauss.point(q)[0];
      const double w   = eps * gauss.weight(q);
      excess += (smoothed_heaviside(phi, eps) - sharp_indicator(phi)) * w;
      derivative += smoothed_heaviside_derivative(phi, eps) * w;
    }
  EXPECT_NEAR(excess, 0., 1e-14);
  EXPECT_NEAR(derivative, -1., 1e-12);
}


TEST(PhaseIndicator, Blending)
{
  PhaseIndicator phase;
  phase.density_ratio = 1e-3;
  phase.air_viscosity = 1e-4;
  EXPECT_DOUBLE_EQ(phase.density(1., 2.), 2.);
  EXPECT_DOUBLE_EQ(phase.density(0., 2.), 2e-3);
  EXPECT_DOUBLE_EQ(phase.viscosity(1., 100.), 100.);
  EXPECT_DOUBLE_EQ(phase.viscosity(0.5, 100.), 0.5 * (100. + 1e-4));
  phase.viscosity_averaging = PhaseIndicator::ViscosityAveraging::harmonic;
  EXPECT_DOUBLE_EQ(phase.viscosity(0., 100.), 1e-4);
  EXPECT_DOUBLE_EQ(phase.viscosity(1., 100.), 100.);
  EXPECT_NEAR(phase.viscosity(0.5, 100.), 2. / (1. / 100. + 1. / 1e-4), 1e-15);

  // The parameter round trip.
  ParameterHandler prm;
  LevelSetParameters::declare_parameters(prm);
  prm.parse_input_from_string("subsection Level set\n"
                              "  set Viscosity averaging = harmonic\n"
                              "  set Smoothing width = 2\n"
                              "  set Reinitialization interval = 7\n"
                              "  set Reinitialization keeps cut cells = false\n"
                              "end\n");
  LevelSetParameters parameters;
  parameters.parse_parameters(prm);
  EXPECT_EQ(parameters.phase.viscosity_averaging,
            PhaseIndicator::ViscosityAveraging::harmonic);
  EXPECT_DOUBLE_EQ(parameters.phase.smoothing_width, 2.);
  EXPECT_EQ(parameters.reinitialization_interval, 7u);
  EXPECT_FALSE(parameters.reinitialization_keeps_cut_cells);

  // Bad input names the entry: a zero smoothing width is rejected by
  // parse_parameters, a BDF order of 3 by the entry's pattern.
  ParameterHandler bad;
  LevelSetParameters::declare_parameters(bad);
  bad.parse_input_from_string("subsection Level set\n"
                              "  set Smoothing width = 0\n"
                              "end\n");
  try
  {
    parameters.parse_parameters(bad);
    ADD_FAILURE() << "a zero smoothing width was accepted";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("Smoothing width"), std::string::npos);
  }
  EXPECT_ANY_THROW(bad.parse_input_from_string("subsection Level set\n"
                                               "  set BDF order = 3\n"
                                               "end\n"));
}


TEST(LevelSet, BDFCoefficientsExactForQuadratics)
{
  // BDF2 with variable step differentiates quadratics exactly at t^{n+1};
  // BDF1 differentiates linears exactly.
  const double t = 0.7, dt = 0.13, dt_old = 0.29;
  const auto   f  = [](const double s) { return 3. * s * s - 2. * s + 1.; };
  const auto   df = [](const double s) { return 6. * s - 2.; };
  const auto   a  = LevelSet<2>::bdf_coefficients(2, dt, dt_old);
  EXPECT_NEAR(a[0] * f(t + dt) + a[1] * f(t) + a[2] * f(t - dt_old),
              df(t + dt),
              1e-12);
  const auto b = LevelSet<2>::bdf_coefficients(1, dt, dt_old);
  EXPECT_NEAR(b[0] * (2. * (t + dt)) + b[1] * (2. * t), 2., 1e-12);
  EXPECT_DOUBLE_EQ(b[2], 0.);
}


// ---------------------------------------------------------------------------
// (c) Reinitialisation of phi = x^2 + y^2 - r^2
// ---------------------------------------------------------------------------

TEST(LevelSet, ReinitializationRecoversDistance)
{
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  GridGenerator::hyper_cube(tria, -1., 1.);
  tria.refine_global(5); // h = 1/16
  const double h = 2. / 32.;
  const double r = 0.5;

  // Every DoF reset to its distance, the cut cells' too.
  LevelSetParameters parameters;
  parameters.reinitialization_keeps_cut_cells = false;
  LevelSet<2> level_set(tria, parameters);
  level_set.setup_dofs();
  // x^2 + y^2 - r^2 is in the Q2 space: its zero contour is the exact
  // circle, and |grad phi| = 2|x| = 1 only on the circle of radius 1/2.
  const ScalarFunctionFromFunctionObject<2> paraboloid(
    [r](const Point<2> &p) { return p.square() - r * r; });
  level_set.set_initial_condition(paraboloid);
  const SignedDistanceSphere<2> exact(Point<2>(), r);

  const double area_before = level_set.granular_area();
  level_set.reinitialize();

  // |grad phi| near the interface (cells within 3 h of it). The Q2
  // interpolant of the distance has gradient error ~ h^2 |D^3 d| ~
  // h^2 / r^2 = 1.6e-2 at worst; the paraboloid had |grad phi| between
  // 2(r - 3h) = 0.63 and 2(r + 3h) = 1.4 there.
  const QGauss<2>           quadrature(3);
  FEValues<2>               fe_values(level_set.get_mapping(),
                        level_set.get_fe(),
                        quadrature,
                        update_gradients | update_quadrature_points);
  std::vector<Tensor<1, 2>> gradients(quadrature.size());
  double                    max_gradient_error = 0.;
  for (const auto &cell : level_set.get_dof_handler().active_cell_iterators())
    if (cell->is_locally_owned()
        && std::abs(exact.value(cell->center())) < 3. * h)
    {
      fe_values.reinit(cell);
      fe_values.get_function_gradients(level_set.solution(), gradients);
      for (const auto &g : gradients)
        max_gradient_error
          = std::max(max_gradient_error, std::abs(g.norm() - 1.));
    }
  max_gradient_error = Utilities::MPI::max(max_gradient_error, MPI_COMM_WORLD);

  // The zero contour stays on the circle: the reinitialised values near it
  // are distances to the old (exact) contour, so only the Q2 interpolation
  // error of the distance, ~ h^3 / r^2 ~ 1e-3 = 0.016 h, moves it.
  const auto [max_dev, mean_dev]
    = contour_deviation(level_set.interface_points(), exact);
  const double area_after = level_set.granular_area();
  if (root())
    std::cout << "reinit: max ||grad phi| - 1| = " << max_gradient_error
              << ", contour deviation max " << max_dev / h << " h, mean "
              << mean_dev / h << " h, area " << area_before << " -> "
              << area_after << std::endl;
  EXPECT_LT(max_gradient_error, 0.05);
  EXPECT_LT(max_dev, 0.05 * h);
  // Area moves by perimeter * mean displacement at most.
  EXPECT_LT(std::abs(area_after - area_before), 2. * pi * r * 0.05 * h);
  // Sanity: the original function really was not a distance.
  EXPECT_GT(std::abs(paraboloid.value(Point<2>(0., 0.))
                     - exact.value(Point<2>(0., 0.))),
            0.1);
}


// ---------------------------------------------------------------------------
// (c') Reinitialisation that keeps the cut cells: the contour does not move
// ---------------------------------------------------------------------------

namespace
{
  // Sampled zero contour, area and largest ||grad phi| - 1| over the cells
  // whose centre lies between 2.5 h and 4 h from the exact interface (no DoF
  // of a cut cell there) and more than 1.5 h from the ridges |x| = |y| of
  // the square's distance (where no polynomial follows its kink), before and
  // after one reinitialisation that keeps the cut cells.
  struct KeptContour
  {
    std::vector<Point<2>> points_before, points_after;
    double                area_before, area_after, far_gradient_error;
  };

  KeptContour reinitialize_keeping_cut_cells(const Function<2> &phi0,
                                             const Function<2> &exact,
                                             const double       h,
                                             const bool         skip_ridges)
  {
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    GridGenerator::hyper_cube(tria, -1., 1.);
    tria.refine_global(5);
    LevelSetParameters parameters; // keeps the cut cells by default
    LevelSet<2>        level_set(tria, parameters);
    level_set.setup_dofs();
    level_set.set_initial_condition(phi0);
    KeptContour result;
    result.points_before = level_set.interface_points();
    result.area_before   = level_set.granular_area();
    level_set.reinitialize();
    result.points_after = level_set.interface_points();
    result.area_after   = level_set.granular_area();

    const QGauss<2>           quadrature(3);
    FEValues<2>               fe_values(level_set.get_mapping(),
                          level_set.get_fe(),
                          quadrature,
                          update_gradients);
    std::vector<Tensor<1, 2>> gradients(quadrature.size());
    double                    error = 0.;
    for (const auto &cell : level_set.get_dof_handler().active_cell_iterators())
    {
      const Point<2> c = cell->center();
      const double   d = std::abs(exact.value(c));
      if (!cell->is_locally_owned() || d < 2.5 * h || d > 4. * h
          || (skip_ridges
              && std::abs(std::abs(c[0]) - std::abs(c[1])) < 1.5 * h))
        continue;
      fe_values.reinit(cell);
      fe_values.get_function_gradients(level_set.solution(), gradients);
      for (const auto &g : gradients)
        error = std::max(error, std::abs(g.norm() - 1.));
    }
    result.far_gradient_error = Utilities::MPI::max(error, MPI_COMM_WORLD);
    return result;
  }
} // namespace

TEST(LevelSet, ReinitializationKeepingCutCellsLeavesTheContour)
{
  const double h = 2. / 32.;
  // The paraboloid of the test above (|grad phi| from 0.63 to 1.4 within
  // 3 h of the circle) and the square [-0.5, 0.5]^2, whose four convex
  // corners the Q2 interpolant of a distance cannot follow.
  const double                              r = 0.5;
  const ScalarFunctionFromFunctionObject<2> paraboloid(
    [r](const Point<2> &p) { return p.square() - r * r; });
  const SignedDistanceSphere<2> circle(Point<2>(), r);
  const SignedDistanceBox<2> square(Point<2>(-0.5, -0.5), Point<2>(0.5, 0.5));

  for (const bool corners : {false, true})
  {
    const KeptContour k
      = corners ? reinitialize_keeping_cut_cells(square, square, h, true)
                : reinitialize_keeping_cut_cells(paraboloid, circle, h, false);
    // phi_h is unchanged on every cut cell, so the contour sampled there
    // (the same Newton projections of the same polynomial) is the same to
    // the last bit, and so is the area of {phi_h < 0}, up to the summation
    // order of the cells.
    ASSERT_EQ(k.points_before.size(), k.points_after.size());
    double moved = 0.;
    for (unsigned int i = 0; i < k.points_before.size(); ++i)
      moved = std::max(moved, k.points_before[i].distance(k.points_after[i]));
    if (root())
      std::cout << (corners ? "square" : "circle") << ": contour moved by "
                << moved << ", area " << k.area_before << " -> " << k.area_after
                << ", ||grad phi| - 1| <= " << k.far_gradient_error
                << " beyond 2.5 h" << std::endl;
    EXPECT_EQ(moved, 0.);
    EXPECT_NEAR(k.area_after, k.area_before, 1e-14);
    // Beyond the cut cells and their neighbours phi is the distance again,
    // up to its Q2 interpolation error (~h^2 / r^2 on the circle; exact
    // along the square's straight sides away from the ridges).
    EXPECT_LT(k.far_gradient_error, 0.05);
  }
}


// ---------------------------------------------------------------------------
// (a) Circle in solid-body rotation, one full turn, adapted mesh
// ---------------------------------------------------------------------------

namespace
{
  struct RotationResult
  {
    double       h, l1_over_perimeter, max_deviation, max_drift;
    unsigned int n_steps, max_cells;
  };

  // One turn of the circle R = 0.15 at (0.5, 0.75) about (0.5, 0.5) on a
  // mesh adapted every 5 steps, levels 3 .. finest_level, Courant 0.5.
  RotationResult rotate_circle(const unsigned int finest_level)
  {
    parallel::distributed::Triangulation<2> tria(
      MPI_COMM_WORLD, Triangulation<2>::limit_level_difference_at_vertices);
    GridGenerator::hyper_cube(tria, 0., 1.);

    LevelSetParameters parameters;
    parameters.reinitialization_interval = 10;
    InterfaceRefinementParameters refinement;
    refinement.minimum_level = 3;
    refinement.maximum_level = finest_level;
    refinement.band_width    = 4.;
    refinement.interval      = 5;
    const double h           = std::pow(0.5, finest_level);
    const double cfl         = 0.5;
    refinement.check_band_width(cfl);

    const Point<2>                center(0.5, 0.75);
    const double                  R = 0.15;
    const SignedDistanceSphere<2> phi0(center, R);

    LevelSet<2> level_set(tria, parameters);
    tria.refine_global(refinement.minimum_level);
    initial_interface_refinement(tria, level_set, phi0, refinement);
    const double area0 = level_set.granular_area();

    // Largest speed on the circle: 2 pi (|center - (0.5,0.5)| + R) = 2.5.
    const double   u_max = 2. * pi * (0.25 + R);
    RotationResult result;
    result.h            = h;
    result.n_steps      = std::ceil(1. / (cfl * h / u_max));
    result.max_drift    = 0.;
    result.max_cells    = 0;
    const double     dt = 1. / result.n_steps;
    RotationVelocity velocity;
    for (unsigned int step = 1; step <= result.n_steps; ++step)
    {
      level_set.advance(dt, velocity);
      if (step % refinement.interval == 0)
        adapt_mesh_to_interface(tria, level_set, refinement);
      result.max_drift
        = std::max(result.max_drift,
                   std::abs(level_set.granular_area() - area0) / area0);
      result.max_cells = std::max<unsigned int>(result.max_cells,
                                                tria.n_global_active_cells());
    }
    EXPECT_NEAR(level_set.time(), 1., 1e-12);

    // After one turn the exact solution is the initial circle.
    result.max_deviation
      = contour_deviation(level_set.interface_points(), phi0).first;
    result.l1_over_perimeter = l1_shape_error(level_set, phi0) / (2. * pi * R);
    if (root())
      std::cout << "rotation: h = 1/" << 1. / h << ", " << result.n_steps
                << " steps, max cells " << result.max_cells
                << ", L1 shape error / perimeter "
                << result.l1_over_perimeter / h << " h, contour deviation max "
                << result.max_deviation / h << " h, area drift max "
                << 100. * result.max_drift << " %" << std::endl;
    return result;
  }
} // namespace


TEST(LevelSet, RotatingCircleOneTurn)
{
  const RotationResult coarse = rotate_circle(5); // h = 1/32
  const RotationResult fine   = rotate_circle(6); // h = 1/64

  // Tolerances. The issue requires an area drift below 0.5 % over the run.
  // For the shape: SUPG-BDF2 at Courant 0.5 with Q2 is second order in time
  // and third order in space; its phase error after one turn, ~
  // (omega dt)^2 omega T / 3 ~ 1e-3 rad at h = 1/64, displaces the circle
  // by ~ 0.05 h. We demand on the finer mesh a mean displacement of the
  // contour (L1 error / perimeter) below 0.1 h and no contour point further
  // than 0.25 h from the exact circle (a quarter of the finest cell)
  // (measured: 0.031 h, 0.081 h, 0.08 %).
  for (const RotationResult &r : {coarse, fine})
    EXPECT_LT(r.max_drift, 5e-3);
  EXPECT_LT(fine.l1_over_perimeter, 0.1 * fine.h);
  EXPECT_LT(fine.max_deviation, 0.25 * fine.h);
  // Convergence: with dt proportional to h the error is dominated by the
  // second-order time discretisation; the observed L1 order must be at
  // least 1.6 (measured 1.93 from 1/32 to 1/64, 2.07 from 1/64 to 1/128).
  const double order
    = std::log(coarse.l1_over_perimeter / fine.l1_over_perimeter)
      / std::log(2.);
  if (root())
    std::cout << "rotation: observed L1 order " << order << std::endl;
  EXPECT_GT(order, 1.6);
}


// ---------------------------------------------------------------------------
// (b) Translation of the column rectangle by a Taylor-Hood velocity field
// ---------------------------------------------------------------------------

namespace
{
  // A Q2^dim-Q1 flow field with block 0 = velocity, block 1 = pressure, as
  // the flow core stores it.
  template <int dim> struct TaylorHoodField
  {
    TaylorHoodField(const Triangulation<dim> &tria)
        : fe(FE_Q<dim>(2), dim, FE_Q<dim>(1), 1)
        , dof_handler(tria)
    {
    }

    void setup()
    {
      dof_handler.distribute_dofs(fe);
      std::vector<unsigned int> block_component(dim + 1, 0);
      block_component[dim] = 1;
      DoFRenumbering::component_wise(dof_handler, block_component);
      const std::vector<types::global_dof_index> n_per_block
        = DoFTools::count_dofs_per_fe_block(dof_handler, block_component);
      const IndexSet owned = dof_handler.locally_owned_dofs();
      IndexSet       relevant;
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      const types::global_dof_index n_u = n_per_block[0], n_p = n_per_block[1];
      owned_partitioning
        = {owned.get_view(0, n_u), owned.get_view(n_u, n_u + n_p)};
      relevant_partitioning
        = {relevant.get_view(0, n_u), relevant.get_view(n_u, n_u + n_p)};
      solution.reinit(owned_partitioning,
                      relevant_partitioning,
                      MPI_COMM_WORLD);
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();
    }

    void interpolate(const Function<dim> &velocity_and_pressure)
    {
      TrilinosWrappers::MPI::BlockVector owned(owned_partitioning,
                                               MPI_COMM_WORLD);
      VectorTools::interpolate(dof_handler, velocity_and_pressure, owned);
      solution = owned;
    }

    FESystem<dim>         fe;
    DoFHandler<dim>       dof_handler;
    std::vector<IndexSet> owned_partitioning, relevant_partitioning;
    TrilinosWrappers::MPI::BlockVector solution;
    AffineConstraints<double>          constraints;
  };
} // namespace


TEST(LevelSet, TranslatedColumnWithTaylorHoodVelocity)
{
  constexpr int                             dim = 2;
  parallel::distributed::Triangulation<dim> tria(
    MPI_COMM_WORLD, Triangulation<dim>::limit_level_difference_at_vertices);
  // Domain [-0.5, 2.5] x [-0.5, 1.5] in 6 x 4 coarse cells of size 0.5.
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {6, 4},
                                            Point<dim>(-0.5, -0.5),
                                            Point<dim>(2.5, 1.5));

  LevelSetParameters            parameters;
  InterfaceRefinementParameters refinement;
  refinement.minimum_level = 1;
  refinement.maximum_level = 5; // h = 0.5 / 32 = 1/64
  refinement.band_width    = 4.;
  refinement.interval      = 5;
  const double h           = 1. / 64.;
  const double cfl         = 0.5;
  refinement.check_band_width(cfl);

  // The column [0, R0] x [0, H0] with R0 = 1, H0 = 0.5.
  const SignedDistanceBox<dim> phi0(Point<dim>(0., 0.), Point<dim>(1., 0.5));
  LevelSet<dim>                level_set(tria, parameters);
  tria.refine_global(refinement.minimum_level);
  initial_interface_refinement(tria, level_set, phi0, refinement);
  const GranularMoments<dim> moments0 = level_set.granular_moments();

  // Uniform velocity U = (0.5, 0.25) as a Taylor-Hood field (pressure 0);
  // constant, hence exact in Q2 and exactly preserved by every transfer.
  const Tensor<1, dim> U({0.5, 0.25});
  Vector<double>       values(dim + 1);
  values[0] = U[0];
  values[1] = U[1];
  const Functions::ConstantFunction<dim> flow_function(values);
  TaylorHoodField<dim>                   flow(tria);
  flow.setup();
  flow.interpolate(flow_function);

  const double       T         = 0.5;
  const unsigned int n_steps   = std::ceil(T / (cfl * h / U.norm()));
  const double       dt        = T / n_steps;
  double             max_drift = 0.;
  for (unsigned int step = 1; step <= n_steps; ++step)
  {
    level_set.advance(dt, flow.dof_handler, flow.solution);
    if (step % refinement.interval == 0)
    {
      // The coupling pattern: one triangulation, the level set and the
      // flow vectors transferred together.
      if (mark_interface_cells(tria, level_set, refinement) > 0)
      {
        tria.prepare_coarsening_and_refinement();
        level_set.prepare_for_coarsening_and_refinement();
        VectorTransfer<dim, TrilinosWrappers::MPI::BlockVector> flow_transfer(
          flow.dof_handler);
        flow_transfer.prepare_for_coarsening_and_refinement({&flow.solution});
        tria.execute_coarsening_and_refinement();
        level_set.finish_coarsening_and_refinement();
        flow.setup();
        flow_transfer.interpolate({&flow.solution}, flow.constraints);
      }
    }
    max_drift = std::max(max_drift,
                         std::abs(level_set.granular_area() - moments0.area)
                           / moments0.area);
  }

  // The transferred velocity must still be U exactly.
  {
    TrilinosWrappers::MPI::BlockVector owned(flow.owned_partitioning,
                                             MPI_COMM_WORLD);
    VectorTools::interpolate(flow.dof_handler, flow_function, owned);
    TrilinosWrappers::MPI::BlockVector transferred(flow.owned_partitioning,
                                                   MPI_COMM_WORLD);
    transferred = flow.solution;
    owned -= transferred;
    EXPECT_LT(owned.linfty_norm(), 1e-12);
  }

  const GranularMoments<dim>   moments = level_set.granular_moments();
  const Tensor<1, dim>         shift   = moments.centroid - moments0.centroid;
  const SignedDistanceBox<dim> exact(Point<dim>(0., 0.) + T * U,
                                     Point<dim>(1., 0.5) + T * U);
  const auto [max_dev, mean_dev]
    = contour_deviation(level_set.interface_points(), exact);
  const double drift = std::abs(moments.area - moments0.area) / moments0.area;
  if (root())
    std::cout << "translation: " << n_steps << " steps, cells "
              << tria.n_global_active_cells() << ", area " << moments0.area
              << " -> " << moments.area << " (drift " << 100. * drift
              << " %, max " << 100. * max_drift << " %), centroid shift error "
              << (shift - T * U).norm() / h << " h, contour deviation max "
              << max_dev / h << " h, mean " << mean_dev / h << " h"
              << std::endl;

  // The issue: area conserved to 0.5 %. The rectangle's corners are the
  // only non-smooth part; they round off over a few cells, which moves the
  // contour near them by a fraction of a cell and the area by ~ h^2 per
  // corner (4 h^2 / 0.5 ~ 0.2 %).
  EXPECT_LT(max_drift, 5e-3);
  // Position: the centroid moves with U; by symmetry of the corner rounding
  // its error is much smaller than the local contour errors: 0.05 h.
  EXPECT_LT((shift - T * U).norm(), 0.05 * h);
  // Along the flat sides the contour is exact up to the transport error;
  // the corners of the exact solution are sharp while the transported
  // contour rounds them with a radius rho of a few cells, which puts the
  // corner point rho (sqrt(2) - 1) inside the exact corner. We allow
  // rho <= 5 h (max deviation 2 h) and a mean deviation, corners included,
  // below 0.1 h (measured at t = 0.5: 0.63 h and 0.028 h).
  EXPECT_LT(mean_dev, 0.1 * h);
  EXPECT_LT(max_dev, 2. * h);
}


// ---------------------------------------------------------------------------
// 3-D: a sphere translated by a uniform velocity on a coarse uniform mesh
// ---------------------------------------------------------------------------

TEST(LevelSet, TranslatedSphere3D)
{
  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  GridGenerator::hyper_cube(tria, 0., 1.);
  tria.refine_global(4); // h = 1/16
  const double       h = 1. / 16.;
  LevelSetParameters parameters;
  parameters.reinitialization_interval = 5;
  // ILU(0) stalls on the 3-D Q2 transport matrix; AMG (non-elliptic) is
  // the robust choice there.
  parameters.preconditioner = LevelSetParameters::Preconditioner::amg;
  LevelSet<3> level_set(tria, parameters);
  level_set.setup_dofs();
  const double                  R = 0.25;
  const SignedDistanceSphere<3> phi0(Point<3>(0.4, 0.4, 0.4), R);
  level_set.set_initial_condition(phi0);
  const double volume0 = level_set.granular_area();

  // Move by 0.03 in each direction in 6 steps (Courant |u| dt / h = 0.14;
  // the BDF1 start step diffuses ~ dt |u|^2 / 2, so it is kept small).
  Functions::ConstantFunction<3> velocity(0.2, 3);
  for (unsigned int step = 0; step < 6; ++step)
    level_set.advance(0.025, velocity);
  const SignedDistanceSphere<3> exact(Point<3>(0.43, 0.43, 0.43), R);
  const auto [max_dev, mean_dev]
    = contour_deviation(level_set.interface_points(), exact);
  const double drift = std::abs(level_set.granular_area() - volume0) / volume0;
  if (root())
    std::cout << "3-D sphere: volume " << volume0 << " (exact "
              << 4. / 3. * pi * R * R * R << "), drift " << 100. * drift
              << " %, contour deviation max " << max_dev / h << " h, mean "
              << mean_dev / h << " h" << std::endl;
  // Only 4 cells per radius: Q2 still resolves the sphere to ~ h^3/R^2 (the
  // initial volume is that of the exact sphere to 0.5 %). The area
  // criterion, 0.5 %, applies to the volume drift; the contour stays within
  // 0.05 h of the exact translated sphere (measured: 0.063 %, 0.0067 h).
  EXPECT_NEAR(volume0, 4. / 3. * pi * R * R * R, 5e-3 * volume0);
  EXPECT_LT(drift, 5e-3);
  EXPECT_LT(max_dev, 0.05 * h);
}


// ---------------------------------------------------------------------------
// Checkpoint and restart: the BDF2 history and the time state survive
// ---------------------------------------------------------------------------

namespace
{
  // (support point, value) of every DoF of phi^n, gathered over the ranks
  // and sorted by the point.
  std::vector<std::pair<std::array<double, 2>, double>>
  values_by_support_point(const LevelSet<2> &level_set)
  {
    const auto                          &fe   = level_set.get_fe();
    const auto                          &unit = fe.get_unit_support_points();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    std::vector<double>                  packed;
    const IndexSet owned = level_set.get_dof_handler().locally_owned_dofs();
    std::set<types::global_dof_index> seen;
    for (const auto &cell : level_set.get_dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        cell->get_dof_indices(dofs);
        for (unsigned int k = 0; k < dofs.size(); ++k)
          if (owned.is_element(dofs[k]) && seen.insert(dofs[k]).second)
          {
            const Point<2> x
              = level_set.get_mapping().transform_unit_to_real_cell(cell,
                                                                    unit[k]);
            packed.push_back(x[0]);
            packed.push_back(x[1]);
            packed.push_back(level_set.solution()(dofs[k]));
          }
      }
    std::vector<std::pair<std::array<double, 2>, double>> result;
    for (const auto &rank : Utilities::MPI::all_gather(MPI_COMM_WORLD, packed))
      for (unsigned int i = 0; i + 3 <= rank.size(); i += 3)
        result.push_back({{{rank[i], rank[i + 1]}}, rank[i + 2]});
    // Sort by the point rounded to 1e-9 (exact duplicates do not occur).
    std::sort(result.begin(),
              result.end(),
              [](const auto &a, const auto &b)
              {
                const auto key = [](const auto &p)
                {
                  return std::make_pair(std::llround(p.first[0] * 1e9),
                                        std::llround(p.first[1] * 1e9));
                };
                return key(a) < key(b);
              });
    return result;
  }
} // namespace


TEST(LevelSet, CheckpointRestartContinuesExactly)
{
  const MPI_Comm comm = MPI_COMM_WORLD;
  // One scratch directory for all ranks, owned by rank 0: the others wait
  // for its creation, and rank 0 removes it once all are done with it.
  const slump_test::ScratchDirectory scratch(
    Utilities::MPI::broadcast(comm, long(::getpid()), 0), root());
  MPI_Barrier(comm);
  const BarrierAtEnd all_done{comm};
  const std::string  file = scratch.path("checkpoint");
  LevelSetParameters parameters;
  parameters.reinitialization_interval = 2; // reinitialise after the restart
  InterfaceRefinementParameters refinement;
  refinement.minimum_level = 2;
  refinement.maximum_level = 5;
  const SignedDistanceSphere<2> phi0(Point<2>(0.5, 0.75), 0.15);
  RotationVelocity              velocity;
  // Variable steps, so that the BDF2 coefficients depend on dt_old.
  const std::vector<double> dts = {0.004, 0.005, 0.006, 0.005, 0.0045, 0.006};

  const auto make_mesh = [](parallel::distributed::Triangulation<2> &tria)
  { GridGenerator::hyper_cube(tria, 0., 1.); };

  // Uninterrupted run, checkpoint written after step 3.
  parallel::distributed::Triangulation<2> tria(comm);
  make_mesh(tria);
  tria.refine_global(refinement.minimum_level);
  LevelSet<2> level_set(tria, parameters);
  initial_interface_refinement(tria, level_set, phi0, refinement);
  std::array<double, 4> state{};
  for (unsigned int step = 0; step < dts.size(); ++step)
  {
    level_set.advance(dts[step], velocity);
    if (step == 2)
    {
      level_set.prepare_for_serialization();
      tria.save(file);
      state = level_set.get_time_state();
    }
  }

  // Restarted runs on a fresh triangulation: with the time state (must
  // agree to round-off), and without it (a BDF1 restart: must not).
  const auto restart = [&](const bool restore_time_state)
  {
    parallel::distributed::Triangulation<2> tria2(comm);
    make_mesh(tria2);
    tria2.load(file);
    LevelSet<2> restarted(tria2, parameters);
    restarted.deserialize();
    if (restore_time_state)
      restarted.set_time_state(state);
    for (unsigned int step = 3; step < dts.size(); ++step)
      restarted.advance(dts[step], velocity);
    // The loaded mesh enumerates its DoFs in its own order: compare the
    // values at the support points.
    const auto a = values_by_support_point(restarted);
    const auto b = values_by_support_point(level_set);
    EXPECT_EQ(a.size(), b.size());
    double difference = 0., reference = 0.;
    for (unsigned int i = 0; i < std::min(a.size(), b.size()); ++i)
    {
      EXPECT_LT(std::abs(a[i].first[0] - b[i].first[0])
                  + std::abs(a[i].first[1] - b[i].first[1]),
                1e-12);
      difference = std::max(difference, std::abs(a[i].second - b[i].second));
      reference  = std::max(reference, std::abs(b[i].second));
    }
    return difference / reference;
  };
  const double exact_restart = restart(true);
  const double bdf1_restart  = restart(false);
  if (root())
    std::cout << "restart: relative difference " << exact_restart
              << " (without the time state: " << bdf1_restart << ")"
              << std::endl;
  // Same mesh and operations, but the loaded mesh numbers its DoFs in
  // another order, which changes the ILU and the GMRES iterates within the
  // solver tolerance (1e-10 relative to the right-hand side): agreement to
  // 1e-9 (measured 7e-12 serial, 1e-12 on 2 ranks), well inside the issue's
  // 1e-8 for a resumed run; the BDF1 restart differs by 3e-3.
  EXPECT_LT(exact_restart, 1e-9);
  EXPECT_GT(bdf1_restart, 1e-8);
}
