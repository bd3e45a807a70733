// Assembly of the residual and the Picard / Newton matrices of the
// Taylor-Hood Navier-Stokes system, and of the Cahouet-Chabard
// Schur-complement matrices.
//
// Residual of the weak form at U = (u, p), test functions (v, q):
//   R_u(v) = (rho g + f, v) - <p_0 n, v>_open - (rho du/dt, v)
//            - (rho u.grad u, v) - (2 eta D(u), D(v)) + (p, div v),
//   R_p(q) = (q, div u),
// with du/dt ~ a0 u + a1 u^n + a2 u^(n-1). Its Jacobian in the direction
// (w, r):
//   J = (rho a0 w, v) + (rho u.grad w, v) [+ (rho w.grad u, v)]
//       + (2 eta D(w), D(v)) - (r, div v) - (q, div w)
//       [+ (4 alpha eta'_gd / gamma_dot) (D(u):D(w)) (D(u):D(v))
//        + (2 eta'_p r, D(u):D(v))],
// the bracketed terms only for Newton: the derivative of 2 eta D(u) with
// d gamma_dot = 2 D(u):D(w) / gamma_dot, and d eta / d p times r. The
// strain-rate term, restricted to the direction D(u), changes the tangent
// viscosity to eta + alpha gamma_dot eta'_gd; alpha <= 1 keeps it >= (1 -
// safety) eta (ASPECT's SPD stabilisation).

