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
// safety) eta (ASPECT's SPD stabilisation). The primal-dual tangent
// (PrimalDualStress) replaces one D(u) of each pair, symmetrically, by
// (gamma_dot / 2) Lambda, the strain rate of the kept yield-stress
// direction: (D(u):D(w)) (D_Lambda:D(v)), averaged with its transpose.
//
// assemble_residual() evaluates the state and the material once per
// quadrature point and keeps them (QuadratureState); assemble_matrix()
// builds the linearisation at that state. Every shape function of the
// Taylor-Hood FESystem is primitive (one component c with a scalar function
// N), so both work with the scalar Q2 / Q1 functions of TaylorHoodReference,
// whose gradients on an affine cell are J^-T times the tabulated reference
// ones (no FEValues); with phi_i = N_a e_c and phi_j = N_b e_d,
//   2 eta D(phi_j):D(phi_i) = eta (delta_cd grad N_a . grad N_b
//                                  + d_d N_a d_c N_b).
// The local contributions reach the global matrix and vectors through the
// positions of CellAssemblyData (constraints resolved beforehand) or, for
// the remaining cells, through AffineConstraints.

#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <slump/fem/navier_stokes.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    // Gradients (component d, function a) of the scalar shape functions,
    // JxW and the points of one cell: from the affine map or, on other
    // cells, from FEValues.
    template <int dim> struct CellGeometry
    {
      using R = TaylorHoodReference<dim>;
      std::array<std::array<std::array<double, R::n_u>, dim>, R::n_q> gu;
      std::array<std::array<std::array<double, R::n_p>, dim>, R::n_q> gp;
      std::array<double, R::n_q>                                      JxW;
      std::vector<Point<dim>>                                         x;

      CellGeometry()
          : x(R::n_q)
      {
      }

      template <std::size_t n>
      static void transform(const typename CellAssemblyData<dim>::Cell   &c,
                            const std::array<std::array<double, n>, dim> &ref,
                            std::array<std::array<double, n>, dim>       &g)
      {
        // grad N = J^-T grad_ref N: g_e = sum_d Jinv[d][e] ref_d.
        if (c.diagonal)
          for (unsigned int d = 0; d < dim; ++d)
          {
            const double s = c.inverse_jacobian[d][d];
            for (unsigned int a = 0; a < n; ++a)
              g[d][a] = s * ref[d][a];
          }
        else
          for (unsigned int e = 0; e < dim; ++e)
            for (unsigned int a = 0; a < n; ++a)
            {
              double v = 0.;
              for (unsigned int d = 0; d < dim; ++d)
                v += c.inverse_jacobian[d][e] * ref[d][a];
              g[e][a] = v;
            }
      }

      void reinit(const typename CellAssemblyData<dim>::Cell &c,
                  const R                                    &ref,
                  FEValues<dim>                              &fe_values)
      {
        if (c.affine)
        {
          for (unsigned int q = 0; q < R::n_q; ++q)
          {
            JxW[q] = c.det * ref.weight[q];
            x[q]   = c.x0 + c.jacobian * ref.point[q];
            transform(c, ref.dNu[q], gu[q]);
            transform(c, ref.dNp[q], gp[q]);
          }
          return;
        }
        fe_values.reinit(c.cell);
        for (unsigned int q = 0; q < R::n_q; ++q)
        {
          JxW[q] = fe_values.JxW(q);
          x[q]   = fe_values.quadrature_point(q);
          for (unsigned int a = 0; a < R::n_u; ++a)
          {
            const auto g = fe_values.shape_grad(ref.velocity_dof[0][a], q);
            for (unsigned int d = 0; d < dim; ++d)
              gu[q][d][a] = g[d];
          }
          for (unsigned int a = 0; a < R::n_p; ++a)
          {
            const auto g = fe_values.shape_grad(ref.pressure_dof[a], q);
            for (unsigned int d = 0; d < dim; ++d)
              gp[q][d][a] = g[d];
          }
        }
      }
    };

    template <int dim> using CellData = typename CellAssemblyData<dim>::Cell;

    // A cell's DoF values of a ghosted vector, by component and function.
    template <int dim>
    void gather(
      const CellData<dim>               &c,
      const TaylorHoodReference<dim>    &ref,
      const std::vector<const double *> &blocks,
      std::array<std::array<double, TaylorHoodReference<dim>::n_u>, dim> &u,
      std::array<double, TaylorHoodReference<dim>::n_p>                  &p)
    {
      for (unsigned int d = 0; d < dim; ++d)
        for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_u; ++a)
        {
          const unsigned int k = ref.velocity_dof[d][a];
          u[d][a]              = blocks[c.block[k]][c.ghosted_index[k]];
        }
      for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_p; ++a)
      {
        const unsigned int k = ref.pressure_dof[a];
        p[a]                 = blocks[c.block[k]][c.ghosted_index[k]];
      }
    }

    std::vector<const double *> read_values(const VectorType &v)
    {
      std::vector<const double *> p(v.n_blocks());
      for (unsigned int b = 0; b < v.n_blocks(); ++b)
        p[b] = v.block(b).trilinos_vector()[0];
      return p;
    }

    std::vector<double *> write_values(VectorType &v)
    {
      std::vector<double *> p(v.n_blocks());
      for (unsigned int b = 0; b < v.n_blocks(); ++b)
        p[b] = v.block(b).trilinos_vector()[0];
      return p;
    }

    // Add a local vector of cell c to the owned vector with the values
    // `values` (direct and condensed cells).
    template <int dim>
    void add_vector(const CellAssemblyData<dim> &data,
                    const CellData<dim>         &c,
                    const Vector<double>        &local,
                    std::vector<double *>       &values)
    {
      if (c.scatter == CellAssemblyData<dim>::Scatter::direct)
        for (unsigned int k = 0; k < local.size(); ++k)
          values[c.block[k]][c.owned_index[k]] += local(k);
      else
      {
        const auto *e = data.vector_entries(c);
        for (unsigned int n = 0; n < c.n_vector; ++n, ++e)
          values[e->block][e->position] += e->weight * local(e->local);
      }
    }

    // Add a local matrix of cell c to the CSR values (direct and condensed
    // cells); constrained rows get the diagonal AffineConstraints gives
    // them (|A_ii|, or the mean |A_kk| of the cell when A_ii = 0).
    template <int dim>
    void add_matrix(const CellAssemblyData<dim> &data,
                    const CellData<dim>         &c,
                    const FullMatrix<double>    &local,
                    std::vector<double *>       &csr,
                    const unsigned int           n_blocks)
    {
      constexpr unsigned int ndc = TaylorHoodReference<dim>::n_dc;
      const double          *l   = &local(0, 0);
      if (c.scatter == CellAssemblyData<dim>::Scatter::direct)
      {
        const unsigned int *pos = data.matrix_positions(c);
        for (unsigned int i = 0; i < ndc; ++i)
        {
          const unsigned int bi = c.block[i] * n_blocks;
          for (unsigned int j = 0; j < ndc; ++j)
            if (pos[i * ndc + j] != CellAssemblyData<dim>::no_position)
              csr[bi + c.block[j]][pos[i * ndc + j]] += l[i * ndc + j];
        }
        return;
      }
      const auto *e = data.matrix_entries(c);
      for (unsigned int n = 0; n < c.n_matrix; ++n, ++e)
        csr[e->block][e->position] += e->weight * l[e->local];
      double mean = 0.;
      for (unsigned int i = 0; i < ndc; ++i)
        mean += std::abs(local(i, i));
      mean /= ndc;
      if (mean == 0.)
      {
        mean = local.l1_norm() / ndc;
        if (mean == 0.)
          mean = 1.;
      }
      const auto *d = data.diagonal_entries(c);
      for (unsigned int n = 0; n < c.n_diagonal; ++n, ++d)
      {
        const double a = std::abs(local(d->local, d->local));
        csr[d->block][d->position] += a != 0. ? a : mean;
      }
    }
  } // namespace

  namespace
  {
    template <int dim>
    using VelocityNodes
      = std::array<std::array<double, TaylorHoodReference<dim>::n_u>, dim>;
    template <int dim>
    using PressureNodes = std::array<double, TaylorHoodReference<dim>::n_p>;
    template <int dim>
    using PointTensors
      = std::array<Tensor<1, dim>, TaylorHoodReference<dim>::n_q>;

    // The state at the quadrature points of one cell from its nodal values
    // (ul, pl; uo, uoo of the two earlier steps when unsteady): u, grad u,
    // p, D(u) and the BDF derivative du/dt = a0 u + a1 u^n + a2 u^(n-1),
    // into the material's inputs, dudt and the kept state st.
    template <int dim>
    void evaluate_point_state(const TaylorHoodReference<dim> &ref,
                              const CellGeometry<dim>        &geometry,
                              const VelocityNodes<dim>       &ul,
                              const PressureNodes<dim>       &pl,
                              const VelocityNodes<dim>       &uo,
                              const VelocityNodes<dim>       &uoo,
                              const TimeDiscretisation       &td,
                              MaterialInputs<dim>            &in,
                              PointTensors<dim>              &dudt,
                              std::array<typename QuadratureState<dim>::Point,
                                         TaylorHoodReference<dim>::n_q> &st)
    {
      constexpr unsigned int nu       = TaylorHoodReference<dim>::n_u;
      constexpr unsigned int np       = TaylorHoodReference<dim>::n_p;
      const bool             unsteady = !td.steady;
      for (unsigned int q = 0; q < TaylorHoodReference<dim>::n_q; ++q)
      {
        Tensor<2, dim> grad_u;
        Tensor<1, dim> v, v_old, v_oo;
        const auto    &N = ref.Nu[q];
        const auto    &g = geometry.gu[q];
        for (unsigned int c = 0; c < dim; ++c)
          for (unsigned int a = 0; a < nu; ++a)
          {
            v[c] += N[a] * ul[c][a];
            for (unsigned int d = 0; d < dim; ++d)
              grad_u[c][d] += ul[c][a] * g[d][a];
            if (unsteady)
            {
              v_old[c] += N[a] * uo[c][a];
              v_oo[c] += N[a] * uoo[c][a];
            }
          }
        double p = 0.;
        for (unsigned int a = 0; a < np; ++a)
          p += ref.Np[q][a] * pl[a];
        if (unsteady)
          dudt[q] = td.a0 * v + td.a1 * v_old + td.a2 * v_oo;
        in.position[q]    = geometry.x[q];
        in.pressure[q]    = p;
        in.strain_rate[q] = symmetrize(grad_u);
        st[q].u           = v;
        st[q].grad_u      = grad_u;
        st[q].JxW         = geometry.JxW[q];
      }
    }

    // The cell's residual (ru, rp) and load (lu) at the material's values
    // out, which are also kept in st for the next assemble_matrix():
    //   R_u(N_a e_c) = ((f - rho du/dt - rho u.grad u)_c N_a
    //                   + p d_c N_a - 2 eta (D grad N_a)_c) JxW,
    //   R_p(M_a) = M_a div u JxW,   load_u(N_a e_c) = f_c N_a JxW.
    template <int dim>
    void add_point_residuals(const TaylorHoodReference<dim>    &ref,
                             const CellGeometry<dim>           &geometry,
                             const Equations<dim>              &equations,
                             const MaterialInputs<dim>         &in,
                             const MaterialOutputs             &out,
                             const std::vector<Vector<double>> &body,
                             const PointTensors<dim>           &dudt,
                             const bool                         unsteady,
                             std::array<typename QuadratureState<dim>::Point,
                                        TaylorHoodReference<dim>::n_q> &st,
                             VelocityNodes<dim>                        &ru,
                             VelocityNodes<dim>                        &lu,
                             PressureNodes<dim>                        &rp)
    {
      constexpr unsigned int nu = TaylorHoodReference<dim>::n_u;
      constexpr unsigned int np = TaylorHoodReference<dim>::n_p;
      for (auto &r : ru)
        r.fill(0.);
      for (auto &r : lu)
        r.fill(0.);
      rp.fill(0.);
      for (unsigned int q = 0; q < TaylorHoodReference<dim>::n_q; ++q)
      {
        auto        &s       = st[q];
        const double rho     = out.density[q];
        const double eta     = out.viscosity[q];
        s.rho                = rho;
        s.eta                = eta;
        s.eta_strain_rate    = out.viscosity_derivative_strain_rate[q];
        s.eta_pressure       = out.viscosity_derivative_pressure[q];
        const double   JxW   = geometry.JxW[q];
        Tensor<1, dim> force = rho * equations.gravity;
        if (equations.body_force)
          for (unsigned int d = 0; d < dim; ++d)
            force[d] += body[q][d];
        Tensor<1, dim> inertia;
        if (unsteady)
          inertia = rho * dudt[q];
        if (equations.convection)
          inertia += rho * (s.grad_u * s.u);
        const auto  &D = in.strain_rate[q];
        const double p = in.pressure[q];
        const auto  &N = ref.Nu[q];
        const auto  &g = geometry.gu[q];
        for (unsigned int c = 0; c < dim; ++c)
        {
          const double            fN = (force[c] - inertia[c]) * JxW;
          const double            lN = force[c] * JxW;
          std::array<double, dim> sg;
          for (unsigned int d = 0; d < dim; ++d)
            sg[d] = (c == d ? p : 0.) * JxW - 2. * eta * D[c][d] * JxW;
          for (unsigned int a = 0; a < nu; ++a)
          {
            double r = fN * N[a];
            for (unsigned int d = 0; d < dim; ++d)
              r += sg[d] * g[d][a];
            ru[c][a] += r;
            lu[c][a] += lN * N[a];
          }
        }
        const double div_u = trace(s.grad_u) * JxW;
        for (unsigned int a = 0; a < np; ++a)
          rp[a] += ref.Np[q][a] * div_u;
      }
    }

    // The diagonal of the cell's Picard operator at the state st (the
    // scale of each residual entry, see NavierStokesSolver::
    // jacobi_scaled_norm):
    //   D(N_a e_c) = sum_q (rho a0 N_a^2 + eta (|grad N_a|^2 + (d_c N_a)^2))
    //                JxW,
    // the mass and viscous terms of J (convection is no scale of its own);
    // for the pressure D(M_a) = sum_q |M_a| JxW / h, with h = |K|^(1/dim),
    // so that D^-1 R_p = (div u) h is a velocity like D^-1 R_u.
    template <int dim>
    void
    add_point_diagonal(const TaylorHoodReference<dim> &ref,
                       const CellGeometry<dim>        &geometry,
                       const double                    a0,
                       const std::array<typename QuadratureState<dim>::Point,
                                        TaylorHoodReference<dim>::n_q> &st,
                       VelocityNodes<dim>                              &du,
                       PressureNodes<dim>                              &dp)
    {
      constexpr unsigned int nq     = TaylorHoodReference<dim>::n_q;
      double                 volume = 0.;
      for (unsigned int q = 0; q < nq; ++q)
        volume += geometry.JxW[q];
      const double inverse_h = 1. / std::pow(volume, 1. / dim);
      for (auto &d : du)
        d.fill(0.);
      dp.fill(0.);
      for (unsigned int q = 0; q < nq; ++q)
      {
        const double JxW  = geometry.JxW[q];
        const double mass = st[q].rho * a0 * JxW;
        const double eta  = st[q].eta * JxW;
        const auto  &g    = geometry.gu[q];
        for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_u; ++a)
        {
          double gg = 0.;
          for (unsigned int d = 0; d < dim; ++d)
            gg += g[d][a] * g[d][a];
          const double N = ref.Nu[q][a];
          for (unsigned int c = 0; c < dim; ++c)
            du[c][a] += mass * N * N + eta * (gg + g[c][a] * g[c][a]);
        }
        for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_p; ++a)
          dp[a] += std::abs(ref.Np[q][a]) * JxW * inverse_h;
      }
    }

    // Velocity and pressure node values of a cell (a residual, a load, a
    // diagonal) in the FESystem's local order.
    template <int dim>
    void copy_to_local_vector(const TaylorHoodReference<dim> &ref,
                              const VelocityNodes<dim>       &u,
                              const PressureNodes<dim>       &p,
                              Vector<double>                 &local)
    {
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_u; ++a)
          local(ref.velocity_dof[c][a]) = u[c][a];
      for (unsigned int a = 0; a < TaylorHoodReference<dim>::n_p; ++a)
        local(ref.pressure_dof[a]) = p[a];
    }
  } // namespace

  template <int dim>
  void NavierStokesSolver<dim>::add_open_boundary_traction(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const double                                          time,
    FEFaceValues<dim>                                    &fe_face_values,
    Vector<double>                                       &local_rhs,
    Vector<double>                                       &local_load) const
  {
    // The prescribed normal stress -p_0 n on the open faces of the cell.
    if (!boundary.has_open_boundary() || !cell->at_boundary())
      return;
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary()
          && boundary.is_open(cell->face(f)->boundary_id()))
      {
        fe_face_values.reinit(cell, f);
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
        {
          const double p0
            = boundary.open_pressure(fe_face_values.quadrature_point(q), time);
          if (p0 == 0.)
            continue;
          const Tensor<1, dim> traction = -p0 * fe_face_values.normal_vector(q);
          for (unsigned int i = 0; i < reference.n_dc; ++i)
            if (reference.component[i] < dim)
            {
              const double t = traction[reference.component[i]]
                               * fe_face_values.shape_value(i, q)
                               * fe_face_values.JxW(q);
              local_rhs(i) += t;
              local_load(i) += t;
            }
        }
      }
  }

  template <int dim>
  double
  NavierStokesSolver<dim>::assemble_residual(const VectorType         &U,
                                             const TimeDiscretisation &td)
  {
    TimerOutput::Scope t(timer, "assembly: residual");
    using R                         = TaylorHoodReference<dim>;
    using Scatter                   = typename CellAssemblyData<dim>::Scatter;
    constexpr unsigned int nq       = R::n_q;
    constexpr unsigned int ndc      = R::n_dc;
    const R               &ref      = reference;
    const bool             unsteady = !td.steady;

    system_rhs        = 0.;
    load_vector       = 0.;
    residual_diagonal = 0.;
    FEValues<dim>       fe_values(mapping,
                            fe,
                            quadrature,
                            update_gradients | update_quadrature_points
                              | update_JxW_values);
    FEFaceValues<dim>   fe_face_values(mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors
                                       | update_quadrature_points
                                       | update_JxW_values);
    CellGeometry<dim>   geometry;
    MaterialInputs<dim> in(nq);
    MaterialOutputs     out(nq);
    in.time = td.time;
    std::vector<Vector<double>> body(nq, Vector<double>(dim));
    if (equations.body_force)
      equations.body_force->set_time(td.time);

    const auto U_values    = read_values(U);
    const auto old_values  = read_values(old);
    const auto oo_values   = read_values(old_old);
    auto       rhs_values  = write_values(system_rhs);
    auto       load_values = write_values(load_vector);
    auto       diag_values = write_values(residual_diagonal);

    VelocityNodes<dim>       ul, uo, uoo, ru, lu, du;
    PressureNodes<dim>       pl, po, poo, rp, dp;
    const PressureNodes<dim> no_pressure_load{};
    PointTensors<dim>        dudt;
    Vector<double> local_rhs(ndc), local_load(ndc), local_diagonal(ndc);
    std::vector<types::global_dof_index> dof_indices(ndc);

    const auto &cells = cell_data.cells();
    state.cells.resize(cells.size());
    for (unsigned int ci = 0; ci < cells.size(); ++ci)
    {
      const auto &c = cells[ci];
      geometry.reinit(c, ref, fe_values);
      gather<dim>(c, ref, U_values, ul, pl);
      if (unsteady)
      {
        gather<dim>(c, ref, old_values, uo, po);
        gather<dim>(c, ref, oo_values, uoo, poo);
      }
      evaluate_point_state<dim>(
        ref, geometry, ul, pl, uo, uoo, td, in, dudt, state.cells[ci]);
      if (phase_evaluator)
        phase_evaluator(c.cell, quadrature, in.phase);
      material.evaluate(in, out);
      if (equations.body_force)
        equations.body_force->vector_value_list(in.position, body);
      add_point_residuals<dim>(ref,
                               geometry,
                               equations,
                               in,
                               out,
                               body,
                               dudt,
                               unsteady,
                               state.cells[ci],
                               ru,
                               lu,
                               rp);

      add_point_diagonal<dim>(
        ref, geometry, unsteady ? td.a0 : 0., state.cells[ci], du, dp);
      copy_to_local_vector<dim>(ref, ru, rp, local_rhs);
      copy_to_local_vector<dim>(ref, lu, no_pressure_load, local_load);
      copy_to_local_vector<dim>(ref, du, dp, local_diagonal);
      add_open_boundary_traction(
        c.cell, td.time, fe_face_values, local_rhs, local_load);

      if (c.scatter != Scatter::generic)
      {
        add_vector(cell_data, c, local_rhs, rhs_values);
        add_vector(cell_data, c, local_load, load_values);
        add_vector(cell_data, c, local_diagonal, diag_values);
      }
      else
      {
        for (unsigned int k = 0; k < ndc; ++k)
          dof_indices[k] = c.dofs[k];
        zero_constraints.distribute_local_to_global(local_rhs,
                                                    dof_indices,
                                                    system_rhs);
        zero_constraints.distribute_local_to_global(local_load,
                                                    dof_indices,
                                                    load_vector);
        zero_constraints.distribute_local_to_global(local_diagonal,
                                                    dof_indices,
                                                    residual_diagonal);
      }
    }
    state.valid = true;

    system_rhs.compress(VectorOperation::add);
    load_vector.compress(VectorOperation::add);
    residual_diagonal.compress(VectorOperation::add);
    load_norm            = load_vector.l2_norm();
    scaled_residual_norm = jacobi_scaled_norm(system_rhs);
    scaled_load_norm     = jacobi_scaled_norm(load_vector);
    return system_rhs.l2_norm();
  }

  template <int dim>
  double NavierStokesSolver<dim>::jacobi_scaled_norm(const VectorType &v) const
  {
    double sum = 0.;
    for (unsigned int b = 0; b < v.n_blocks(); ++b)
    {
      const auto *x = v.block(b).begin();
      const auto *d = residual_diagonal.block(b).begin();
      const auto  n = v.block(b).locally_owned_size();
      for (std::size_t j = 0; j < n; ++j)
        if (d[j] > 0.)
          sum += (x[j] / d[j]) * (x[j] / d[j]);
    }
    return std::sqrt(Utilities::MPI::sum(sum, comm));
  }

  namespace
  {
    // The velocity-velocity blocks A[c][d] (n_u x n_u each, row a = test
    // function N_a e_c, column b = trial N_b e_d) of one quadrature point,
    // added to A:
    //   w eta (delta_cd g.g + g_d[a] g_c[b])
    //   + delta_cd w rho N_a (a0 N_b + u.g[b])                (mass, Oseen)
    //   [+ w c_strain (DG_c[a] DL_d[b] + DL_c[a] DG_d[b]) / 2
    //    + w rho (grad u)_cd N_a N_b]                              (Newton)
    // with g[d][a] = d_d N_a, DG_c[a] = (D(u) grad N_a)_c and DL the same
    // with the strain rate of the yield-stress direction, (gamma_dot / 2)
    // Lambda for the primal-dual tangent, D(u) itself (DL = DG) for Newton.
    template <int dim, bool newton>
    void add_velocity_blocks(
      const std::array<std::array<double, TaylorHoodReference<dim>::n_u>, dim>
                                                              &g,
      const std::array<double, TaylorHoodReference<dim>::n_u> &N,
      const std::array<double, TaylorHoodReference<dim>::n_u> &m,
      const std::array<std::array<double, TaylorHoodReference<dim>::n_u>, dim>
        &DG,
      const std::array<std::array<double, TaylorHoodReference<dim>::n_u>, dim>
                           &DL,
      const double          we,
      const double          wc,
      const Tensor<2, dim> &wr_grad_u,
      double               *A)
    {
      constexpr unsigned int nu = TaylorHoodReference<dim>::n_u;
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int d = 0; d < dim; ++d)
        {
          double *Acd = A + (c * dim + d) * nu * nu;
          for (unsigned int a = 0; a < nu; ++a)
          {
            double *row = Acd + a * nu;
            // Coefficients of g[e][b], m[b], DG[d][b] and N[b] in row a.
            std::array<double, dim> pg;
            for (unsigned int e = 0; e < dim; ++e)
              pg[e]
                = (c == d ? we * g[e][a] : 0.) + (e == c ? we * g[d][a] : 0.);
            const double pm = c == d ? N[a] : 0.;
            const double pd = newton ? 0.5 * wc * DG[c][a] : 0.;
            const double pl = newton ? 0.5 * wc * DL[c][a] : 0.;
            const double pn = newton ? wr_grad_u[c][d] * N[a] : 0.;
            for (unsigned int b = 0; b < nu; ++b)
            {
              double v = pm * m[b];
              for (unsigned int e = 0; e < dim; ++e)
                v += pg[e] * g[e][b];
              if (newton)
                v += pd * DL[d][b] + pl * DG[d][b] + pn * N[b];
              row[b] += v;
            }
          }
        }
    }
  } // namespace

  namespace
  {
    // The local blocks of one cell's linearisation: A[c][d] (velocity-
    // velocity, nu x nu each), BT[c] (velocity test, pressure trial) and
    // B[c] (pressure test, velocity trial), and the Schur-complement
    // matrices (pressure mass 1/eta, pressure Laplacian 1/rho).
    template <int dim> struct LocalBlocks
    {
      using R               = TaylorHoodReference<dim>;
      std::vector<double> A = std::vector<double>(dim * dim * R::n_u * R::n_u);
      std::array<std::array<std::array<double, R::n_p>, R::n_u>, dim> BT;
      std::array<std::array<std::array<double, R::n_u>, R::n_p>, dim> B;
      FullMatrix<double> matrix{R::n_dc, R::n_dc}, mass{R::n_dc, R::n_dc},
        laplace{R::n_dc, R::n_dc};

      void clear(const bool schur, const bool with_laplace)
      {
        std::fill(A.begin(), A.end(), 0.);
        for (auto &x : BT)
          for (auto &y : x)
            y.fill(0.);
        for (auto &x : B)
          for (auto &y : x)
            y.fill(0.);
        if (schur)
          mass = 0.;
        if (with_laplace)
          laplace = 0.;
      }

      // A, BT and B in the FESystem's local order, into matrix.
      void copy_to_matrix(const TaylorHoodReference<dim> &ref)
      {
        constexpr unsigned int nu = R::n_u;
        for (unsigned int cc = 0; cc < dim; ++cc)
          for (unsigned int a = 0; a < nu; ++a)
          {
            const unsigned int i = ref.velocity_dof[cc][a];
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int b = 0; b < nu; ++b)
                matrix(i, ref.velocity_dof[d][b])
                  = A[((cc * dim + d) * nu + a) * nu + b];
            for (unsigned int p = 0; p < R::n_p; ++p)
            {
              matrix(i, ref.pressure_dof[p]) = BT[cc][a][p];
              matrix(ref.pressure_dof[p], i) = B[cc][p][a];
            }
          }
      }
    };

    // What the linearisation of one assembly adds at a quadrature point.
    template <int dim> struct PointMatrixOptions
    {
      bool   newton, schur, laplace, convect;
      double a0, spd_safety;
      /// The yield-stress directions of the primal-dual tangent (null:
      /// Newton's, n = 2 D(u) / gamma_dot).
      const std::array<SymmetricTensor<2, dim>, TaylorHoodReference<dim>::n_q>
        *directions = nullptr;
    };

    // The contribution of quadrature point q (state s) to the blocks: the
    // Picard or Newton tangent of the header's comment, with the SPD
    // safety alpha on the strain-rate term.
    template <int dim>
    void add_point_matrix(const TaylorHoodReference<dim>             &ref,
                          const CellGeometry<dim>                    &geometry,
                          const unsigned int                          q,
                          const typename QuadratureState<dim>::Point &s,
                          const PointMatrixOptions<dim>              &o,
                          LocalBlocks<dim>                           &blocks)
    {
      constexpr unsigned int        nu = TaylorHoodReference<dim>::n_u;
      constexpr unsigned int        np = TaylorHoodReference<dim>::n_p;
      const double                  w  = s.JxW;
      const double                  wr = w * s.rho;
      const auto                   &g  = geometry.gu[q];
      const auto                   &N  = ref.Nu[q];
      const auto                   &Np = ref.Np[q];
      const SymmetricTensor<2, dim> D  = symmetrize(s.grad_u);

      // Newton coefficients of the viscous term.
      double       c_strain = 0., c_pressure = 0.;
      const double gd = o.newton ? std::sqrt(2. * (D * D)) : 0.;
      if (o.newton)
      {
        const double de = s.eta_strain_rate;
        if (gd > 0. && de != 0.)
        {
          double alpha = 1.;
          if (de < 0. && s.eta + gd * de < (1. - o.spd_safety) * s.eta)
            alpha = o.spd_safety * s.eta / (-gd * de);
          c_strain = 4. * alpha * de / gd;
        }
        c_pressure = 2. * s.eta_pressure;
      }
      // The strain rate of the yield-stress direction in the tangent
      // (Newton's: D itself, DL = DG).
      SymmetricTensor<2, dim> DLambda;
      if (o.directions)
        DLambda = (0.5 * gd) * (*o.directions)[q];
      std::array<double, nu>                  m;
      std::array<std::array<double, nu>, dim> DG, DL;
      for (unsigned int b = 0; b < nu; ++b)
      {
        double ug = 0.;
        if (o.convect)
          for (unsigned int d = 0; d < dim; ++d)
            ug += s.u[d] * g[d][b];
        m[b] = wr * (o.a0 * N[b] + ug);
        if (o.newton)
          for (unsigned int cc = 0; cc < dim; ++cc)
          {
            double x = 0., y = 0.;
            for (unsigned int d = 0; d < dim; ++d)
            {
              x += D[cc][d] * g[d][b];
              if (o.directions)
                y += DLambda[cc][d] * g[d][b];
            }
            DG[cc][b] = x;
            DL[cc][b] = y;
          }
      }
      if (o.newton)
        add_velocity_blocks<dim, true>(g,
                                       N,
                                       m,
                                       DG,
                                       o.directions ? DL : DG,
                                       w * s.eta,
                                       w * c_strain,
                                       o.convect ? wr * s.grad_u
                                                 : Tensor<2, dim>(),
                                       blocks.A.data());
      else
        add_velocity_blocks<dim, false>(
          g, N, m, DG, DG, w * s.eta, 0., Tensor<2, dim>(), blocks.A.data());

      for (unsigned int cc = 0; cc < dim; ++cc)
        for (unsigned int a = 0; a < nu; ++a)
        {
          const double ga  = -w * g[cc][a];
          const double dga = o.newton ? w * c_pressure * DG[cc][a] : 0.;
          for (unsigned int p = 0; p < np; ++p)
          {
            blocks.BT[cc][a][p] += (ga + dga) * Np[p];
            blocks.B[cc][p][a] += ga * Np[p];
          }
        }
      if (o.schur)
        for (unsigned int p = 0; p < np; ++p)
          for (unsigned int r = 0; r < np; ++r)
          {
            const unsigned i = ref.pressure_dof[p], j = ref.pressure_dof[r];
            blocks.mass(i, j) += Np[p] * Np[r] / s.eta * w;
            if (o.laplace)
            {
              double gg = 0.;
              for (unsigned int d = 0; d < dim; ++d)
                gg += geometry.gp[q][d][p] * geometry.gp[q][d][r];
              blocks.laplace(i, j) += gg / s.rho * w;
            }
          }
    }
  } // namespace

  template <int dim>
  void NavierStokesSolver<dim>::add_open_boundary_penalty(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const double                                          inv_rho,
    const double                                          volume,
    FEFaceValues<dim>                                    &fe_face_values,
    FullMatrix<double>                                   &local_laplace) const
  {
    // The weak Dirichlet term of the preconditioner's Laplacian on open
    // faces (the traction fixes the pressure there; penalty c/h with the
    // cell's mean 1/rho), which makes it Cahouet-Chabard's and non-singular.
    const double penalty = linear_solver.parameters().laplace_open_penalty;
    if (penalty <= 0. || !boundary.has_open_boundary() || !cell->at_boundary())
      return;
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary()
          && boundary.is_open(cell->face(f)->boundary_id()))
      {
        fe_face_values.reinit(cell, f);
        const double pen
          = penalty * inv_rho / volume / cell->minimum_vertex_distance();
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          for (unsigned int p = 0; p < reference.n_p; ++p)
            for (unsigned int r = 0; r < reference.n_p; ++r)
            {
              const unsigned i = reference.pressure_dof[p],
                             j = reference.pressure_dof[r];
              local_laplace(i, j) += pen * fe_face_values.shape_value(i, q)
                                     * fe_face_values.shape_value(j, q)
                                     * fe_face_values.JxW(q);
            }
      }
  }

  template <int dim>
  void
  NavierStokesSolver<dim>::assemble_matrix(const TimeDiscretisation &td,
                                           const Linearisation linearisation)
  {
    TimerOutput::Scope t(timer, "assembly: matrix");
    AssertThrow(state.valid, ExcInternalError());
    using R                     = TaylorHoodReference<dim>;
    using Scatter               = typename CellAssemblyData<dim>::Scatter;
    constexpr unsigned int  nq  = R::n_q;
    constexpr unsigned int  ndc = R::n_dc;
    const R                &ref = reference;
    PointMatrixOptions<dim> o;
    o.newton     = linearisation != Linearisation::picard;
    o.schur      = linear_solver.needs_pressure_matrices();
    o.laplace    = o.schur && !td.steady;
    o.convect    = equations.convection;
    o.a0         = td.steady ? 0. : td.a0;
    o.spd_safety = spd_safety;

    system_matrix = 0.;
    if (o.schur)
      pressure_mass = 0.;
    if (o.laplace)
      pressure_laplace = 0.;

    FEValues<dim>     fe_values(mapping,
                            fe,
                            quadrature,
                            update_gradients | update_quadrature_points
                              | update_JxW_values);
    FEFaceValues<dim> fe_face_values(mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_JxW_values);
    CellGeometry<dim> geometry;

    // CSR values of every block of the system matrix.
    const unsigned int    nb = system_matrix.n_block_rows();
    std::vector<double *> csr(nb * nb, nullptr);
    bool                  have_csr = true;
    for (unsigned int bi = 0; bi < nb; ++bi)
      for (unsigned int bj = 0; bj < nb; ++bj)
        have_csr = CellAssemblyData<dim>::csr_values(system_matrix,
                                                     bi,
                                                     bj,
                                                     csr[bi * nb + bj])
                   && have_csr;

    LocalBlocks<dim>                     blocks;
    std::vector<types::global_dof_index> dof_indices(ndc);
    const auto                          &cells = cell_data.cells();
    for (unsigned int ci = 0; ci < cells.size(); ++ci)
    {
      const auto &c  = cells[ci];
      const auto &st = state.cells[ci];
      geometry.reinit(c, ref, fe_values);
      blocks.clear(o.schur, o.laplace);
      o.directions = linearisation == Linearisation::primal_dual
                       ? &dual_stress.cell(ci)
                       : nullptr;
      for (unsigned int q = 0; q < nq; ++q)
        add_point_matrix<dim>(ref, geometry, q, st[q], o, blocks);
      blocks.copy_to_matrix(ref);
      if (o.laplace)
      {
        double inv_rho = 0., volume = 0.;
        for (unsigned int q = 0; q < nq; ++q)
          inv_rho += st[q].JxW / st[q].rho, volume += st[q].JxW;
        add_open_boundary_penalty(
          c.cell, inv_rho, volume, fe_face_values, blocks.laplace);
      }

      for (unsigned int k = 0; k < ndc; ++k)
        dof_indices[k] = c.dofs[k];
      if (c.scatter != Scatter::generic && have_csr)
        add_matrix(cell_data, c, blocks.matrix, csr, nb);
      else
        zero_constraints.distribute_local_to_global(blocks.matrix,
                                                    dof_indices,
                                                    system_matrix);
      if (o.schur)
        zero_constraints.distribute_local_to_global(blocks.mass,
                                                    dof_indices,
                                                    pressure_mass);
      if (o.laplace)
        zero_constraints.distribute_local_to_global(blocks.laplace,
                                                    dof_indices,
                                                    pressure_laplace);
    }

    system_matrix.compress(VectorOperation::add);
    if (o.schur)
      pressure_mass.compress(VectorOperation::add);
    if (o.laplace)
      pressure_laplace.compress(VectorOperation::add);
  }

  template double
  NavierStokesSolver<2>::assemble_residual(const VectorType &,
                                           const TimeDiscretisation &);
  template double
  NavierStokesSolver<3>::assemble_residual(const VectorType &,
                                           const TimeDiscretisation &);
  template double
  NavierStokesSolver<2>::jacobi_scaled_norm(const VectorType &) const;
  template double
  NavierStokesSolver<3>::jacobi_scaled_norm(const VectorType &) const;
  template void
  NavierStokesSolver<2>::assemble_matrix(const TimeDiscretisation &,
                                         Linearisation);
  template void
  NavierStokesSolver<3>::assemble_matrix(const TimeDiscretisation &,
                                         Linearisation);
} // namespace slump::fem
