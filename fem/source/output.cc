#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <slump/common/errors.h>
#include <slump/fem/output.h>

#include <cmath>
#include <fstream>
#include <iomanip>

namespace slump::fem
{
  using namespace dealii;

  void ProfileParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Profile start",
                      "",
                      Patterns::Anything(),
                      "First point (dim coordinates) of a line along which "
                      "the final solution is sampled into profile.csv (empty: "
                      "no profile).");
    prm.declare_entry("Profile end",
                      "",
                      Patterns::Anything(),
                      "Last point of the profile line.");
    prm.declare_entry("Profile points",
                      "101",
                      Patterns::Integer(2),
                      "Number of equally spaced points of the profile.");
    prm.leave_subsection();
  }

  void ProfileParameters::parse_parameters(ParameterHandler  &prm,
                                           const unsigned int dim)
  {
    prm.enter_subsection("Output");
    auto point = [&](const std::string &entry)
    {
      std::vector<double> p;
      for (const auto &s : Utilities::split_string_list(prm.get(entry)))
        try
        {
          p.push_back(Utilities::string_to_double(s));
        }
        catch (...)
        {
          throw slump::BadInput("Output/" + entry + ": '" + s
                                + "' is not a number");
        }
      if (!p.empty() && p.size() != dim)
        throw slump::BadInput("Output/" + entry + ": needs "
                              + std::to_string(dim) + " coordinates");
      return p;
    };
    start  = point("Profile start");
    end    = point("Profile end");
    points = prm.get_integer("Profile points");
    if (start.empty() != end.empty())
      throw slump::BadInput(
        "Output/Profile end: give both Profile start and Profile end");
    prm.leave_subsection();
  }

  namespace
  {
    // gamma_dot, eta, I, the phase H and rho of the material from the
    // solution values and gradients (and the case's phase at the points).
    template <int dim>
    class MaterialPostprocessor : public DataPostprocessor<dim>
    {
    public:
      MaterialPostprocessor(const MaterialModel<dim> &material,
                            const DoFHandler<dim>    &flow_dofs,
                            const PhaseAtPoints<dim> &phase,
                            const double              time)
          : material(material)
          , flow_dofs(flow_dofs)
          , phase(phase)
          , time(time)
      {
      }

      void evaluate_vector_field(
        const DataPostprocessorInputs::Vector<dim> &inputs,
        std::vector<Vector<double>>                &computed) const override
      {
        const unsigned int  n = inputs.solution_values.size();
        MaterialInputs<dim> in(n);
        MaterialOutputs     out(n);
        in.time = time;
        if (phase)
        {
          const auto cell = inputs.template get_cell<dim>();
          const typename DoFHandler<dim>::active_cell_iterator active(
            &flow_dofs.get_triangulation(),
            cell->level(),
            cell->index(),
            &flow_dofs);
          phase(active, inputs.evaluation_points, in.phase);
        }
        for (unsigned int q = 0; q < n; ++q)
        {
          in.position[q] = inputs.evaluation_points[q];
          in.pressure[q] = inputs.solution_values[q][dim];
          Tensor<2, dim> grad;
          for (unsigned int d = 0; d < dim; ++d)
            grad[d] = inputs.solution_gradients[q][d];
          in.strain_rate[q] = symmetrize(grad);
        }
        material.evaluate(in, out);
        for (unsigned int q = 0; q < n; ++q)
        {
          computed[q](0)
            = std::sqrt(2. * (in.strain_rate[q] * in.strain_rate[q]));
          computed[q](1) = out.viscosity[q];
          computed[q](2) = out.inertial_number[q];
          computed[q](3) = in.phase[q];
          computed[q](4) = out.density[q];
        }
      }

      std::vector<std::string> get_names() const override
      {
        return {
          "strain_rate", "viscosity", "inertial_number", "phase", "density"};
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        return std::vector<
          DataComponentInterpretation::DataComponentInterpretation>(
          5, DataComponentInterpretation::component_is_scalar);
      }

      UpdateFlags get_needed_update_flags() const override
      {
        return update_values | update_gradients | update_quadrature_points;
      }

    private:
      const MaterialModel<dim> &material;
      const DoFHandler<dim>    &flow_dofs;
      const PhaseAtPoints<dim> &phase;
      const double              time;
    };
  } // namespace

  template <int dim>
  FieldWriter<dim>::FieldWriter(const std::string &directory)
      : directory(directory)
  {
  }

  template <int dim>
  void FieldWriter<dim>::set_times(const std::vector<double> &times)
  {
    written = times;
    records.clear();
    for (unsigned int i = 0; i < times.size(); ++i)
      records.emplace_back(times[i],
                           "solution_" + Utilities::int_to_string(i, 4)
                             + ".pvtu");
  }

  template <int dim>
  void FieldWriter<dim>::write(const NavierStokesSolver<dim>       &solver,
                               const double                         time,
                               const std::vector<OutputField<dim>> &extra,
                               const PhaseAtPoints<dim>            &phase)
  {
    const auto &dof_handler = solver.get_dof_handler();
    const auto &tria        = dof_handler.get_triangulation();
    MPI_Comm    comm        = dof_handler.get_communicator();

    DataOut<dim> data_out;
    data_out.attach_triangulation(tria);
    std::vector<std::string> names(dim, "velocity");
    names.emplace_back("pressure");
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(dim,
                     DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(dof_handler,
                             solver.solution(),
                             names,
                             interpretation);
    for (const auto &field : extra)
      data_out.add_data_vector(*field.dof_handler, *field.vector, field.name);
    const MaterialPostprocessor<dim> derived(solver.material_model(),
                                             dof_handler,
                                             phase,
                                             time);
    data_out.add_data_vector(dof_handler, solver.solution(), derived);
    Vector<float> partition(tria.n_active_cells());
    for (unsigned int i = 0; i < partition.size(); ++i)
      partition(i) = tria.locally_owned_subdomain();
    data_out.add_data_vector(partition, "partition");
    data_out.build_patches(solver.get_mapping(), 2);
    // deal.II compresses with zlib's best compression by default, which
    // costs several times its fastest level for files a few per cent
    // smaller; the fields are written often and read once.
    DataOutBase::VtkFlags flags;
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    data_out.set_flags(flags);

    const std::string pvtu = data_out.write_vtu_with_pvtu_record(
      directory + "/", "solution", written.size(), comm, 4, 0);
    records.emplace_back(time, pvtu);
    written.push_back(time);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
    {
      std::ofstream pvd(directory + "/solution.pvd");
      DataOutBase::write_pvd_record(pvd, records);
    }
  }

  template <int dim>
  std::vector<ProfileSample> sample_line(const NavierStokesSolver<dim> &solver,
                                         const Point<dim>              &start,
                                         const Point<dim>              &end,
                                         const unsigned int n_points,
                                         const double       time)
  {
    const auto         &dof_handler = solver.get_dof_handler();
    const auto         &mapping     = solver.get_mapping();
    const auto         &fe          = solver.get_fe();
    MPI_Comm            comm        = dof_handler.get_communicator();
    const unsigned      n_values    = 2 * dim + 4; // x, u, p, gd, eta, I
    std::vector<double> values(n_points * (n_values + 1), 0.);

    std::vector<Point<dim>> points(n_points);
    for (unsigned int i = 0; i < n_points; ++i)
      points[i] = start + (end - start) * (double(i) / (n_points - 1));
    std::vector<bool> found(n_points, false);

    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    MaterialInputs<dim>              in(1);
    MaterialOutputs                  out(1);
    in.time = time;
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      const auto box = cell->bounding_box();
      for (unsigned int i = 0; i < n_points; ++i)
      {
        if (found[i] || !box.point_inside(points[i], 1e-10))
          continue;
        Point<dim> unit;
        try
        {
          unit = mapping.transform_real_to_unit_cell(cell, points[i]);
        }
        catch (...)
        {
          continue;
        }
        if (!GeometryInfo<dim>::is_inside_unit_cell(unit, 1e-10))
          continue;
        unit = GeometryInfo<dim>::project_to_unit_cell(unit);
        const Quadrature<dim> quad(unit);
        FEValues<dim>         fe_values(mapping,
                                fe,
                                quad,
                                update_values | update_gradients
                                  | update_quadrature_points);
        fe_values.reinit(cell);
        std::vector<Tensor<1, dim>>          u(1);
        std::vector<SymmetricTensor<2, dim>> D(1);
        std::vector<double>                  p(1);
        fe_values[velocities].get_function_values(solver.solution(), u);
        fe_values[velocities].get_function_symmetric_gradients(
          solver.solution(), D);
        fe_values[pressure].get_function_values(solver.solution(), p);
        in.position[0]    = points[i];
        in.pressure[0]    = p[0];
        in.strain_rate[0] = D[0];
        solver.material_model().evaluate(in, out);
        double *v = &values[i * (n_values + 1)];
        for (unsigned int d = 0; d < dim; ++d)
          v[d] = points[i][d], v[dim + d] = u[0][d];
        v[2 * dim]     = p[0];
        v[2 * dim + 1] = std::sqrt(2. * (D[0] * D[0]));
        v[2 * dim + 2] = out.viscosity[0];
        v[2 * dim + 3] = out.inertial_number[0];
        v[n_values]    = 1.; // count
        found[i]       = true;
      }
    }
    // Points on a face between ranks are found by both: average.
    Utilities::MPI::sum(values, comm, values);
    std::vector<ProfileSample> samples;
    for (unsigned int i = 0; i < n_points; ++i)
    {
      const double *v     = &values[i * (n_values + 1)];
      const double  count = v[n_values];
      if (count == 0.)
        throw slump::BadInput("Output/Profile start: profile point "
                              + std::to_string(i) + " lies outside the domain");
      ProfileSample s;
      for (unsigned int d = 0; d < dim; ++d)
        s.coordinates.push_back(v[d] / count),
          s.velocity.push_back(v[dim + d] / count);
      s.pressure        = v[2 * dim] / count;
      s.strain_rate     = v[2 * dim + 1] / count;
      s.viscosity       = v[2 * dim + 2] / count;
      s.inertial_number = v[2 * dim + 3] / count;
      samples.push_back(s);
    }
    return samples;
  }

  template <int dim>
  void write_profile(const std::string                &file_name,
                     const std::vector<ProfileSample> &samples,
                     const Function<dim>              *exact,
                     const double                      time)
  {
    std::ofstream f(file_name);
    if (!f)
      throw slump::RunFailure("cannot write " + file_name);
    const char *axes[] = {"x", "y", "z"};
    for (unsigned int d = 0; d < dim; ++d)
      f << axes[d] << ",";
    for (unsigned int d = 0; d < dim; ++d)
      f << "u_" << axes[d] << ",";
    f << "p,strain_rate,viscosity,inertial_number";
    if (exact)
    {
      for (unsigned int d = 0; d < dim; ++d)
        f << ",exact_u_" << axes[d];
      f << ",exact_p";
    }
    f << "\n" << std::setprecision(12);
    for (const auto &s : samples)
    {
      for (const double c : s.coordinates)
        f << c << ",";
      for (const double u : s.velocity)
        f << u << ",";
      f << s.pressure << "," << s.strain_rate << "," << s.viscosity << ","
        << s.inertial_number;
      if (exact)
      {
        Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = s.coordinates[d];
        for (unsigned int c = 0; c < dim + 1; ++c)
          f << "," << exact->value(p, c);
      }
      f << "\n";
    }
    (void)time;
  }

  template <int dim>
  ErrorNorms compute_errors(const NavierStokesSolver<dim> &solver,
                            const Function<dim>           &exact)
  {
    const auto                      &dof_handler = solver.get_dof_handler();
    const auto                      &mapping     = solver.get_mapping();
    const auto                      &fe          = solver.get_fe();
    const auto                      &tria = dof_handler.get_triangulation();
    MPI_Comm                         comm = dof_handler.get_communicator();
    const QGauss<dim>                quadrature(fe.degree + 3);
    const FEValuesExtractors::Scalar pressure(dim);

    // Means of p_h - p and the exact norms.
    FEValues<dim>       fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_quadrature_points
                              | update_JxW_values);
    std::vector<double> p(quadrature.size());
    Vector<double>      e(dim + 1);
    double              dp = 0., measure = 0., u2 = 0., p2 = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values[pressure].get_function_values(solver.solution(), p);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          exact.vector_value(fe_values.quadrature_point(q), e);
          const double JxW = fe_values.JxW(q);
          dp += (p[q] - e[dim]) * JxW;
          measure += JxW;
          for (unsigned int d = 0; d < dim; ++d)
            u2 += e[d] * e[d] * JxW;
          p2 += e[dim] * e[dim] * JxW;
        }
      }
    dp      = Utilities::MPI::sum(dp, comm);
    measure = Utilities::MPI::sum(measure, comm);

    ErrorNorms norms;
    norms.velocity_L2_exact = std::sqrt(Utilities::MPI::sum(u2, comm));
    norms.pressure_L2_exact = std::sqrt(Utilities::MPI::sum(p2, comm));

    const ComponentSelectFunction<dim> velocity_mask(std::make_pair(0, dim),
                                                     dim + 1);
    const ComponentSelectFunction<dim> pressure_mask(dim, dim + 1);
    Vector<float>                      difference(tria.n_active_cells());
    VectorTools::integrate_difference(mapping,
                                      dof_handler,
                                      solver.solution(),
                                      exact,
                                      difference,
                                      quadrature,
                                      VectorTools::L2_norm,
                                      &velocity_mask);
    norms.velocity_L2 = VectorTools::compute_global_error(tria,
                                                          difference,
                                                          VectorTools::L2_norm);
    VectorTools::integrate_difference(mapping,
                                      dof_handler,
                                      solver.solution(),
                                      exact,
                                      difference,
                                      quadrature,
                                      VectorTools::H1_seminorm,
                                      &velocity_mask);
    norms.velocity_H1
      = VectorTools::compute_global_error(tria,
                                          difference,
                                          VectorTools::H1_seminorm);

    // The pressure up to a constant when its level is not fixed by an open
    // boundary: compare p_h - mean(p_h - p) with p.
    VectorType shifted(solver.solution());
    if (solver.pressure_is_pinned())
    {
      std::vector<IndexSet> parts;
      for (unsigned int b = 0; b < shifted.n_blocks(); ++b)
        parts.push_back(shifted.block(b).locally_owned_elements());
      VectorType owned(parts, comm);
      owned             = solver.solution();
      const double mean = dp / measure;
      for (const auto i :
           DoFTools::extract_dofs(dof_handler, fe.component_mask(pressure)))
      {
        const double v = owned(i);
        owned(i)       = v - mean;
      }
      owned.compress(VectorOperation::insert);
      shifted = owned;
    }
    VectorTools::integrate_difference(mapping,
                                      dof_handler,
                                      shifted,
                                      exact,
                                      difference,
                                      quadrature,
                                      VectorTools::L2_norm,
                                      &pressure_mask);
    norms.pressure_L2 = VectorTools::compute_global_error(tria,
                                                          difference,
                                                          VectorTools::L2_norm);
    return norms;
  }

  template class FieldWriter<2>;
  template class FieldWriter<3>;
  template std::vector<ProfileSample> sample_line(const NavierStokesSolver<2> &,
                                                  const Point<2> &,
                                                  const Point<2> &,
                                                  unsigned int,
                                                  double);
  template std::vector<ProfileSample> sample_line(const NavierStokesSolver<3> &,
                                                  const Point<3> &,
                                                  const Point<3> &,
                                                  unsigned int,
                                                  double);
  template void                       write_profile<2>(const std::string &,
                                 const std::vector<ProfileSample> &,
                                 const Function<2> *,
                                 double);
  template void                       write_profile<3>(const std::string &,
                                 const std::vector<ProfileSample> &,
                                 const Function<3> *,
                                 double);
  template ErrorNorms compute_errors(const NavierStokesSolver<2> &,
                                     const Function<2> &);
  template ErrorNorms compute_errors(const NavierStokesSolver<3> &,
                                     const Function<3> &);
} // namespace slump::fem