#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <slump/fem/navier_stokes.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  double NavierStokesSolver<dim>::assemble(const VectorType         &U,
                                           const TimeDiscretisation &td,
                                           const Linearisation linearisation)
  {
    TimerOutput::Scope t(timer, "assembly");
    const bool         matrix = linearisation != Linearisation::residual_only;
    const bool         newton = linearisation == Linearisation::newton;
    const bool   schur    = matrix && linear_solver.needs_pressure_matrices();
    const bool   laplace  = schur && !td.steady;
    const bool   unsteady = !td.steady;
    const double laplace_open_penalty
      = linear_solver.parameters().laplace_open_penalty;

    if (matrix)
      system_matrix = 0.;
    if (schur)
      pressure_mass = 0.;
    if (laplace)
      pressure_laplace = 0.;
    system_rhs  = 0.;
    load_vector = 0.;

    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    FEValues<dim>                    fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_gradients
                              | update_quadrature_points | update_JxW_values);
    FEFaceValues<dim>                fe_face_values(mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors
                                       | update_quadrature_points
                                       | update_JxW_values);

    const unsigned int dpc = fe.n_dofs_per_cell();
    const unsigned int nq  = quadrature.size();
    FullMatrix<double> local_matrix(dpc, dpc), local_mass(dpc, dpc),
      local_laplace(dpc, dpc);
    Vector<double>                       local_rhs(dpc), local_load(dpc);
    std::vector<types::global_dof_index> dof_indices(dpc);

    std::vector<Tensor<1, dim>> u(nq), u_old(nq), u_old_old(nq);
    std::vector<Tensor<2, dim>> grad_u(nq);
    MaterialInputs<dim>         in(nq);
    MaterialOutputs             out(nq);
    in.time = td.time;
    std::vector<Vector<double>> body(nq, Vector<double>(dim));
    if (equations.body_force)
      equations.body_force->set_time(td.time);

    // Every shape function of the Taylor-Hood FESystem is primitive: it
    // has one nonzero component c_k with scalar value N_k. The bilinear
    // forms are written with these scalars, e.g.
    //   2 eta D(phi_j):D(phi_i) = eta (delta_{c_i c_j} grad N_i . grad N_j
    //                                  + d_{c_j} N_i d_{c_i} N_j),
    // which avoids forming tensors per shape-function pair.
    std::vector<unsigned int> component(dpc);
    for (unsigned int k = 0; k < dpc; ++k)
      component[k] = fe.system_to_component_index(k).first;
    std::vector<double>         N(dpc), D_gradN(dpc), u_gradN(dpc);
    std::vector<Tensor<1, dim>> gradN(dpc);

    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      fe_values.reinit(cell);
      local_rhs  = 0.;
      local_load = 0.;
      if (matrix)
        local_matrix = 0.;
      if (schur)
        local_mass = 0.;
      if (laplace)
        local_laplace = 0.;

      fe_values[velocities].get_function_values(U, u);
      fe_values[velocities].get_function_gradients(U, grad_u);
      fe_values[pressure].get_function_values(U, in.pressure);
      if (unsteady)
      {
        fe_values[velocities].get_function_values(old, u_old);
        fe_values[velocities].get_function_values(old_old, u_old_old);
      }
      for (unsigned int q = 0; q < nq; ++q)
      {
        in.position[q]    = fe_values.quadrature_point(q);
        in.strain_rate[q] = symmetrize(grad_u[q]);
      }
      if (phase_evaluator)
        phase_evaluator(cell, quadrature, in.phase);
      material.evaluate(in, out);
      if (equations.body_force)
        equations.body_force->vector_value_list(in.position, body);

      for (unsigned int q = 0; q < nq; ++q)
      {
        const double                   rho = out.density[q];
        const double                   eta = out.viscosity[q];
        const SymmetricTensor<2, dim> &D   = in.strain_rate[q];
        const double                   JxW = fe_values.JxW(q);

        Tensor<1, dim> force = rho * equations.gravity;
        if (equations.body_force)
          for (unsigned int d = 0; d < dim; ++d)
            force[d] += body[q][d];
        Tensor<1, dim> inertia;
        if (unsteady)
          inertia
            = rho * (td.a0 * u[q] + td.a1 * u_old[q] + td.a2 * u_old_old[q]);
        if (equations.convection)
          inertia += rho * (grad_u[q] * u[q]);
        const double                  div_u  = trace(grad_u[q]);
        const SymmetricTensor<2, dim> stress = 2. * eta * D;

        // Newton coefficients of the viscous term.
        double c_strain = 0., c_pressure = 0.;
        if (newton)
        {
          const double gd = std::sqrt(2. * (D * D));
          const double de = out.viscosity_derivative_strain_rate[q];
          if (gd > 0. && de != 0.)
          {
            double alpha = 1.;
            if (de < 0. && eta + gd * de < (1. - spd_safety) * eta)
              alpha = spd_safety * eta / (-gd * de);
            c_strain = 4. * alpha * de / gd;
          }
          c_pressure = 2. * out.viscosity_derivative_pressure[q];
        }

        for (unsigned int k = 0; k < dpc; ++k)
        {
          N[k]     = fe_values.shape_value(k, q);
          gradN[k] = fe_values.shape_grad(k, q);
          if (component[k] < dim)
          {
            // D(u) : D(phi_k) = (D grad N_k)_{c_k}; u . grad N_k.
            double s = 0.;
            for (unsigned int d = 0; d < dim; ++d)
              s += D[component[k]][d] * gradN[k][d];
            D_gradN[k] = s;
            u_gradN[k] = u[q] * gradN[k];
          }
        }

        const double rho_a0 = unsteady ? rho * td.a0 : 0.;
        for (unsigned int i = 0; i < dpc; ++i)
        {
          const unsigned int ci = component[i];
          if (ci < dim)
          {
            double r = (force[ci] - inertia[ci]) * N[i]
                       + in.pressure[q] * gradN[i][ci];
            for (unsigned int d = 0; d < dim; ++d)
              r -= stress[ci][d] * gradN[i][d];
            local_rhs(i) += r * JxW;
            local_load(i) += force[ci] * N[i] * JxW;
          }
          else
            local_rhs(i) += N[i] * div_u * JxW;
          if (!matrix)
            continue;

          for (unsigned int j = 0; j < dpc; ++j)
          {
            const unsigned int cj = component[j];
            double             a  = 0.;
            if (ci < dim && cj < dim)
            {
              a = eta * gradN[i][cj] * gradN[j][ci];
              if (ci == cj)
              {
                a += eta * (gradN[i] * gradN[j]) + rho_a0 * N[i] * N[j];
                if (equations.convection)
                  a += rho * u_gradN[j] * N[i];
              }
              if (newton)
              {
                if (equations.convection)
                  a += rho * grad_u[q][ci][cj] * N[j] * N[i];
                a += c_strain * D_gradN[j] * D_gradN[i];
              }
            }
            else if (ci < dim) // velocity test, pressure trial
            {
              a = -N[j] * gradN[i][ci];
              if (newton)
                a += c_pressure * N[j] * D_gradN[i];
            }
            else if (cj < dim) // pressure test, velocity trial
              a = -N[i] * gradN[j][cj];
            else // pressure-pressure: the Schur-complement matrices only
            {
              if (schur)
                local_mass(i, j) += N[i] * N[j] / eta * JxW;
              if (laplace)
                local_laplace(i, j)
                  += (gradN[i] * gradN[j]) / rho * JxW; // x 1/a0: solve()
              continue;
            }
            local_matrix(i, j) += a * JxW;
          }
        }
      }

      // Open boundaries: the prescribed normal stress -p_0 n.
      if (boundary.has_open_boundary() && cell->at_boundary())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary()
              && boundary.is_open(cell->face(f)->boundary_id()))
          {
            fe_face_values.reinit(cell, f);
            if (laplace && laplace_open_penalty > 0.)
            {
              // The pressure is fixed by the traction there: a weak
              // Dirichlet condition (penalty c/h, 1/rho of the cell) makes
              // the preconditioner's Laplacian the Cahouet-Chabard one
              // (and non-singular).
              double inv_rho = 0., volume = 0.;
              for (unsigned int q = 0; q < nq; ++q)
                inv_rho += fe_values.JxW(q) / out.density[q],
                  volume += fe_values.JxW(q);
              const double c = laplace_open_penalty * inv_rho / volume
                               / cell->minimum_vertex_distance();
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                for (unsigned int i = 0; i < dpc; ++i)
                  if (component[i] == dim)
                    for (unsigned int j = 0; j < dpc; ++j)
                      if (component[j] == dim)
                        local_laplace(i, j)
                          += c * fe_face_values.shape_value(i, q)
                             * fe_face_values.shape_value(j, q)
                             * fe_face_values.JxW(q);
            }
            for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            {
              const double p0
                = boundary.open_pressure(fe_face_values.quadrature_point(q),
                                         td.time);
              if (p0 == 0.)
                continue;
              const Tensor<1, dim> traction
                = -p0 * fe_face_values.normal_vector(q);
              for (unsigned int i = 0; i < dpc; ++i)
              {
                const double t = traction
                                 * fe_face_values[velocities].value(i, q)
                                 * fe_face_values.JxW(q);
                local_rhs(i) += t;
                local_load(i) += t;
              }
            }
          }

      cell->get_dof_indices(dof_indices);
      zero_constraints.distribute_local_to_global(local_load,
                                                  dof_indices,
                                                  load_vector);
      if (matrix)
        zero_constraints.distribute_local_to_global(
          local_matrix, local_rhs, dof_indices, system_matrix, system_rhs);
      else
        zero_constraints.distribute_local_to_global(local_rhs,
                                                    dof_indices,
                                                    system_rhs);
      if (schur)
        zero_constraints.distribute_local_to_global(local_mass,
                                                    dof_indices,
                                                    pressure_mass);
      if (laplace)
        zero_constraints.distribute_local_to_global(local_laplace,
                                                    dof_indices,
                                                    pressure_laplace);
    }

    if (matrix)
      system_matrix.compress(VectorOperation::add);
    if (schur)
      pressure_mass.compress(VectorOperation::add);
    if (laplace)
      pressure_laplace.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
    load_vector.compress(VectorOperation::add);
    load_norm = load_vector.l2_norm();
    return system_rhs.l2_norm();
  }

  template double NavierStokesSolver<2>::assemble(const VectorType &,
                                                  const TimeDiscretisation &,
                                                  Linearisation);
  template double NavierStokesSolver<3>::assemble(const VectorType &,
                                                  const TimeDiscretisation &,
                                                  Linearisation);
} // namespace slump::fem
