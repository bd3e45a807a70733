// Degrees of freedom, constraints, sparsity and the state vectors of the
// Navier-Stokes solver, plus the small state operations (initial state,
// extrapolation, history shift, CFL step, norms).

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/block_sparsity_pattern.h>
#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/numerics/vector_tools.h>

#include <slump/fem/navier_stokes.h>

#include <cmath>
#include <limits>
#include <memory>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  NavierStokesSolver<dim>::NavierStokesSolver(
    const parallel::distributed::Triangulation<dim> &triangulation,
    const MaterialModel<dim>                        &material,
    const BoundaryConditions<dim>                   &boundary,
    const Equations<dim>                            &equations,
    const NonlinearSolverParameters                 &nonlinear,
    const LinearSolverParameters                    &linear,
    TimerOutput                                     &timer)
      : comm(triangulation.get_communicator())
      , triangulation(triangulation)
      , material(material)
      , boundary(boundary)
      , equations(equations)
      , nonlinear(nonlinear)
      , linear_solver(linear, triangulation.get_communicator(), &timer)
      , timer(timer)
      , pcout(std::cout,
              Utilities::MPI::this_mpi_process(triangulation.get_communicator())
                == 0)
      , fe(FE_Q<dim>(2), dim, FE_Q<dim>(1), 1)
      , dof_handler(triangulation)
      , quadrature(3)
      , face_quadrature(3)
      , reference(fe, quadrature)
  {
    // auto: the exact tangent with the direct solver (quadratic Newton),
    // ASPECT's 0.9 with the AMG-preconditioned FGMRES.
    spd_safety
      = nonlinear.spd_safety_factor >= 0.
          ? nonlinear.spd_safety_factor
          : (linear.type == LinearSolverParameters::Type::direct ? 0.999 : 0.9);
  }

  template <int dim> NavierStokesSolver<dim>::~NavierStokesSolver()
  {
    linear_solver.clear();
  }

  template <int dim> void NavierStokesSolver<dim>::setup_dofs(const double time)
  {
    TimerOutput::Scope t(timer, "setup");
    // Factorisations and preconditioners refer to the old matrices.
    linear_solver.clear();
    dof_handler.distribute_dofs(fe);

    // Velocity components first, then the pressure; one block for the
    // direct solver, two for the block preconditioner.
    const unsigned int        n_blocks = linear_solver.n_blocks();
    std::vector<unsigned int> block_component(dim + 1, 0);
    block_component[dim] = n_blocks == 2 ? 1 : 0;
    // With two blocks every rank owns a contiguous range of each block
    // after the component-wise renumbering. With one block the p4est
    // numbering is kept: renumbering velocity-first globally would give
    // each rank two separate ranges, which deal.II's own distributed vectors
    // (DataOut's ghosted copy) cannot represent.
    if (n_blocks == 2)
      DoFRenumbering::component_wise(dof_handler, block_component);

    const std::vector<types::global_dof_index> dofs_per_block
      = DoFTools::count_dofs_per_fe_block(dof_handler, block_component);
    owned_dofs    = dof_handler.locally_owned_dofs();
    relevant_dofs = DoFTools::extract_locally_relevant_dofs(dof_handler);
    owned_partitioning.clear();
    relevant_partitioning.clear();
    types::global_dof_index start = 0;
    for (unsigned int b = 0; b < n_blocks; ++b)
    {
      owned_partitioning.push_back(
        owned_dofs.get_view(start, start + dofs_per_block[b]));
      relevant_partitioning.push_back(
        relevant_dofs.get_view(start, start + dofs_per_block[b]));
      start += dofs_per_block[b];
    }

    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    owned_pressure_dofs
      = DoFTools::extract_dofs(dof_handler, fe.component_mask(pressure));
    owned_velocity_dofs
      = DoFTools::extract_dofs(dof_handler, fe.component_mask(velocities));
    local_pressure_mask.clear();
    start = 0;
    for (const auto &part : owned_partitioning)
    {
      for (const auto i : part)
        local_pressure_mask.push_back(
          owned_pressure_dofs.is_element(start + i));
      start += part.size();
    }

    make_constraints(time);

    // Saddle-point sparsity: no pressure-pressure coupling in the system;
    // the Schur-complement matrices have only that block.
    const auto sparsity = [&](const bool pressure_block_only)
    {
      Table<2, DoFTools::Coupling> coupling(dim + 1, dim + 1);
      for (unsigned int c = 0; c < dim + 1; ++c)
        for (unsigned int d = 0; d < dim + 1; ++d)
          coupling[c][d] = ((c == dim && d == dim) == pressure_block_only)
                             ? DoFTools::always
                             : DoFTools::none;
      auto sp = std::make_unique<TrilinosWrappers::BlockSparsityPattern>(
        owned_partitioning, owned_partitioning, relevant_partitioning, comm);
      DoFTools::make_sparsity_pattern(dof_handler,
                                      coupling,
                                      *sp,
                                      zero_constraints,
                                      false,
                                      Utilities::MPI::this_mpi_process(comm));
      sp->compress();
      return sp;
    };
    system_matrix.clear();
    system_matrix.reinit(*sparsity(false));
    pressure_mass.clear();
    pressure_laplace.clear();
    if (linear_solver.needs_pressure_matrices())
    {
      const auto sp = sparsity(true);
      pressure_mass.reinit(*sp);
      pressure_laplace.reinit(*sp);
    }

    current.reinit(owned_partitioning, relevant_partitioning, comm);
    old.reinit(owned_partitioning, relevant_partitioning, comm);
    old_old.reinit(owned_partitioning, relevant_partitioning, comm);
    evaluation_point.reinit(owned_partitioning, relevant_partitioning, comm);
    system_rhs.reinit(owned_partitioning, comm);
    update.reinit(owned_partitioning, comm);
    load_vector.reinit(owned_partitioning, comm);
    residual_diagonal.reinit(owned_partitioning, comm);

    cell_data.reinit(
      dof_handler, zero_constraints, system_matrix, current, system_rhs);
    state.valid = false;

    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof_handler,
                                     fe.component_mask(velocities),
                                     modes);
    linear_solver.set_velocity_constant_modes(modes);
  }

  template <int dim>
  void NavierStokesSolver<dim>::make_constraints(const double time)
  {
    for (const bool homogeneous : {false, true})
    {
      auto &c = homogeneous ? zero_constraints : constraints;
      c.clear();
      c.reinit(relevant_dofs);
      DoFTools::make_hanging_node_constraints(dof_handler, c);
      boundary.make_constraints(mapping, dof_handler, c, time, homogeneous);
    }

    // Without an open boundary the pressure is defined up to a constant:
    // pin the first unconstrained pressure degree of freedom (the smallest
    // index over all ranks) to zero for the solve.
    pressure_pinned = !boundary.has_open_boundary();
    if (pressure_pinned)
    {
      types::global_dof_index candidate
        = std::numeric_limits<types::global_dof_index>::max();
      for (const auto i : owned_pressure_dofs)
        if (!zero_constraints.is_constrained(i))
        {
          candidate = i;
          break;
        }
      pinned_dof = Utilities::MPI::min(candidate, comm);
      if (relevant_dofs.is_element(pinned_dof))
      {
        constraints.add_line(pinned_dof);
        zero_constraints.add_line(pinned_dof);
      }
    }
    constraints.close();
    zero_constraints.close();
  }

  template <int dim>
  void NavierStokesSolver<dim>::set_initial_state(const Function<dim> &initial)
  {
    VectorType tmp(owned_partitioning, comm);
    VectorTools::interpolate(mapping, dof_handler, initial, tmp);
    constraints.distribute(tmp);
    current = tmp;
    old     = tmp;
    old_old = tmp;
  }

  template <int dim>
  void NavierStokesSolver<dim>::extrapolate(const double dt,
                                            const double dt_old,
                                            const double time)
  {
    // Dirichlet data of the new time level.
    make_constraints(time);
    VectorType un(owned_partitioning, comm);
    un = old;
    if (dt_old > 0.)
    {
      VectorType unm1(owned_partitioning, comm);
      unm1           = old_old;
      const double r = dt / dt_old;
      un.sadd(1. + r, -r, unm1);
    }
    constraints.distribute(un);
    current = un;
  }

  template <int dim> void NavierStokesSolver<dim>::advance()
  {
    old_old = old;
    old     = current;
  }

  template <int dim>
  double NavierStokesSolver<dim>::cfl_time_step(const double cfl) const
  {
    const FEValuesExtractors::Vector velocities(0);
    FEValues<dim> fe_values(mapping, fe, quadrature, update_values);
    std::vector<Tensor<1, dim>> u(quadrature.size());
    double                      dt = std::numeric_limits<double>::max();
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values[velocities].get_function_values(current, u);
        double umax = 0.;
        for (const auto &v : u)
          umax = std::max(umax, v.norm());
        if (umax > 0.)
          dt
            = std::min(dt, cfl * cell->minimum_vertex_distance() / (2. * umax));
      }
    return Utilities::MPI::min(dt, comm);
  }

  template <int dim> double NavierStokesSolver<dim>::max_velocity() const
  {
    double m = 0.;
    for (const auto i : owned_velocity_dofs)
      m = std::max(m, std::abs(current(i)));
    return Utilities::MPI::max(m, comm);
  }

  template <int dim> double NavierStokesSolver<dim>::max_velocity_change() const
  {
    double m = 0.;
    for (const auto i : owned_velocity_dofs)
      m = std::max(m, std::abs(current(i) - old(i)));
    return Utilities::MPI::max(m, comm);
  }

  template <int dim> double NavierStokesSolver<dim>::kinetic_energy() const
  {
    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    FEValues<dim>                    fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_gradients
                              | update_quadrature_points | update_JxW_values);
    const unsigned int               nq = quadrature.size();
    std::vector<Tensor<1, dim>>      u(nq);
    MaterialInputs<dim>              in(nq);
    MaterialOutputs                  out(nq);
    double                           e = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values[velocities].get_function_values(current, u);
        fe_values[velocities].get_function_symmetric_gradients(current,
                                                               in.strain_rate);
        fe_values[pressure].get_function_values(current, in.pressure);
        in.position = fe_values.get_quadrature_points();
        if (phase_evaluator)
          phase_evaluator(cell, quadrature, in.phase);
        material.evaluate(in, out);
        for (unsigned int q = 0; q < nq; ++q)
          e += 0.5 * out.density[q] * u[q].norm_square() * fe_values.JxW(q);
      }
    return Utilities::MPI::sum(e, comm);
  }

  template <int dim> void NavierStokesSolver<dim>::normalise_pressure()
  {
    if (!pressure_pinned)
      return;
    const FEValuesExtractors::Scalar pressure(dim);
    FEValues<dim>                    fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_JxW_values);
    std::vector<double>              p(quadrature.size());
    double                           integral = 0., measure = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values[pressure].get_function_values(current, p);
        for (unsigned int q = 0; q < p.size(); ++q)
          integral += p[q] * fe_values.JxW(q), measure += fe_values.JxW(q);
      }
    const double mean = Utilities::MPI::sum(integral, comm)
                        / Utilities::MPI::sum(measure, comm);
    VectorType tmp(owned_partitioning, comm);
    tmp = current;
    for (const auto i : owned_pressure_dofs)
    {
      const double value = tmp(i);
      tmp(i)             = value - mean;
    }
    tmp.compress(VectorOperation::insert);
    current = tmp;
  }

  template class NavierStokesSolver<2>;
  template class NavierStokesSolver<3>;
} // namespace slump::fem
