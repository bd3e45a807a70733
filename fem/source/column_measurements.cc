#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_poly.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>

#include <slump/fem/column_measurements.h>

#include <slump/fem/column_two_phase_material.h>
#include <slump/fem/connected_front.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  ColumnMeasurements<dim>::ColumnMeasurements(
    const parallel::distributed::Triangulation<dim> &triangulation,
    const ColumnGeometry                            &geometry,
    const ColumnOutputParameters                    &output,
    const LevelSet<dim>                             &level_set,
    const NavierStokesSolver<dim>                   &flow,
    const double                                     velocity_scale)
      : triangulation(triangulation)
      , geometry(geometry)
      , output(output)
      , level_set(level_set)
      , flow(flow)
      , velocity_scale(velocity_scale)
  {
    static_assert(dim == 2, "the column measurements are written for 2-D");
    // Cell-centred lattice of the initial column: no point on a wall or on
    // the initial interface.
    const unsigned int nx = output.rupture_samples_x,
                       ny = output.rupture_samples_y;
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        lattice_points.emplace_back((i + 0.5) * geometry.column_width / nx,
                                    (j + 0.5) * geometry.column_height / ny);
    max_speed.assign(lattice_points.size(), 0.);
    first_time.assign(lattice_points.size()
                        * output.rupture_threshold_factors.size(),
                      std::numeric_limits<double>::infinity());
    tracers = lattice_points;
  }

  template <int dim>
  typename DoFHandler<dim>::active_cell_iterator
  ColumnMeasurements<dim>::locate(const Point<dim>      &p,
                                  const DoFHandler<dim> &dof_handler) const
  {
    const double     hx = geometry.domain_length / geometry.repetitions_x;
    const double     hy = geometry.domain_height / geometry.repetitions_y;
    const int        ix = std::clamp(int(std::floor(p[0] / hx)),
                              0,
                              int(geometry.repetitions_x) - 1);
    const int        iy = std::clamp(int(std::floor(p[1] / hy)),
                              0,
                              int(geometry.repetitions_y) - 1);
    const Point<dim> centre((ix + 0.5) * hx, (iy + 0.5) * hy);
    // The coarse cell whose centre is the one computed (the numbering of
    // the coarse cells is not assumed).
    typename Triangulation<dim>::cell_iterator cell = triangulation.end();
    for (auto c = triangulation.begin(0); c != triangulation.end(0); ++c)
      if (c->center().distance(centre) < 1e-8 * hx)
      {
        cell = c;
        break;
      }
    if (cell == triangulation.end())
      return typename DoFHandler<dim>::active_cell_iterator();
    while (cell->has_children())
    {
      const Point<dim> c     = cell->center();
      unsigned int     child = 0;
      for (unsigned int d = 0; d < dim; ++d)
        if (p[d] >= c[d])
          child |= (1u << d);
      cell = cell->child(child);
    }
    if (!cell->is_locally_owned())
      return typename DoFHandler<dim>::active_cell_iterator();
    return typename DoFHandler<dim>::active_cell_iterator(&triangulation,
                                                          cell->level(),
                                                          cell->index(),
                                                          &dof_handler);
  }

  template <int dim>
  std::vector<Tensor<1, dim>>
  ColumnMeasurements<dim>::velocities(const std::vector<Point<dim>> &points,
                                      std::vector<double>           *phi) const
  {
    const auto         &dof_handler = flow.get_dof_handler();
    const auto         &fe          = flow.get_fe();
    const auto         &ls_dof      = level_set.get_dof_handler();
    const auto         &ls_fe       = level_set.get_fe();
    std::vector<double> values(points.size() * (dim + 2), 0.);
    Vector<double>      local(fe.n_dofs_per_cell()),
      ls_local(ls_fe.n_dofs_per_cell());
    // All shape functions of a scalar FE_Q at once, from one evaluation of
    // its tensor-product basis (FE_Q numbers its shape functions as its
    // polynomial space does): the velocity element is the first base
    // element of the flow's system, the level set's its own.
    const auto basis_of = [](const FiniteElement<dim> &element)
    {
      const auto *q = dynamic_cast<const FE_Poly<dim> *>(&element);
      AssertThrow(q != nullptr,
                  ExcMessage("the column measurements expect FE_Q elements"));
      return &q->get_poly_space();
    };
    const auto         *velocity_basis = basis_of(fe.base_element(0));
    const auto         *ls_basis       = basis_of(ls_fe);
    std::vector<double> N_velocity(fe.base_element(0).n_dofs_per_cell()),
      N_level_set(ls_fe.n_dofs_per_cell());
    std::vector<Tensor<1, dim>> dN;
    std::vector<Tensor<2, dim>> d2N;
    std::vector<Tensor<3, dim>> d3N;
    std::vector<Tensor<4, dim>> d4N;
    for (unsigned int k = 0; k < points.size(); ++k)
    {
      const auto cell = locate(points[k], dof_handler);
      if (cell.state() != IteratorState::valid)
        continue;
      const Point<dim> lo = cell->vertex(0);
      const Point<dim> hi
        = cell->vertex(GeometryInfo<dim>::vertices_per_cell - 1);
      Point<dim> unit;
      for (unsigned int d = 0; d < dim; ++d)
        unit[d] = std::clamp((points[k][d] - lo[d]) / (hi[d] - lo[d]), 0., 1.);
      cell->get_dof_values(flow.solution(), local);
      velocity_basis->evaluate(unit, N_velocity, dN, d2N, d3N, d4N);
      for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const auto base = fe.system_to_base_index(i);
        if (base.first.first != 0)
          continue;                               // the pressure
        const unsigned int c = base.first.second; // velocity component
        values[k * (dim + 2) + c] += local[i] * N_velocity[base.second];
      }
      const typename DoFHandler<dim>::active_cell_iterator ls_cell(
        &triangulation, cell->level(), cell->index(), &ls_dof);
      ls_cell->get_dof_values(level_set.solution(), ls_local);
      ls_basis->evaluate(unit, N_level_set, dN, d2N, d3N, d4N);
      double v = 0.;
      for (unsigned int i = 0; i < ls_fe.n_dofs_per_cell(); ++i)
        v += ls_local[i] * N_level_set[i];
      values[k * (dim + 2) + dim]     = v;
      values[k * (dim + 2) + dim + 1] = 1.;
    }
    Utilities::MPI::sum(values, triangulation.get_communicator(), values);
    std::vector<Tensor<1, dim>> u(points.size());
    if (phi)
      phi->assign(points.size(), 1.);
    for (unsigned int k = 0; k < points.size(); ++k)
    {
      const double count = values[k * (dim + 2) + dim + 1];
      if (count == 0.)
        continue; // outside the domain
      for (unsigned int d = 0; d < dim; ++d)
        u[k][d] = values[k * (dim + 2) + d] / count;
      if (phi)
        (*phi)[k] = values[k * (dim + 2) + dim] / count;
    }
    return u;
  }

  template <int dim>
  double
  ColumnMeasurements<dim>::last_zero_on_axis(const unsigned int along) const
  {
    // Boundary x_(1-along) = 0: id 2 (base, y = 0) for along = 0, id 0
    // (symmetry plane) for along = 1.
    const types::boundary_id id     = along == 0 ? 2 : 0;
    const unsigned int       n      = 16;
    const auto              &ls_dof = level_set.get_dof_handler();
    const auto              &fe     = level_set.get_fe();
    Vector<double>           local(fe.n_dofs_per_cell());
    double                   last = 0.;
    for (const auto &cell : ls_dof.active_cell_iterators())
    {
      if (!cell->is_locally_owned() || !cell->at_boundary())
        continue;
      bool on = false;
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
          on = true;
      if (!on)
        continue;
      cell->get_dof_values(level_set.solution(), local);
      const double lo = cell->vertex(0)[along];
      const double hi
        = cell->vertex(GeometryInfo<dim>::vertices_per_cell - 1)[along];
      double prev_s = 0., prev_v = 0.;
      for (unsigned int k = 0; k <= n; ++k)
      {
        Point<dim> unit;
        unit[along]    = double(k) / n;
        const double s = lo + (hi - lo) * unit[along];
        double       v = 0.;
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          v += local[i] * fe.shape_value(i, unit);
        if (v < 0.)
          last = std::max(last, s);
        if (k > 0 && prev_v < 0. && v >= 0.)
          last = std::max(last, prev_s + (s - prev_s) * prev_v / (prev_v - v));
        prev_s = s, prev_v = v;
      }
    }
    return Utilities::MPI::max(last, triangulation.get_communicator());
  }

  template <int dim> double ColumnMeasurements<dim>::base_front() const
  {
    return last_zero_on_axis(0);
  }

  template <int dim> double ColumnMeasurements<dim>::runout() const
  {
    return std::max(last_zero_on_axis(0), level_set.rightmost_interface_x());
  }

  template <int dim> double ColumnMeasurements<dim>::connected_runout() const
  {
    // Raster points per finest cell edge: a spacing of 1/16 of a cell
    // leaves out a lens more than about 1.5/16 of a cell from the deposit.
    constexpr unsigned int             per_finest_cell = 16;
    const auto                        &comm = triangulation.get_communicator();
    const double                       base_front = last_zero_on_axis(0);
    std::vector<std::array<double, 2>> contour{{{base_front, 0.}}};
    for (const auto &p : level_set.interface_points())
      contour.push_back({{p[0], p[1]}});

    // The raster, aligned with the finest cells of the box mesh, covers
    // [0, X] x [0, Y] just beyond the contour.
    const unsigned int finest = triangulation.n_global_levels() - 1;
    const double       cell_x
      = geometry.domain_length / geometry.repetitions_x / double(1u << finest),
      cell_y
      = geometry.domain_height / geometry.repetitions_y / double(1u << finest);
    // The largest x of the whole contour is runout().
    double extent_x = 0., extent_y = 0.;
    for (const auto &p : contour)
      extent_x = std::max(extent_x, p[0]), extent_y = std::max(extent_y, p[1]);
    GranularRaster raster;
    raster.dx = cell_x / per_finest_cell;
    raster.dy = cell_y / per_finest_cell;
    raster.nx
      = std::min<unsigned int>(std::ceil((extent_x + 2. * cell_x) / raster.dx),
                               std::lround(geometry.domain_length / raster.dx));
    raster.ny
      = std::min<unsigned int>(std::ceil((extent_y + 2. * cell_y) / raster.dy),
                               std::lround(geometry.domain_height / raster.dy));
    raster.inside.assign(std::size_t(raster.nx) * raster.ny, 0);

    // Each rank samples its cells: a cell whose nodal values of phi are all
    // negative is granular throughout, one with all positive is air, and a
    // cut cell is evaluated at its raster points (m x m per cell, tabulated
    // once per m).
    const auto    &ls_dof = level_set.get_dof_handler();
    const auto    &fe     = level_set.get_fe();
    Vector<double> local(fe.n_dofs_per_cell());
    std::map<unsigned int, std::vector<double>> tables;
    for (const auto &cell : ls_dof.active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      const Point<dim> lo = cell->vertex(0);
      const long       i0 = std::lround(lo[0] / raster.dx),
                 j0       = std::lround(lo[1] / raster.dy);
      if (i0 >= long(raster.nx) || j0 >= long(raster.ny))
        continue;
      cell->get_dof_values(level_set.solution(), local);
      if (*std::min_element(local.begin(), local.end()) > 0.)
        continue;
      const unsigned int m = per_finest_cell << (finest - cell->level());
      const bool         all_granular
        = *std::max_element(local.begin(), local.end()) < 0.;
      auto &table = tables[m];
      if (!all_granular && table.empty())
        for (unsigned int b = 0; b < m; ++b)
          for (unsigned int a = 0; a < m; ++a)
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              table.push_back(
                fe.shape_value(i, Point<dim>((a + 0.5) / m, (b + 0.5) / m)));
      for (unsigned int b = 0; b < m && j0 + b < raster.ny; ++b)
        for (unsigned int a = 0; a < m && i0 + a < raster.nx; ++a)
        {
          bool inside = all_granular;
          if (!all_granular)
          {
            double     phi = 0.;
            const auto row = table.begin() + (a + m * b) * fe.n_dofs_per_cell();
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              phi += local[i] * row[i];
            inside = phi < 0.;
          }
          raster.inside[(i0 + a) + std::size_t(j0 + b) * raster.nx] = inside;
        }
    }
    // Every raster point lies inside exactly one active cell.
    Utilities::MPI::sum(raster.inside, comm, raster.inside);
    return connected_front(raster, contour, extent_x);
  }

  template <int dim>
  double ColumnMeasurements<dim>::max_tracer_displacement() const
  {
    double d = 0.;
    for (unsigned int k = 0; k < tracers.size(); ++k)
      d = std::max(d, tracers[k].distance(lattice_points[k]));
    return d;
  }

  template <int dim> double ColumnMeasurements<dim>::height() const
  {
    return last_zero_on_axis(1);
  }

  template <int dim>
  std::vector<Point<dim>> ColumnMeasurements<dim>::free_surface() const
  {
    std::vector<Point<dim>> points = level_set.interface_points();
    // Polar angle around the corner (0, 0), from the axis (pi/2) to the
    // base (0); ties broken by the radius for a deterministic order.
    std::sort(points.begin(),
              points.end(),
              [](const Point<dim> &a, const Point<dim> &b)
              {
                const double ta = std::atan2(a[1], a[0]),
                             tb = std::atan2(b[1], b[0]);
                if (ta != tb)
                  return ta > tb;
                return a.norm() < b.norm();
              });
    return points;
  }

  template <int dim> double ColumnMeasurements<dim>::granular_max_speed() const
  {
    const auto                      &dof_handler = flow.get_dof_handler();
    const QGauss<dim>                quadrature(3);
    FEValues<dim>                    fe_values(flow.get_mapping(),
                            flow.get_fe(),
                            quadrature,
                            update_values);
    const FEValuesExtractors::Vector velocities(0);
    std::vector<Tensor<1, dim>>      u(quadrature.size());
    std::vector<double>              phi(quadrature.size());
    const LevelSetPhase<dim>         phase(level_set);
    double                           m = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        phase.level_set_values(cell, quadrature, phi);
        if (*std::min_element(phi.begin(), phi.end()) >= 0.)
          continue;
        fe_values.reinit(cell);
        fe_values[velocities].get_function_values(flow.solution(), u);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          if (phi[q] < 0.)
            m = std::max(m, u[q].norm());
      }
    return Utilities::MPI::max(m, triangulation.get_communicator());
  }

  template <int dim>
  void ColumnMeasurements<dim>::update(const double t, const double dt)
  {
    const bool in_detection_time
      = output.rupture_detection_time <= 0.
        || t <= output.rupture_detection_time * (1. + 1e-12);
    const auto         &factors = output.rupture_threshold_factors;
    std::vector<double> phi;
    const auto          u = velocities(lattice_points, &phi);
    for (unsigned int k = 0; k < lattice_points.size(); ++k)
      if (phi[k] < 0.)
      {
        const double speed = u[k].norm() / velocity_scale;
        if (in_detection_time)
          max_speed[k] = std::max(max_speed[k], speed);
        for (unsigned int m = 0; m < factors.size(); ++m)
        {
          double &first = first_time[k * factors.size() + m];
          if (speed >= factors[m] * output.rupture_threshold
              && first == std::numeric_limits<double>::infinity())
            first = t;
        }
      }
    const auto ut = velocities(tracers, nullptr);
    for (unsigned int k = 0; k < tracers.size(); ++k)
    {
      tracers[k] += dt * ut[k];
      // Material cannot leave through the walls: keep the tracers inside.
      tracers[k][0] = std::clamp(tracers[k][0], 0., geometry.domain_length);
      tracers[k][1] = std::clamp(tracers[k][1], 0., geometry.domain_height);
    }
  }

  template <int dim>
  std::vector<double> ColumnMeasurements<dim>::row_heights() const
  {
    std::vector<double> y(output.rupture_samples_y);
    for (unsigned int j = 0; j < y.size(); ++j)
      y[j] = lattice_points[j * output.rupture_samples_x][1];
    return y;
  }

  template <int dim> RuptureLine ColumnMeasurements<dim>::rupture_line() const
  {
    return fit_rupture_line(row_heights(),
                            output.rupture_samples_x,
                            geometry.column_width / output.rupture_samples_x,
                            [&](const unsigned int k) {
                              return max_speed[k] >= output.rupture_threshold;
                            });
  }

  template <int dim>
  std::vector<typename ColumnMeasurements<dim>::RuptureTableEntry>
  ColumnMeasurements<dim>::rupture_table() const
  {
    const auto                    &factors = output.rupture_threshold_factors;
    const auto                     heights = row_heights();
    std::vector<RuptureTableEntry> table;
    for (unsigned int m = 0; m < factors.size(); ++m)
      for (const double window : output.rupture_windows)
      {
        const double end = window > 0. ? window * (1. + 1e-12)
                                       : std::numeric_limits<double>::max();
        table.push_back(
          {factors[m],
           window,
           fit_rupture_line(heights,
                            output.rupture_samples_x,
                            geometry.column_width / output.rupture_samples_x,
                            [&](const unsigned int k) {
                              return first_time[k * factors.size() + m] <= end;
                            })});
      }
    return table;
  }

  template <int dim>
  CornerDeformation
  ColumnMeasurements<dim>::corner_deformation(const RuptureLine &line,
                                              const double       margin,
                                              const double surface_margin) const
  {
    CornerDeformation result;
    if (!line.measurable)
      return result;
    // Tracers whose initial point lies above-right of the rupture line
    // x = a + s y by more than margin (distance to the line).
    const double              norm = std::sqrt(1. + line.slope * line.slope);
    std::vector<unsigned int> corner;
    for (unsigned int k = 0; k < lattice_points.size(); ++k)
    {
      const Point<dim> &p = lattice_points[k];
      const double      distance
        = (p[0] - line.intercept - line.slope * p[1]) / norm;
      // Also away from the initial free faces x = R0 and y = H0, where the
      // material lies in the smoothed interface and its tracers follow the
      // air-granular mixture rather than the grains.
      if (distance > margin && p[0] < geometry.column_width - surface_margin
          && p[1] < geometry.column_height - surface_margin)
        corner.push_back(k);
    }
    result.tracers = corner.size();
    if (corner.size() < 3)
      return result;
    // Best rigid motion x -> R x + b (2-D Procrustes): with centred
    // coordinates p (initial) and q (final), the rotation angle is
    // atan2(sum p x q, sum p . q).
    Point<dim> c0, c1;
    for (const auto k : corner)
      c0 += lattice_points[k] / double(corner.size()),
        c1 += tracers[k] / double(corner.size());
    double sin_sum = 0., cos_sum = 0., size = 0.;
    for (const auto k : corner)
    {
      const Tensor<1, dim> p = lattice_points[k] - c0, q = tracers[k] - c1;
      cos_sum += p * q;
      sin_sum += p[0] * q[1] - p[1] * q[0];
      size += p.norm_square();
    }
    const double theta    = std::atan2(sin_sum, cos_sum);
    double       residual = 0.;
    for (const auto k : corner)
    {
      const Tensor<1, dim> p = lattice_points[k] - c0, q = tracers[k] - c1;
      Tensor<1, dim>       rp;
      rp[0] = std::cos(theta) * p[0] - std::sin(theta) * p[1];
      rp[1] = std::sin(theta) * p[0] + std::cos(theta) * p[1];
      residual += (q - rp).norm_square();
    }
    result.measurable   = true;
    result.rms_residual = std::sqrt(residual / corner.size());
    result.rms_size     = std::sqrt(size / corner.size());
    result.rotation_deg = theta * 180. / numbers::PI;
    result.translation  = c1.distance(c0);
    return result;
  }

  template <int dim>
  void ColumnMeasurements<dim>::write_moving_region(
    const std::string &file_name) const
  {
    if (Utilities::MPI::this_mpi_process(triangulation.get_communicator()) != 0)
      return;
    std::ofstream f(file_name);
    f << "x0,y0,max_speed,moved,x,y\n" << std::setprecision(10);
    for (unsigned int k = 0; k < lattice_points.size(); ++k)
      f << lattice_points[k][0] << "," << lattice_points[k][1] << ","
        << max_speed[k] << ","
        << (max_speed[k] >= output.rupture_threshold ? 1 : 0) << ","
        << tracers[k][0] << "," << tracers[k][1] << "\n";
  }

  template <int dim> std::vector<double> ColumnMeasurements<dim>::state() const
  {
    std::vector<double> s = max_speed;
    for (const auto &p : tracers)
      for (unsigned int d = 0; d < dim; ++d)
        s.push_back(p[d]);
    s.insert(s.end(), first_time.begin(), first_time.end());
    return s;
  }

  template <int dim>
  void ColumnMeasurements<dim>::set_state(const std::vector<double> &s)
  {
    const std::size_t n = max_speed.size();
    AssertThrow(s.size() == n * (1 + dim) + first_time.size(),
                ExcMessage("checkpoint: the lattice of the measurements "
                           "does not match the parameter file"));
    std::copy(s.begin(), s.begin() + n, max_speed.begin());
    for (unsigned int k = 0; k < tracers.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        tracers[k][d] = s[n + k * dim + d];
    std::copy(s.begin() + n * (1 + dim), s.end(), first_time.begin());
  }

  template class ColumnMeasurements<2>;
} // namespace slump::fem
