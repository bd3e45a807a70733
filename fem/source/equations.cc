#include <slump/common/errors.h>
#include <slump/fem/equations.h>

#include <cmath>

namespace slump::fem
{
  using namespace dealii;

  template <int dim>
  void Equations<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Equations");
    prm.declare_entry("Convection",
                      "true",
                      Patterns::Bool(),
                      "Keep the convective term rho u.grad u (false: Stokes "
                      "with inertia rho du/dt only).");
    prm.declare_entry("Gravity vector",
                      "",
                      Patterns::Anything(),
                      "Gravity g as dim comma-separated components; when "
                      "empty, g = |g| (sin(theta) e_x - cos(theta) e_vertical) "
                      "from the two entries below (the last coordinate is "
                      "vertical, the slope descends along +x).");
    prm.declare_entry("Gravity magnitude",
                      "1",
                      Patterns::Double(0.),
                      "|g| (1 in the paper's units).");
    prm.declare_entry("Inclination",
                      "0",
                      Patterns::Double(-90., 90.),
                      "Slope angle theta in degrees (0: gravity along "
                      "-e_vertical).");
    prm.declare_entry("Use body force",
                      "false",
                      Patterns::Bool(),
                      "Add the body force f(x, t) of the subsection 'Body "
                      "force' (force per unit volume).");
    prm.enter_subsection("Body force");
    Functions::ParsedFunction<dim>::declare_parameters(prm, dim);
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  void Equations<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Equations");
    convection = prm.get_bool("Convection");
    const auto g_entries
      = Utilities::split_string_list(prm.get("Gravity vector"));
    gravity = Tensor<1, dim>();
    if (!g_entries.empty())
    {
      if (g_entries.size() != dim)
        throw slump::BadInput("Equations/Gravity vector: needs "
                              + std::to_string(dim) + " components, got "
                              + std::to_string(g_entries.size()));
      for (unsigned int d = 0; d < dim; ++d)
        try
        {
          gravity[d] = Utilities::string_to_double(g_entries[d]);
        }
        catch (...)
        {
          throw slump::BadInput("Equations/Gravity vector: '" + g_entries[d]
                                + "' is not a number");
        }
    }
    else
    {
      const double g     = prm.get_double("Gravity magnitude");
      const double theta = prm.get_double("Inclination") * M_PI / 180.;
      gravity[0] += g * std::sin(theta);
      gravity[dim - 1] -= g * std::cos(theta);
    }
    body_force.reset();
    if (prm.get_bool("Use body force"))
    {
      prm.enter_subsection("Body force");
      body_force = std::make_unique<Functions::ParsedFunction<dim>>(dim);
      body_force->parse_parameters(prm);
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }

  template struct Equations<2>;
  template struct Equations<3>;
} // namespace slump::fem
