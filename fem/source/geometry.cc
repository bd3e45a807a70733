#include <deal.II/grid/grid_generator.h>

#include <slump/common/errors.h>
#include <slump/fem/geometry.h>

#include <sstream>

namespace slump::fem
{
  using namespace dealii;

  void GeometryParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    prm.declare_entry("Lower corner",
                      "0, 0",
                      Patterns::List(Patterns::Double(), 2, 3),
                      "Lower corner of the box domain, one coordinate per "
                      "dimension (the last one is vertical).");
    prm.declare_entry("Upper corner",
                      "1, 1",
                      Patterns::List(Patterns::Double(), 2, 3),
                      "Upper corner of the box domain.");
    prm.declare_entry("Repetitions",
                      "1, 1",
                      Patterns::List(Patterns::Integer(1), 2, 3),
                      "Number of coarse cells in each direction (choose them "
                      "so that coarse cells are nearly square).");
    prm.declare_entry("Global refinements",
                      "3",
                      Patterns::Integer(0, 12),
                      "Number of global refinements of the coarse mesh. "
                      "Boundary ids: 0/1 at the lower/upper x face, 2/3 at "
                      "y, 4/5 at z.");
    prm.leave_subsection();
  }

  void GeometryParameters::parse_parameters(ParameterHandler  &prm,
                                            const unsigned int dim)
  {
    prm.enter_subsection("Geometry");
    lower.clear();
    upper.clear();
    repetitions.clear();
    for (const auto &s : Utilities::split_string_list(prm.get("Lower corner")))
      lower.push_back(Utilities::string_to_double(s));
    for (const auto &s : Utilities::split_string_list(prm.get("Upper corner")))
      upper.push_back(Utilities::string_to_double(s));
    for (const auto &s : Utilities::split_string_list(prm.get("Repetitions")))
      repetitions.push_back(Utilities::string_to_int(s));
    global_refinements = prm.get_integer("Global refinements");
    prm.leave_subsection();

    auto need = [dim](const std::vector<double> &v, const char *entry)
    {
      if (v.size() != dim)
        throw slump::BadInput(std::string("Geometry/") + entry + ": needs "
                              + std::to_string(dim)
                              + " values for Dimension = " + std::to_string(dim)
                              + ", got " + std::to_string(v.size()));
    };
    need(lower, "Lower corner");
    need(upper, "Upper corner");
    if (repetitions.size() != dim)
      throw slump::BadInput("Geometry/Repetitions: needs " + std::to_string(dim)
                            + " values");
    for (unsigned int d = 0; d < dim; ++d)
      if (!(upper[d] > lower[d]))
        throw slump::BadInput("Geometry/Upper corner: coordinate "
                              + std::to_string(d)
                              + " must exceed the lower corner's");
  }

  template <int dim>
  void GeometryParameters::create_coarse_mesh(
    parallel::distributed::Triangulation<dim> &triangulation) const
  {
    Point<dim> p0, p1;
    for (unsigned int d = 0; d < dim; ++d)
      p0[d] = lower[d], p1[d] = upper[d];
    GridGenerator::subdivided_hyper_rectangle(
      triangulation, repetitions, p0, p1, /*colorize=*/true);
  }

  template void GeometryParameters::create_coarse_mesh(
    parallel::distributed::Triangulation<2> &) const;
  template void GeometryParameters::create_coarse_mesh(
    parallel::distributed::Triangulation<3> &) const;
} // namespace slump::fem
