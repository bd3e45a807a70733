#include <slump/common/errors.h>
#include <slump/fem/time_stepping.h>

namespace slump::fem
{
  using namespace dealii;

  void TimeSteppingParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time stepping");
    prm.declare_entry("Mode",
                      "steady",
                      Patterns::Selection("steady|transient"),
                      "steady: one nonlinear solve of the steady equations "
                      "(no du/dt); transient: BDF time stepping to the end "
                      "time (or to a steady state, see 'Steady-state "
                      "tolerance').");
    prm.declare_entry("Scheme",
                      "BDF2",
                      Patterns::Selection("BDF1|BDF2"),
                      "BDF2 (variable step, BDF1 first step) or BDF1.");
    prm.declare_entry("End time",
                      "1",
                      Patterns::Double(0.),
                      "Final time of a transient run.");
    prm.declare_entry("Maximum time step",
                      "0.025",
                      Patterns::Double(0.),
                      "Cap of the time step (the reference code: 0.025).");
    prm.declare_entry("Initial time step",
                      "0.001",
                      Patterns::Double(0.),
                      "First time step (the CFL step is undefined at rest).");
    prm.declare_entry("CFL number",
                      "0.8",
                      Patterns::Double(0.),
                      "dt <= CFL min_K h_K / (2 |u|_K) (2: the Q2 node "
                      "spacing is h/2); the reference code uses 0.8.");
    prm.declare_entry("Maximum step growth",
                      "2",
                      Patterns::Double(1., 2.4),
                      "Largest ratio dt_n / dt_(n-1) (BDF2 is zero-stable "
                      "below 1 + sqrt(2)).");
    prm.declare_entry("Steady-state tolerance",
                      "0",
                      Patterns::Double(0.),
                      "Stop a transient run when |u^(n+1) - u^n|_inf / "
                      "(dt max(|u|_inf, 1e-12)) falls below this (0: run to "
                      "the end time).");
    prm.declare_entry("Maximum number of steps",
                      "100000",
                      Patterns::Integer(1),
                      "Hard limit on the steps.");
    prm.leave_subsection();
  }

  void TimeSteppingParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time stepping");
    mode     = prm.get("Mode") == "steady" ? Mode::steady : Mode::transient;
    order    = prm.get("Scheme") == "BDF1" ? 1 : 2;
    end_time = prm.get_double("End time");
    maximum_time_step = prm.get_double("Maximum time step");
    initial_time_step = prm.get_double("Initial time step");
    cfl               = prm.get_double("CFL number");
    maximum_growth    = prm.get_double("Maximum step growth");
    steady_tolerance  = prm.get_double("Steady-state tolerance");
    maximum_steps     = prm.get_integer("Maximum number of steps");
    prm.leave_subsection();
    if (mode == Mode::transient)
    {
      if (!(maximum_time_step > 0.))
        throw slump::BadInput("Time stepping/Maximum time step: must be > 0");
      if (!(initial_time_step > 0.))
        throw slump::BadInput("Time stepping/Initial time step: must be > 0");
      if (!(cfl > 0.))
        throw slump::BadInput("Time stepping/CFL number: must be > 0");
    }
  }
} // namespace slump::fem
