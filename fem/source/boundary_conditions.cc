#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <slump/common/errors.h>
#include <slump/fem/boundary_conditions.h>
#include <slump/fem/functions.h>

#include <map>
#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  namespace
  {
    // "0, 2" -> {0, 2}; the entry name goes into the error message.
    std::set<types::boundary_id> parse_ids(const std::string &text,
                                           const std::string &entry)
    {
      std::set<types::boundary_id> ids;
      for (const auto &s : Utilities::split_string_list(text))
      {
        int id = -1;
        try
        {
          id = Utilities::string_to_int(s);
        }
        catch (...)
        {
          id = -1;
        }
        if (id < 0 || id >= 255)
          throw slump::BadInput("Boundary conditions/" + entry + ": '" + s
                                + "' is not a boundary id");
        ids.insert(static_cast<types::boundary_id>(id));
      }
      return ids;
    }

    std::string id_list(const std::set<types::boundary_id> &ids)
    {
      std::ostringstream s;
      bool               first = true;
      for (const auto i : ids)
        s << (first ? "" : ", ") << int(i), first = false;
      return s.str();
    }
  } // namespace

  template <int dim>
  void BoundaryConditions<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    const auto ids = Patterns::Anything();
    prm.declare_entry("No-slip",
                      "",
                      ids,
                      "Comma-separated boundary ids with u = 0.");
    prm.declare_entry("Free slip",
                      "",
                      ids,
                      "Boundary ids with u.n = 0 and no tangential traction "
                      "(symmetry planes, smooth walls).");
    prm.declare_entry("Prescribed velocity",
                      "",
                      ids,
                      "Boundary ids with u = g(x, t), g from the subsection "
                      "'Prescribed velocity function'.");
    prm.declare_entry("Open",
                      "",
                      ids,
                      "Boundary ids with the normal stress prescribed: "
                      "(2 eta D(u) - p I) n = -p_0 n, p_0 from the subsection "
                      "'Open boundary pressure' (0: traction-free).");
    prm.declare_entry("Periodic",
                      "",
                      ids,
                      "Pairs of periodic boundary ids as 'a:b', separated by "
                      "commas, e.g. '0:1' for x-periodicity of the box.");
    prm.enter_subsection("Prescribed velocity function");
    Functions::ParsedFunction<dim>::declare_parameters(prm, dim);
    prm.leave_subsection();
    prm.enter_subsection("Open boundary pressure");
    Functions::ParsedFunction<dim>::declare_parameters(prm, 1);
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  void BoundaryConditions<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    no_slip   = parse_ids(prm.get("No-slip"), "No-slip");
    free_slip = parse_ids(prm.get("Free slip"), "Free slip");
    prescribed
      = parse_ids(prm.get("Prescribed velocity"), "Prescribed velocity");
    open = parse_ids(prm.get("Open"), "Open");
    periodic.clear();
    for (const auto &s : Utilities::split_string_list(prm.get("Periodic")))
    {
      const auto ab = Utilities::split_string_list(s, ':');
      if (ab.size() != 2)
        throw slump::BadInput("Boundary conditions/Periodic: '" + s
                              + "' is not a pair 'a:b'");
      const auto a = parse_ids(ab[0], "Periodic"),
                 b = parse_ids(ab[1], "Periodic");
      periodic.push_back({*a.begin(), *b.begin(), 0});
    }
    prm.enter_subsection("Prescribed velocity function");
    velocity_function = std::make_unique<Functions::ParsedFunction<dim>>(dim);
    velocity_function->parse_parameters(prm);
    prm.leave_subsection();
    prm.enter_subsection("Open boundary pressure");
    pressure_function = std::make_unique<Functions::ParsedFunction<dim>>(1);
    pressure_function->parse_parameters(prm);
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  void BoundaryConditions<dim>::check_and_connect(
    parallel::distributed::Triangulation<dim> &triangulation)
  {
    const auto mesh_ids_v = triangulation.get_boundary_ids();
    const std::set<types::boundary_id>        mesh_ids(mesh_ids_v.begin(),
                                                mesh_ids_v.end());
    std::map<types::boundary_id, std::string> owner;
    auto                                      claim
      = [&](const std::set<types::boundary_id> &ids, const std::string &entry)
    {
      for (const auto id : ids)
      {
        if (mesh_ids.count(id) == 0)
          throw slump::BadInput("Boundary conditions/" + entry
                                + ": boundary id " + std::to_string(int(id))
                                + " does not exist in the mesh (its ids: "
                                + id_list(mesh_ids) + ")");
        if (owner.count(id))
          throw slump::BadInput("Boundary conditions/" + entry
                                + ": boundary id " + std::to_string(int(id))
                                + " already has a condition (" + owner[id]
                                + ")");
        owner[id] = entry;
      }
    };
    claim(no_slip, "No-slip");
    claim(free_slip, "Free slip");
    claim(prescribed, "Prescribed velocity");
    claim(open, "Open");
    for (auto &pair : periodic)
    {
      claim({pair.first}, "Periodic");
      claim({pair.second}, "Periodic");
      // The direction of the pair: the face of a coarse cell carrying the
      // first id; on the box, face f of a cell is normal to axis f / 2.
      bool found = false;
      for (const auto &cell : triangulation.cell_iterators_on_level(0))
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary()
              && cell->face(f)->boundary_id() == pair.first)
            pair.direction = f / 2, found = true;
      AssertThrow(found, ExcInternalError());
    }
    for (const auto id : mesh_ids)
      if (owner.count(id) == 0)
        throw slump::BadInput(
          "Boundary conditions: boundary id " + std::to_string(int(id))
          + " of the mesh has no condition (name it in No-slip, Free slip, "
            "Prescribed velocity, Open or Periodic)");
  }

  template <int dim>
  void BoundaryConditions<dim>::add_periodicity(
    parallel::distributed::Triangulation<dim> &triangulation) const
  {
    for (const auto &pair : periodic)
    {
      std::vector<GridTools::PeriodicFacePair<
        typename parallel::distributed::Triangulation<dim>::cell_iterator>>
        faces;
      GridTools::collect_periodic_faces(
        triangulation, pair.first, pair.second, pair.direction, faces);
      triangulation.add_periodicity(faces);
    }
  }

  template <int dim>
  void BoundaryConditions<dim>::make_constraints(
    const Mapping<dim>        &mapping,
    const DoFHandler<dim>     &dof_handler,
    AffineConstraints<double> &constraints,
    const double               time,
    const bool                 homogeneous) const
  {
    const FEValuesExtractors::Vector velocities(0);
    const ComponentMask              velocity_mask
      = dof_handler.get_fe().component_mask(velocities);

    // Periodicity first (velocity and pressure), then the Dirichlet values,
    // which AffineConstraints resolves through the periodic identities.
    for (const auto &pair : periodic)
      DoFTools::make_periodicity_constraints(
        dof_handler, pair.first, pair.second, pair.direction, constraints);

    const Functions::ZeroFunction<dim> zero(dim + 1);
    for (const auto id : no_slip)
      VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, constraints, velocity_mask);
    if (!prescribed.empty())
    {
      VelocityPressureFunction<dim> g(velocity_function.get(), nullptr, time);
      for (const auto id : prescribed)
      {
        if (homogeneous)
          VectorTools::interpolate_boundary_values(
            mapping, dof_handler, id, zero, constraints, velocity_mask);
        else
          VectorTools::interpolate_boundary_values(
            mapping, dof_handler, id, g, constraints, velocity_mask);
      }
    }
    if (!free_slip.empty())
      VectorTools::compute_no_normal_flux_constraints(
        dof_handler, 0, free_slip, constraints, mapping);
  }

  template <int dim>
  double BoundaryConditions<dim>::open_pressure(const Point<dim> &p,
                                                const double      time) const
  {
    pressure_function->set_time(time);
    return pressure_function->value(p);
  }

  template class BoundaryConditions<2>;
  template class BoundaryConditions<3>;
} // namespace slump::fem
