#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/hp/q_collection.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/vector.h>

#include <deal.II/non_matching/quadrature_generator.h>

#include <deal.II/numerics/rtree.h>
#include <deal.II/numerics/vector_tools.h>

#include <slump/fem/level_set.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slump
{
  namespace fem
  {
    using namespace dealii;

    // ------------------------------------------------------------------
    // Parameters
    // ------------------------------------------------------------------

    void LevelSetParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Level set");
      {
        prm.declare_entry("Finite element degree",
                          "2",
                          Patterns::Integer(1, 4),
                          "Polynomial degree p of the FE_Q level set; 2 "
                          "matches the Q2 velocity of Taylor-Hood.");
        prm.declare_entry("BDF order",
                          "2",
                          Patterns::Integer(1, 2),
                          "Order of the variable-step BDF time integration "
                          "(the first step after an initial condition is "
                          "always BDF1). Use the flow's order.");
        prm.declare_entry(
          "SUPG factor",
          "1",
          Patterns::Double(0.),
          "Multiplier c of the SUPG parameter tau = c ((2/dt)^2 + "
          "(2|u|/h_K)^2)^(-1/2), h_K = cell size / p. 0 gives plain "
          "Galerkin.");
        prm.declare_entry(
          "Reinitialization interval",
          "10",
          Patterns::Integer(0),
          "Reinitialise phi to a signed distance every N time steps (0: "
          "never). The method is geometric: distance to the sampled zero "
          "contour, the sign of phi kept, so the interface does not move.");
        prm.declare_entry(
          "Reinitialization samples",
          "0",
          Patterns::Integer(0, 20),
          "Number of lattice points per direction projected onto the zero "
          "contour in each cut cell for the reinitialisation (0: 2 p + 1).");
        prm.declare_entry(
          "Reinitialization keeps cut cells",
          "true",
          Patterns::Bool(),
          "true: the DoFs of the cells cut by the zero contour keep their "
          "values and only the others receive their signed distance, so the "
          "contour does not move at all (a corner stays where it is). false: "
          "every DoF receives its distance; the contour then moves by the "
          "interpolation error of the distance function, which is largest at "
          "corners (a convex corner bulges outwards at every "
          "reinitialisation).");
        prm.declare_entry("Preconditioner",
                          "ILU",
                          Patterns::Selection("ILU|AMG"),
                          "Preconditioner of the GMRES solve of the "
                          "(non-symmetric, mass-dominated) transport system.");
        prm.declare_entry("Linear solver tolerance",
                          "1e-10",
                          Patterns::Double(0.),
                          "GMRES tolerance relative to the right-hand side.");
        prm.declare_entry("Maximum linear iterations",
                          "1000",
                          Patterns::Integer(1),
                          "GMRES iteration limit (failure is an error).");
        PhaseIndicator::declare_parameters(prm);
      }
      prm.leave_subsection();
    }


    void LevelSetParameters::parse_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Level set");
      {
        fe_degree   = prm.get_integer("Finite element degree");
        bdf_order   = prm.get_integer("BDF order");
        supg_factor = prm.get_double("SUPG factor");
        reinitialization_interval
          = prm.get_integer("Reinitialization interval");
        reinitialization_samples = prm.get_integer("Reinitialization samples");
        reinitialization_keeps_cut_cells
          = prm.get_bool("Reinitialization keeps cut cells");
        preconditioner          = prm.get("Preconditioner") == "AMG"
                                    ? Preconditioner::amg
                                    : Preconditioner::ilu;
        linear_solver_tolerance = prm.get_double("Linear solver tolerance");
        AssertThrow(linear_solver_tolerance > 0.,
                    ExcMessage(
                      "Level set: 'Linear solver tolerance' must be > 0."));
        max_linear_iterations = prm.get_integer("Maximum linear iterations");
        phase.parse_parameters(prm);
      }
      prm.leave_subsection();
    }


    // ------------------------------------------------------------------
    // Initial conditions: exact signed distances
    // ------------------------------------------------------------------

    template <int dim>
    SignedDistanceBox<dim>::SignedDistanceBox(const Point<dim> &lower,
                                              const Point<dim> &upper)
        : Function<dim>(1)
        , lower(lower)
        , upper(upper)
    {
      for (unsigned int d = 0; d < dim; ++d)
        AssertThrow(lower[d] < upper[d],
                    ExcMessage("SignedDistanceBox: lower < upper needed."));
    }


    // Distance to a box: with q_d = |x_d - c_d| - half_d (c centre, half the
    // half-widths), outside the box the distance is |max(q, 0)|, inside it
    // is max_d q_d (< 0); both formulas combine into
    //   d = |max(q, 0)| + min(max_d q_d, 0).
    template <int dim>
    double SignedDistanceBox<dim>::value(const Point<dim> &p,
                                         const unsigned int) const
    {
      double outside = 0., inside = -std::numeric_limits<double>::max();
      for (unsigned int d = 0; d < dim; ++d)
      {
        const double c = 0.5 * (lower[d] + upper[d]);
        const double h = 0.5 * (upper[d] - lower[d]);
        const double q = std::abs(p[d] - c) - h;
        outside += std::max(q, 0.) * std::max(q, 0.);
        inside = std::max(inside, q);
      }
      return std::sqrt(outside) + std::min(inside, 0.);
    }


    template <int dim>
    SignedDistanceSphere<dim>::SignedDistanceSphere(const Point<dim> &center,
                                                    const double      radius)
        : Function<dim>(1)
        , center(center)
        , radius(radius)
    {
    }


    template <int dim>
    double SignedDistanceSphere<dim>::value(const Point<dim> &p,
                                            const unsigned int) const
    {
      return p.distance(center) - radius;
    }


    // ------------------------------------------------------------------
    // Helpers for the affine (parallelogram) cells
    // ------------------------------------------------------------------

    namespace
    {
      // x = v0 + J xi on a parallelogram/parallelepiped cell: the columns of
      // J are the edges from vertex 0 to vertices 1, 2 (and 4).
      template <int dim> struct AffineCellMap
      {
        Point<dim>     v0;
        Tensor<2, dim> J, J_inverse;
        double         det;

        template <typename Iterator>
        explicit AffineCellMap(const Iterator &cell)
            : v0(cell->vertex(0))
        {
          Point<dim> opposite = v0;
          for (unsigned int d = 0; d < dim; ++d)
          {
            const Tensor<1, dim> edge = cell->vertex(1u << d) - v0;
            for (unsigned int i = 0; i < dim; ++i)
              J[i][d] = edge[i];
            opposite += edge;
          }
          // The last vertex of an affine cell is v0 plus the sum of the
          // edges; a general quadrilateral is not supported.
          AssertThrow(opposite.distance(
                        cell->vertex(GeometryInfo<dim>::vertices_per_cell - 1))
                        <= 1e-10 * cell->diameter(),
                      ExcMessage("LevelSet: the geometric reinitialisation "
                                 "and the area quadrature need affine "
                                 "(parallelogram) cells."));
          det       = determinant(J);
          J_inverse = invert(J);
        }

        Point<dim> to_real(const Point<dim> &xi) const
        {
          return v0 + J * Tensor<1, dim>(xi);
        }
      };
    } // namespace


    // ------------------------------------------------------------------
    // LevelSet
    // ------------------------------------------------------------------

    template <int dim>
    LevelSet<dim>::LevelSet(
      const parallel::distributed::Triangulation<dim> &tria,
      const LevelSetParameters                        &parameters)
        : mpi_communicator(tria.get_communicator())
        , triangulation(tria)
        , parameters(parameters)
        , fe(parameters.fe_degree)
        , mapping(1)
        , dof_handler(tria)
    {
      AssertThrow(parameters.bdf_order == 1 || parameters.bdf_order == 2,
                  ExcMessage("Level set: BDF order must be 1 or 2."));
    }


    template <int dim> void LevelSet<dim>::setup_dofs()
    {
      dof_handler.distribute_dofs(fe);
      locally_owned = dof_handler.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant);

      constraints.clear();
      constraints.reinit(locally_relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();

      DynamicSparsityPattern dsp(locally_relevant);
      DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
      // The rows of constrained DoFs are empty in this pattern: keep their
      // diagonal so that they can be given a value (assemble_system()).
      for (const auto i : locally_owned)
        dsp.add(i, i);
      SparsityTools::distribute_sparsity_pattern(dsp,
                                                 locally_owned,
                                                 mpi_communicator,
                                                 locally_relevant);
      system_matrix.reinit(locally_owned, locally_owned, dsp, mpi_communicator);
      system_rhs.reinit(locally_owned, mpi_communicator);
      current.reinit(locally_owned, locally_relevant, mpi_communicator);
      old.reinit(locally_owned, locally_relevant, mpi_communicator);

      // Smallest cell edge (the eps of H_eps is counted in these cells).
      double h = std::numeric_limits<double>::max();
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          h = std::min(h, cell->minimum_vertex_distance());
      minimal_cell_size = Utilities::MPI::min(h, mpi_communicator);
    }


    template <int dim>
    void LevelSet<dim>::set_initial_condition(const Function<dim> &phi0,
                                              const bool reinitialize_it)
    {
      if (dof_handler.n_dofs() == 0)
        setup_dofs();
      VectorType owned(locally_owned, mpi_communicator);
      VectorTools::interpolate(mapping, dof_handler, phi0, owned);
      constraints.distribute(owned);
      current           = owned;
      old               = owned;
      steps_since_start = 0;
      if (reinitialize_it)
        reinitialize();
    }


    template <int dim>
    std::array<double, 3>
    LevelSet<dim>::bdf_coefficients(const unsigned int order,
                                    const double       dt,
                                    const double       dt_old)
    {
      AssertThrow(dt > 0., ExcMessage("BDF: time step must be > 0."));
      if (order == 1)
        return {{1. / dt, -1. / dt, 0.}};
      AssertThrow(order == 2 && dt_old > 0.,
                  ExcMessage("BDF2 needs order 2 and a previous step > 0."));
      // Differentiate the quadratic through (t^{n-1}, t^n, t^{n+1}) at
      // t^{n+1}; r = dt/dt_old.
      const double r = dt / dt_old;
      return {{(1. + 2. * r) / ((1. + r) * dt),
               -(1. + r) / dt,
               r * r / ((1. + r) * dt)}};
    }


    // The SUPG-stabilised BDF system. With the BDF approximation of the
    // time derivative the strong residual at a quadrature point is
    //   R(phi) = a0 phi + a1 phi^n + a2 phi^{n-1} + u . grad phi,
    // and we ask int R(phi) (v + tau u . grad v) dx = 0 for all test
    // functions v. The matrix gets (a0 N_j + u . grad N_j)(N_i + tau u .
    // grad N_i), the right-hand side -(a1 phi^n + a2 phi^{n-1})(N_i + tau u
    // . grad N_i). No boundary term: inflow values are not prescribed, which
    // is exact for the closed boxes of the column (u . n = 0 on the walls)
    // and harmless where air enters far from the interface.
    template <int dim>
    void LevelSet<dim>::assemble_system(const double             dt,
                                        const VelocityEvaluator &velocity)
    {
      const unsigned int order
        = (steps_since_start == 0 || parameters.bdf_order == 1) ? 1 : 2;
      const std::array<double, 3> a = bdf_coefficients(order, dt, previous_dt);

      system_matrix = 0.;
      system_rhs    = 0.;

      const QGauss<dim>  quadrature(fe.degree + 1);
      FEValues<dim>      fe_values(mapping,
                              fe,
                              quadrature,
                              update_values | update_gradients
                                | update_quadrature_points | update_JxW_values);
      const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
      const unsigned int n_q_points    = quadrature.size();

      FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
      Vector<double>     cell_rhs(dofs_per_cell);
      std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);
      std::vector<double>         phi_n(n_q_points), phi_nm1(n_q_points);
      std::vector<Tensor<1, dim>> u(n_q_points);
      std::vector<double>         test(dofs_per_cell), advection(dofs_per_cell);

      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(current, phi_n);
          fe_values.get_function_values(old, phi_nm1);
          velocity(cell, fe_values.get_quadrature_points(), u);

          const double h_K
            = cell->diameter() / (std::sqrt(1. * dim) * fe.degree);
          cell_matrix = 0.;
          cell_rhs    = 0.;
          for (unsigned int q = 0; q < n_q_points; ++q)
          {
            const double u_norm = u[q].norm();
            const double tau
              = parameters.supg_factor
                / std::sqrt(4. / (dt * dt)
                            + 4. * u_norm * u_norm / (h_K * h_K));
            const double history = a[1] * phi_n[q] + a[2] * phi_nm1[q];
            const double JxW     = fe_values.JxW(q);
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
            {
              advection[i] = u[q] * fe_values.shape_grad(i, q);
              test[i]      = fe_values.shape_value(i, q) + tau * advection[i];
            }
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
            {
              for (unsigned int j = 0; j < dofs_per_cell; ++j)
                cell_matrix(i, j)
                  += test[i]
                     * (a[0] * fe_values.shape_value(j, q) + advection[j])
                     * JxW;
              cell_rhs(i) -= test[i] * history * JxW;
            }
          }
          cell->get_dof_indices(local_dof_indices);
          constraints.distribute_local_to_global(cell_matrix,
                                                 cell_rhs,
                                                 local_dof_indices,
                                                 system_matrix,
                                                 system_rhs);
        }
      system_matrix.compress(VectorOperation::add);
      system_rhs.compress(VectorOperation::add);

      // Rows of hanging-node DoFs receive no entry from
      // distribute_local_to_global, which makes ILU(0) break down.
      // Give them the mean diagonal and a zero right-hand side; their values
      // are overwritten by constraints.distribute() after the solve.
      double       diagonal_sum = 0.;
      unsigned int n_free       = 0;
      for (const auto i : locally_owned)
        if (!constraints.is_constrained(i))
        {
          diagonal_sum += std::abs(system_matrix.diag_element(i));
          ++n_free;
        }
      diagonal_sum = Utilities::MPI::sum(diagonal_sum, mpi_communicator);
      n_free       = Utilities::MPI::sum(n_free, mpi_communicator);
      const double mean_diagonal = n_free > 0 ? diagonal_sum / n_free : 1.;
      for (const auto i : locally_owned)
        if (constraints.is_constrained(i))
        {
          system_matrix.set(i, i, mean_diagonal);
          system_rhs(i) = 0.;
        }
      system_matrix.compress(VectorOperation::insert);
      system_rhs.compress(VectorOperation::insert);
    }


    template <int dim> unsigned int LevelSet<dim>::solve()
    {
      // Initial guess: phi^n. The system is mass-dominated (a0 ~ 1/dt), so
      // GMRES with ILU converges in a few iterations.
      VectorType owned(locally_owned, mpi_communicator);
      owned = current;

      const double  rhs_norm = system_rhs.l2_norm();
      SolverControl control(
        parameters.max_linear_iterations,
        std::max(parameters.linear_solver_tolerance * rhs_norm, 1e-300));
      SolverGMRES<VectorType> gmres(
        control, SolverGMRES<VectorType>::AdditionalData(50));
      if (parameters.preconditioner == LevelSetParameters::Preconditioner::amg)
      {
        TrilinosWrappers::PreconditionAMG                 amg;
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = false;
        data.higher_order_elements = fe.degree > 1;
        data.smoother_sweeps       = 2;
        // The default Chebyshev smoother assumes a symmetric matrix.
        data.smoother_type = "ILU";
        amg.initialize(system_matrix, data);
        gmres.solve(system_matrix, owned, system_rhs, amg);
      }
      else
      {
        TrilinosWrappers::PreconditionILU ilu;
        ilu.initialize(system_matrix);
        gmres.solve(system_matrix, owned, system_rhs, ilu);
      }
      constraints.distribute(owned);

      old     = current;
      current = owned;
      return control.last_step();
    }


    template <int dim>
    unsigned int LevelSet<dim>::advance(const double             dt,
                                        const VelocityEvaluator &velocity)
    {
      AssertThrow(dt > 0., ExcMessage("LevelSet::advance: dt must be > 0."));
      assemble_system(dt, velocity);
      const unsigned int iterations = solve();
      previous_dt                   = dt;
      current_time += dt;
      ++n_steps;
      ++steps_since_start;
      if (parameters.reinitialization_interval > 0
          && n_steps % parameters.reinitialization_interval == 0)
        reinitialize();
      return iterations;
    }


    template <int dim>
    unsigned int LevelSet<dim>::advance(const double   dt,
                                        Function<dim> &velocity)
    {
      AssertThrow(velocity.n_components >= dim,
                  ExcMessage("LevelSet::advance: the velocity function needs "
                             "dim components."));
      velocity.set_time(current_time + dt);
      const VelocityEvaluator evaluator
        = [&velocity](const CellIterator &,
                      const std::vector<Point<dim>> &points,
                      std::vector<Tensor<1, dim>>   &u)
      {
        for (unsigned int q = 0; q < points.size(); ++q)
          for (unsigned int d = 0; d < dim; ++d)
            u[q][d] = velocity.value(points[q], d);
      };
      return advance(dt, evaluator);
    }


    template <int dim>
    unsigned int LevelSet<dim>::advance(
      const double                              dt,
      const DoFHandler<dim>                    &flow_dof_handler,
      const TrilinosWrappers::MPI::BlockVector &flow_solution)
    {
      AssertThrow(&flow_dof_handler.get_triangulation() == &triangulation,
                  ExcMessage("LevelSet::advance: the flow must live on the "
                             "level set's triangulation."));
      AssertThrow(flow_dof_handler.get_fe().n_components() >= dim,
                  ExcMessage("LevelSet::advance: the flow element needs the "
                             "dim velocity components first."));
      const QGauss<dim>                quadrature(fe.degree + 1);
      FEValues<dim>                    flow_values(mapping,
                                flow_dof_handler.get_fe(),
                                quadrature,
                                update_values);
      const FEValuesExtractors::Vector velocities(0);
      const VelocityEvaluator          evaluator = [&](const CellIterator &cell,
                                              const std::vector<Point<dim>> &,
                                              std::vector<Tensor<1, dim>> &u)
      {
        // The same cell seen through the flow's DoFHandler.
        const typename DoFHandler<dim>::active_cell_iterator flow_cell(
          &triangulation, cell->level(), cell->index(), &flow_dof_handler);
        flow_values.reinit(flow_cell);
        flow_values[velocities].get_function_values(flow_solution, u);
      };
      return advance(dt, evaluator);
    }


    // ------------------------------------------------------------------
    // Zero contour sampling and geometric reinitialisation
    // ------------------------------------------------------------------

    namespace
    {
      /// A cell is cut by the zero contour when its nodal values of phi
      /// change sign (or touch zero without being all zero).
      bool is_cut(const Vector<double> &values)
      {
        const double min_value
          = *std::min_element(values.begin(), values.end());
        const double max_value
          = *std::max_element(values.begin(), values.end());
        return min_value <= 0. && max_value >= 0.
               && !(min_value == 0. && max_value == 0.);
      }
    } // namespace


    template <int dim> unsigned int LevelSet<dim>::samples_per_direction() const
    {
      return parameters.reinitialization_samples > 0
               ? parameters.reinitialization_samples
               : 2 * fe.degree + 1;
    }


    template <int dim>
    std::vector<Point<dim>> LevelSet<dim>::sample_lattice() const
    {
      // Cell-centred points of the unit cell, samples_per_direction() a
      // direction.
      const unsigned int      n = samples_per_direction();
      std::vector<Point<dim>> lattice;
      for (unsigned int k = 0; k < Utilities::pow(n, dim); ++k)
      {
        Point<dim>   xi;
        unsigned int rest = k;
        for (unsigned int d = 0; d < dim; ++d)
        {
          xi[d] = (rest % n + 0.5) / n;
          rest /= n;
        }
        lattice.push_back(xi);
      }
      return lattice;
    }


    template <int dim>
    void LevelSet<dim>::sample_cut_cell(
      const typename DoFHandler<dim>::active_cell_iterator &cell,
      const std::vector<Point<dim>>                        &lattice,
      std::vector<InterfaceSample>                         &samples) const
    {
      const unsigned int n_per_direction = samples_per_direction();
      const unsigned int dofs_per_cell   = fe.n_dofs_per_cell();
      Vector<double>     values(dofs_per_cell);
      // phi_h and its reference gradient at xi, all shape functions in one
      // evaluation of the tensor-product basis (FE_Q numbers its shape
      // functions as its polynomial space does).
      const auto                 &basis = fe.get_poly_space();
      std::vector<double>         N(dofs_per_cell);
      std::vector<Tensor<1, dim>> dN(dofs_per_cell);
      std::vector<Tensor<2, dim>> d2N;
      std::vector<Tensor<3, dim>> d3N;
      std::vector<Tensor<4, dim>> d4N;
      const auto evaluate = [&](const Point<dim> &xi, Tensor<1, dim> &grad_ref)
      {
        basis.evaluate(xi, N, dN, d2N, d3N, d4N);
        double phi = 0.;
        grad_ref   = Tensor<1, dim>();
        for (unsigned int k = 0; k < dofs_per_cell; ++k)
        {
          phi += values[k] * N[k];
          grad_ref += values[k] * dN[k];
        }
        return phi;
      };
      cell->get_dof_values(current, values);
      const AffineCellMap<dim> map(cell);
      const double             h = cell->diameter() / std::sqrt(1. * dim);
      const double             tolerance = 1e-12 * h;

      for (const Point<dim> &start : lattice)
      {
        // Newton projection onto phi_h = 0 along the gradient:
        // x <- x - phi grad phi / |grad phi|^2, in reference
        // coordinates xi <- xi + J^{-1} dx.
        Point<dim>     xi = start;
        Tensor<1, dim> gradient;
        bool           converged = false, inside = true;
        for (unsigned int it = 0; it < 20 && inside; ++it)
        {
          Tensor<1, dim> grad_ref;
          const double   phi = evaluate(xi, grad_ref);
          gradient           = transpose(map.J_inverse) * grad_ref;
          const double g2    = gradient.norm_square();
          if (g2 < 1e-24)
            break;
          Tensor<1, dim> dx = -phi / g2 * gradient;
          if (dx.norm() > 0.5 * h)
            dx *= 0.5 * h / dx.norm();
          xi += map.J_inverse * dx;
          for (unsigned int d = 0; d < dim; ++d)
            if (xi[d] < -1e-10 || xi[d] > 1. + 1e-10)
              inside = false;
          if (dx.norm() < tolerance)
          {
            converged = true;
            break;
          }
        }
        if (!converged || !inside)
          continue;
        // Normal at the converged point.
        Tensor<1, dim> grad_ref;
        evaluate(xi, grad_ref);
        gradient = transpose(map.J_inverse) * grad_ref;
        InterfaceSample sample;
        sample.point  = map.to_real(xi);
        sample.normal = gradient / gradient.norm();
        // Lattice spacing: neighbouring samples are at most this far
        // apart along the contour, so the tangent disks of this
        // radius cover it.
        sample.radius = h / n_per_direction;
        samples.push_back(sample);
      }
    }


    template <int dim>
    std::vector<typename LevelSet<dim>::InterfaceSample>
    LevelSet<dim>::local_interface_samples(const bool rightmost_only) const
    {
      Vector<double>                values(fe.n_dofs_per_cell());
      std::vector<InterfaceSample>  samples;
      const std::vector<Point<dim>> lattice = sample_lattice();
      // The cut cells; for the rightmost point only, ordered by their right
      // edge from the right, so that the cells whose right edge lies left
      // of the best sample so far need not be sampled.
      using CellIterator = typename DoFHandler<dim>::active_cell_iterator;
      std::vector<std::pair<double, CellIterator>> cut_cells;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          cell->get_dof_values(current, values);
          if (is_cut(values))
            cut_cells.emplace_back(
              cell->vertex(GeometryInfo<dim>::vertices_per_cell - 1)[0], cell);
        }
      // A sample may lie outside its cell by the 1e-10 of the projection's
      // inside test (in unit coordinates): a cell is passed over only when
      // its right edge is left of the best sample by more than that.
      double margin = 0.;
      if (rightmost_only)
      {
        for (const auto &c : cut_cells)
          margin = std::max(margin, 1e-9 * c.second->diameter());
        std::stable_sort(cut_cells.begin(),
                         cut_cells.end(),
                         [](const auto &a, const auto &b)
                         { return a.first > b.first; });
      }
      double rightmost = -std::numeric_limits<double>::infinity();
      for (const auto &[right_edge, cell] : cut_cells)
      {
        if (rightmost_only && right_edge + margin < rightmost)
          break;
        const std::size_t first = samples.size();
        sample_cut_cell(cell, lattice, samples);
        for (std::size_t k = first; k < samples.size(); ++k)
          rightmost = std::max(rightmost, samples[k].point[0]);
      }
      return samples;
    }


    template <int dim> double LevelSet<dim>::rightmost_interface_x() const
    {
      double x = -std::numeric_limits<double>::infinity();
      for (const auto &s : local_interface_samples(true))
        x = std::max(x, s.point[0]);
      return Utilities::MPI::max(x, mpi_communicator);
    }


    template <int dim>
    std::vector<typename LevelSet<dim>::InterfaceSample>
    LevelSet<dim>::gather_interface_samples() const
    {
      const auto          local = local_interface_samples();
      constexpr unsigned  width = 2 * dim + 1;
      std::vector<double> packed;
      packed.reserve(width * local.size());
      for (const auto &s : local)
      {
        for (unsigned int d = 0; d < dim; ++d)
          packed.push_back(s.point[d]);
        for (unsigned int d = 0; d < dim; ++d)
          packed.push_back(s.normal[d]);
        packed.push_back(s.radius);
      }
      const std::vector<std::vector<double>> all
        = Utilities::MPI::all_gather(mpi_communicator, packed);
      std::vector<InterfaceSample> samples;
      for (const auto &rank_data : all)
        for (unsigned int i = 0; i + width <= rank_data.size(); i += width)
        {
          InterfaceSample s;
          for (unsigned int d = 0; d < dim; ++d)
          {
            s.point[d]  = rank_data[i + d];
            s.normal[d] = rank_data[i + dim + d];
          }
          s.radius = rank_data[i + 2 * dim];
          samples.push_back(s);
        }
      return samples;
    }


    template <int dim>
    std::vector<Point<dim>> LevelSet<dim>::interface_points() const
    {
      std::vector<Point<dim>> points;
      for (const auto &s : gather_interface_samples())
        points.push_back(s.point);
      return points;
    }


    template <int dim>
    void LevelSet<dim>::keep_cut_cell_values(VectorType        &updated,
                                             std::vector<bool> &done) const
    {
      // Ghost cells count too: an owned DoF on the boundary of a cut cell
      // that another rank owns must keep its value as well.
      std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
      Vector<double>                       values(fe.n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
        {
          cell->get_dof_values(current, values);
          if (!is_cut(values))
            continue;
          cell->get_dof_indices(dof_indices);
          for (const auto g : dof_indices)
            if (locally_owned.is_element(g))
            {
              done[locally_owned.index_within_set(g)] = true;
              updated(g)                              = current(g);
            }
        }
    }


    template <int dim> void LevelSet<dim>::reinitialize()
    {
      const std::vector<InterfaceSample> samples = gather_interface_samples();
      if (samples.empty())
        return; // no interface: nothing to measure a distance to

      std::vector<Point<dim>> centers(samples.size());
      for (unsigned int i = 0; i < samples.size(); ++i)
        centers[i] = samples[i].point;
      const auto tree = pack_rtree_of_indices(centers);
      namespace bgi   = boost::geometry::index;

      // Distance of x to the tangent disk (segment in 2-D) of a sample:
      // v = x - x_s split into its normal part v.n and tangential part v_t;
      // d = sqrt((v.n)^2 + max(|v_t| - r, 0)^2). It is exact for a flat
      // interface covered by the disks and tends to the point distance far
      // away; the minimum over the nearest samples is taken.
      const unsigned int n_nearest = (dim == 2 ? 4 : 8);
      const auto         distance  = [&](const Point<dim> &x)
      {
        double d_min = std::numeric_limits<double>::max();
        for (const unsigned int i :
             tree | bgi::adaptors::queried(bgi::nearest(x, n_nearest)))
        {
          const Tensor<1, dim> v        = x - samples[i].point;
          const double         v_normal = v * samples[i].normal;
          const double         v_tangent
            = std::sqrt(std::max(v.norm_square() - v_normal * v_normal, 0.));
          const double excess = std::max(v_tangent - samples[i].radius, 0.);
          d_min
            = std::min(d_min, std::sqrt(v_normal * v_normal + excess * excess));
        }
        return d_min;
      };

      VectorType                     updated(locally_owned, mpi_communicator);
      const std::vector<Point<dim>> &unit_points = fe.get_unit_support_points();
      std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
      std::vector<bool> done(locally_owned.n_elements(), false);
      if (parameters.reinitialization_keeps_cut_cells)
        keep_cut_cell_values(updated, done);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          const AffineCellMap<dim> map(cell);
          cell->get_dof_indices(dof_indices);
          for (unsigned int k = 0; k < dof_indices.size(); ++k)
          {
            const auto g = dof_indices[k];
            if (!locally_owned.is_element(g))
              continue;
            const auto local = locally_owned.index_within_set(g);
            if (done[local])
              continue;
            done[local]      = true;
            const double phi = current(g);
            const double d   = distance(map.to_real(unit_points[k]));
            updated(g)       = (phi < 0. ? -d : (phi > 0. ? d : 0.));
          }
        }
      updated.compress(VectorOperation::insert);
      constraints.distribute(updated);

      // Keep the BDF difference phi^n - phi^{n-1}: shift the history by the
      // same correction.
      VectorType shifted(locally_owned, mpi_communicator);
      if (steps_since_start > 0)
      {
        VectorType owned_current(locally_owned, mpi_communicator);
        owned_current = current;
        shifted       = old;
        shifted += updated;
        shifted -= owned_current;
      }
      else
        shifted = updated;
      current = updated;
      old     = shifted;
    }


    // ------------------------------------------------------------------
    // Granular area
    // ------------------------------------------------------------------

    template <int dim>
    GranularMoments<dim> LevelSet<dim>::granular_moments() const
    {
      // Saye's algorithm (deal.II NonMatching) gives a high-order
      // quadrature of {phi_h < 0} in the reference cell of every cut cell;
      // uncut cells are counted whole. Cells whose nodal values are all
      // positive are taken as air (a Q2 contour could dip into them, which
      // the transport never produces at resolved curvature).
      const hp::QCollection<1> q1d(QGauss<1>(fe.degree + 2));
      NonMatching::DiscreteQuadratureGenerator<dim> generator(q1d,
                                                              dof_handler,
                                                              current);
      Vector<double> values(fe.n_dofs_per_cell());
      double         area = 0.;
      Tensor<1, dim> moment;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          cell->get_dof_values(current, values);
          const double min_value
            = *std::min_element(values.begin(), values.end());
          const double max_value
            = *std::max_element(values.begin(), values.end());
          if (min_value >= 0.)
            continue;
          const AffineCellMap<dim> map(cell);
          if (max_value < 0.)
          {
            const double measure = std::abs(map.det);
            area += measure;
            moment += measure * Tensor<1, dim>(cell->center());
            continue;
          }
          generator.generate(cell);
          const Quadrature<dim> &inside = generator.get_inside_quadrature();
          for (unsigned int q = 0; q < inside.size(); ++q)
          {
            const double w = inside.weight(q) * std::abs(map.det);
            area += w;
            moment += w * Tensor<1, dim>(map.to_real(inside.point(q)));
          }
        }
      GranularMoments<dim> result;
      result.area = Utilities::MPI::sum(area, mpi_communicator);
      for (unsigned int d = 0; d < dim; ++d)
        result.centroid[d]
          = Utilities::MPI::sum(moment[d], mpi_communicator)
            / std::max(result.area, std::numeric_limits<double>::min());
      return result;
    }


    template <int dim> double LevelSet<dim>::smoothed_granular_area() const
    {
      const QGauss<dim>   quadrature(fe.degree + 2);
      FEValues<dim>       fe_values(mapping,
                              fe,
                              quadrature,
                              update_values | update_JxW_values);
      std::vector<double> phi(quadrature.size());
      const double        eps  = smoothing_width();
      double              area = 0.;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(current, phi);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            area += smoothed_heaviside(phi[q], eps) * fe_values.JxW(q);
        }
      return Utilities::MPI::sum(area, mpi_communicator);
    }


    // ------------------------------------------------------------------
    // Mesh adaptation
    // ------------------------------------------------------------------

    template <int dim>
    void LevelSet<dim>::prepare_for_coarsening_and_refinement()
    {
      transfer = std::make_unique<
        parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
      const std::vector<const VectorType *> vectors = {&current, &old};
      transfer->prepare_for_coarsening_and_refinement(vectors);
    }


    template <int dim> void LevelSet<dim>::finish_coarsening_and_refinement()
    {
      AssertThrow(transfer != nullptr,
                  ExcMessage(
                    "LevelSet: finish_coarsening_and_refinement() "
                    "without prepare_for_coarsening_and_refinement()"));
      setup_dofs();
      VectorType owned_current(locally_owned, mpi_communicator),
        owned_old(locally_owned, mpi_communicator);
      std::vector<VectorType *> vectors = {&owned_current, &owned_old};
      transfer->interpolate(vectors);
      constraints.distribute(owned_current);
      constraints.distribute(owned_old);
      current = owned_current;
      old     = owned_old;
      transfer.reset();
    }


    // ------------------------------------------------------------------
    // State: direct setting, checkpoint and restart
    // ------------------------------------------------------------------

    template <int dim>
    void LevelSet<dim>::set_solution(const VectorType &phi,
                                     const bool        reset_history)
    {
      AssertThrow(phi.size() == dof_handler.n_dofs(),
                  ExcDimensionMismatch(phi.size(), dof_handler.n_dofs()));
      VectorType owned(locally_owned, mpi_communicator);
      owned = phi;
      constraints.distribute(owned);
      current = owned;
      if (reset_history)
      {
        old               = owned;
        steps_since_start = 0;
      }
    }


    template <int dim> void LevelSet<dim>::prepare_for_serialization() const
    {
      transfer = std::make_unique<
        parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
      const std::vector<const VectorType *> vectors = {&current, &old};
      transfer->prepare_for_serialization(vectors);
    }


    template <int dim> void LevelSet<dim>::deserialize()
    {
      setup_dofs();
      parallel::distributed::SolutionTransfer<dim, VectorType> reader(
        dof_handler);
      VectorType owned_current(locally_owned, mpi_communicator),
        owned_old(locally_owned, mpi_communicator);
      std::vector<VectorType *> vectors = {&owned_current, &owned_old};
      reader.deserialize(vectors);
      constraints.distribute(owned_current);
      constraints.distribute(owned_old);
      current = owned_current;
      old     = owned_old;
      transfer.reset();
    }


    template <int dim>
    std::array<double, 4> LevelSet<dim>::get_time_state() const
    {
      return {{current_time,
               previous_dt,
               static_cast<double>(n_steps),
               static_cast<double>(steps_since_start)}};
    }


    template <int dim>
    void LevelSet<dim>::set_time_state(const std::array<double, 4> &state)
    {
      current_time      = state[0];
      previous_dt       = state[1];
      n_steps           = static_cast<unsigned int>(std::lround(state[2]));
      steps_since_start = static_cast<unsigned int>(std::lround(state[3]));
    }


    template class SignedDistanceBox<2>;
    template class SignedDistanceBox<3>;
    template class SignedDistanceSphere<2>;
    template class SignedDistanceSphere<3>;
    template class LevelSet<2>;
    template class LevelSet<3>;
  } // namespace fem
} // namespace slump
