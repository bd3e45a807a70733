#include <slump/common/checks.h>

#include <slump/dem/run_parameters.h>

namespace slump::dem
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;
  using Anything = dealii::Patterns::Anything;

  namespace
  {
    // Subsection Time: the time step and the end of the run.
    void declare_time_entries(dealii::ParameterHandler &prm,
                              const RunParameters      &d)
    {
      prm.enter_subsection("Time");
      prm.declare_entry("Time step",
                        "2e-4",
                        Double(),
                        "Time step h of the theta-method, s (2e-4 s for "
                        "millimetre disks, as in LMGC90's examples).");
      prm.declare_entry("Theta",
                        "0.5",
                        Double(),
                        "theta of the theta-method, in [0.5, 1]: q+ = q + h "
                        "((1 - theta) v + theta v+). 0.5 is exact for free "
                        "fall.");
      prm.declare_entry("Gravity",
                        "9.81",
                        Double(),
                        "Gravitational acceleration g, m/s^2, along -y.");
      prm.leave_subsection();
    }

    // Subsection Contact law: restitution, friction, cohesion and bonds.
    void declare_contact_law_entries(dealii::ParameterHandler &prm,
                                     const RunParameters      &d)
    {
      const auto &s = d.simulation;
      prm.enter_subsection("Contact law");
      prm.declare_entry("Normal law",
                        "restitution",
                        Selection("inelastic|restitution"),
                        "inelastic: a contact acts when the gap predicted at "
                        "mid-step closes by the end of the step (c_n = max(0, "
                        "g/(theta h))); restitution: Newton's law u_n+ >= -e "
                        "u_n^- for contacts with g <= 0 at mid-step.");
      prm.declare_entry("Restitution",
                        std::to_string(s.law.restitution),
                        Double(),
                        "Normal restitution coefficient e, in "
                        "[0, 1] (paper: 0.1).");
      prm.declare_entry("Friction",
                        std::to_string(s.law.friction),
                        Double(),
                        "Coulomb friction coefficient mu_c between disks, "
                        ">= 0 (paper: 0.5).");
      prm.declare_entry("Wall friction",
                        std::to_string(s.law.wall_friction),
                        Double(),
                        "Coulomb friction coefficient between disks and walls, "
                        ">= 0.");
      prm.declare_entry("Bond number",
                        "0",
                        Double(),
                        "Cohesion: F_adh = Bond m g, m given by Bond "
                        "normalisation; >= 0, 0: no cohesion.");
      prm.declare_entry(
        "Bond normalisation",
        "pair mass",
        Selection("pair mass|harmonic mean|mean grain mass"),
        "The mass m in F_adh = Bond m g. pair mass (default): m_ij = (2/m_i + "
        "2/m_j)^-1, the paper's Eq. 11 (m/4 for two equal grains, m_i/2 "
        "against a wall); harmonic mean: (1/2 (1/m_i + 1/m_j))^-1, four times "
        "Eq. 11 (m for equal grains, 2 m_i against a wall); mean grain mass: "
        "m_p = rho pi d^2/4 with d the mean diameter, the same for every pair "
        "(Eq. 14, the normalisation of the bridge Eqs. 15-22). summary.json "
        "gives the mean F_adh / (m_p g) the run used (adhesion_over_weight).");
      prm.declare_entry(
        "Bond model",
        "range",
        Selection("range|force threshold"),
        "range: a pair is cohesive while its gap is within the Cohesion "
        "range (pulled shut with at most F_adh), and with Cohesion only for "
        "existing contacts a pair that opens beyond it loses its cohesion for "
        "good; force threshold: a bond forms on a pair whose gap is within "
        "the Cohesion range, holds the contact shut with a tension of at most "
        "F_adh whatever the gap, and breaks for good when the tension would "
        "exceed F_adh (the paper's 'maximum value attainable by a force in "
        "extension before the contact is disrupted').");
      prm.declare_entry(
        "Friction threshold",
        "shifted cone",
        Selection("paper|shifted cone"),
        "shifted cone (default): |r_t| <= mu (r_n + F_adh h), "
        "friction from the normal force without its cohesive "
        "contribution (LMGC90; reproduces the paper's "
        "boundary, doc/dem.md); paper: |r_t| <= mu max(r_n, "
        "0), the paper's text read literally, no friction in tension.");
      prm.declare_entry("Cohesion start time",
                        "0",
                        Double(),
                        "Simulated time from which cohesion acts, s.");
      prm.declare_entry("Cohesion only for existing contacts",
                        "false",
                        Bool(),
                        "true: only the contacts present when cohesion is "
                        "switched on are cohesive, and a broken one never "
                        "becomes cohesive again.");
      prm.declare_entry("Cohesion range",
                        "1e-6",
                        Double(),
                        "Largest gap at which cohesion acts (Bond model "
                        "range) or a bond forms (force threshold), m (>= 0).");
      prm.leave_subsection();
    }

    // Subsection Solver: NSGS tolerance, sweeps, kernel, threads.
    void declare_solver_entries(dealii::ParameterHandler &prm,
                                const RunParameters      &d)
    {
      const auto &s = d.simulation;
      prm.enter_subsection("Solver");
      prm.declare_entry("Tolerance",
                        "1.666e-4",
                        Double(),
                        "Tolerance of LMGC90's Quad criterion (QuadDV, QuadDVR "
                        "and MeanDVoR all below it).");
      prm.declare_entry("Maximum sweeps",
                        std::to_string(s.solver.max_sweeps),
                        Integer(1),
                        "Maximum NSGS sweeps per step.");
      prm.declare_entry("First check",
                        std::to_string(s.solver.first_check),
                        Integer(1),
                        "Sweep of a step's first convergence check (a settled "
                        "packing converges at the second sweep).");
      prm.declare_entry("Check interval",
                        std::to_string(s.solver.check_interval),
                        Integer(1),
                        "Sweeps between two convergence checks after the "
                        "first. A check sweep costs about 1.2 plain sweeps, "
                        "and a step that has not converged at its first "
                        "check (dense flow) needs hundreds; a step stops at "
                        "the first check that passes, so it converges at "
                        "least as far as with checks at every sweep.");
      prm.declare_entry("Relaxation",
                        "1",
                        Double(),
                        "Relaxation of the impulse updates, in (0, 2].");
      prm.declare_entry("Threads",
                        std::to_string(s.solver.threads),
                        Integer(1, 2),
                        "1 or 2; with 2, two threads share the tasks of each "
                        "sweep (see Strips) in the steps that have not "
                        "converged at their first check (same result bit for "
                        "bit).");
      prm.declare_entry("Kernel",
                        "auto",
                        Selection("auto|avx512|avx2|scalar"),
                        "NSGS kernel: auto (the fastest this build and "
                        "processor have: AVX-512, then AVX2, then scalar) or "
                        "one of them (refused if not available here). The "
                        "kernels give the same result bit for bit; the one "
                        "used is printed in the log and written to "
                        "summary.json.");
      prm.declare_entry("Partition",
                        "spatial",
                        Selection("spatial|metis"),
                        "The split of the disks into the strips of the sweep "
                        "(see Strips): spatial, across the longer side of the "
                        "packing at the quantiles of the close contacts, or "
                        "metis, METIS's partition of the contact graph (the "
                        "smallest cut, at about 1 ms per rough-list rebuild, "
                        "but its parts come in no spatial order, so that "
                        "more contacts fall to the remainder swept on one "
                        "thread). The split sets the order of the sweep, so "
                        "the two give different realisations.");
      prm.declare_entry("Strips",
                        std::to_string(s.solver.strips),
                        Integer(2, 64),
                        "The number of strips of equal work the disks are "
                        "split into for the sweep. A sweep visits the "
                        "interiors of the strips, then the interfaces between "
                        "strips k and k + 1 for even k, then those for odd "
                        "k; the tasks of each of these phases share no disk, "
                        "and two threads claim them as they go, so the "
                        "faster takes more. More strips balance the threads "
                        "better and cost more synchronisation. The strips set "
                        "the order of the sweep (not the thread count): "
                        "different numbers give different realisations.");
      prm.declare_entry("Seed",
                        "1",
                        Integer(0),
                        "Seed of the random generator (disk placement, colour "
                        "orders): the same seed gives the same run.");
      prm.leave_subsection();
    }

    // Subsection Detection: the contact detection.
    void declare_detection_entries(dealii::ParameterHandler &prm,
                                   const RunParameters      &d)
    {
      const auto &s = d.simulation;
      prm.enter_subsection("Detection");
      prm.declare_entry("Alert distance",
                        std::to_string(s.alert_distance),
                        Double(),
                        "Gap below which a pair enters the step's problem, as "
                        "a fraction of the largest radius.");
      prm.declare_entry("Rough distance",
                        std::to_string(s.rough_distance),
                        Double(),
                        "Gap below which a pair enters the rough list, as a "
                        "fraction of the largest radius (>= alert distance).");
      prm.declare_entry("Rough list interval",
                        std::to_string(s.rough_interval),
                        Integer(1),
                        "Steps between rebuilds of the rough list (it is "
                        "rebuilt earlier when disks moved far enough).");
      prm.leave_subsection();
    }

    // Subsection Rain box: the disks, the walls and the floor.
    void declare_rain_box_entries(dealii::ParameterHandler &prm,
                                  const RunParameters      &d)
    {
      prm.enter_subsection("Rain box");
      const auto &r = d.rain_box;
      prm.declare_entry("Number of disks",
                        std::to_string(r.n_disks),
                        Integer(1),
                        "Number of disks rained into the box.");
      prm.declare_entry("Minimum diameter",
                        "0.004",
                        Double(),
                        "Smallest disk diameter, m (diameters are uniform in "
                        "[minimum, maximum]).");
      prm.declare_entry("Maximum diameter",
                        "0.006",
                        Double(),
                        "Largest disk diameter, m.");
      prm.declare_entry("Width",
                        std::to_string(r.width),
                        Double(),
                        "Inner width of the box, m.");
      prm.declare_entry("Density",
                        std::to_string(r.density),
                        Double(),
                        "Grain density, kg/m^3 (mass rho pi R^2 per metre of "
                        "thickness).");
      prm.declare_entry("Drop height",
                        "0",
                        Double(),
                        "Height of the lowest disks at the start, m (0: one "
                        "maximum diameter).");
      prm.declare_entry("Initial speed",
                        std::to_string(r.initial_speed),
                        Double(),
                        "Speed of the random initial velocities, m/s.");
      prm.declare_entry(
        "Floor",
        "flat",
        Selection("flat|glued grains"),
        "flat: the floor y = 0 is a half-plane with the Wall friction; glued "
        "grains: a rough floor, a row of fixed disks (diameters from the same "
        "distribution, side by side, their tops at y = 0) under the box and, "
        "for a column, twice H0 beyond each side wall, above a flat floor one "
        "maximum diameter lower that catches the grains that roll past its "
        "ends.");
      prm.declare_entry("Floor bonds",
                        "true",
                        Bool(),
                        "Whether grains bond (cohesion) to the floor: the flat "
                        "floor and the glued grains.");
      prm.leave_subsection();
    }

    // Subsection Output: the outputs.
    void declare_output_entries(dealii::ParameterHandler &prm,
                                const RunParameters      &d)
    {
      prm.enter_subsection("Output");
      const auto &o = d.output;
      prm.declare_entry("Directory",
                        o.directory,
                        Anything(),
                        "Output directory (created if absent).");
      prm.declare_entry("VTU interval",
                        std::to_string(o.vtu_interval),
                        Double(),
                        "Simulated time between VTU outputs of the particles "
                        "and the contact network, s (0: none).");
      prm.declare_entry("CSV interval",
                        "1",
                        Integer(1),
                        "Steps between two rows of steps.csv.");
      prm.declare_entry("Progress interval",
                        "5",
                        Double(),
                        "Wall-clock seconds between progress lines.");
      prm.declare_entry("Rest kinetic energy",
                        "1e-7",
                        Double(),
                        "Kinetic energy per grain (J/m) below which the final "
                        "state counts as at rest (summary 'stable').");
      prm.leave_subsection();
    }

    // Subsection Checkpoint: the checkpoints.
    void declare_checkpoint_entries(dealii::ParameterHandler &prm,
                                    const RunParameters      &d)
    {
      prm.enter_subsection("Checkpoint");
      prm.declare_entry("Restart file",
                        "",
                        Anything(),
                        "Checkpoint to restart from (empty: a fresh run).");
      prm.declare_entry("File name",
                        "checkpoint.bin",
                        Anything(),
                        "Checkpoint written in the output directory at the "
                        "interval, at the end and on SIGINT/SIGTERM.");
      prm.declare_entry("Interval",
                        "0",
                        Double(),
                        "Simulated time between checkpoints, s (0: only at "
                        "the end).");
      prm.leave_subsection();
    }
  } // namespace

  void RunParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    const RunParameters d;
    prm.declare_entry("Case",
                      d.case_name,
                      Selection("rain box|column"),
                      "The experiment: 'rain box' rains disks into a box of "
                      "three walls and lets them settle; 'column' prepares a "
                      "column of the size given in subsection Column by rain "
                      "(Rain box: diameters, density and initial speed; its "
                      "width and number of disks follow from the column), "
                      "switches cohesion on, removes the side walls and "
                      "measures the slump.");
    prm.declare_entry("End time",
                      std::to_string(d.end_time),
                      Double(),
                      "Simulated time at which the run stops, s.");

    declare_time_entries(prm, d);
    declare_contact_law_entries(prm, d);
    declare_solver_entries(prm, d);
    declare_detection_entries(prm, d);
    declare_rain_box_entries(prm, d);
    declare_output_entries(prm, d);
    declare_checkpoint_entries(prm, d);
  }

  void RunParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    case_name = prm.get("Case");
    end_time  = prm.get_double("End time");
    require_non_negative("End time", end_time);
    auto &s = simulation;

    prm.enter_subsection("Time");
    s.time_step = prm.get_double("Time step");
    s.theta     = prm.get_double("Theta");
    s.gravity   = prm.get_double("Gravity");
    prm.leave_subsection();

    prm.enter_subsection("Contact law");
    s.law.normal_law          = prm.get("Normal law") == "inelastic"
                                  ? NormalLaw::inelastic
                                  : NormalLaw::restitution;
    s.law.restitution         = prm.get_double("Restitution");
    s.law.friction            = prm.get_double("Friction");
    s.law.wall_friction       = prm.get_double("Wall friction");
    s.law.bond                = prm.get_double("Bond number");
    s.law.friction_threshold  = prm.get("Friction threshold") == "paper"
                                  ? FrictionThreshold::paper
                                  : FrictionThreshold::shifted_cone;
    s.law.cohesion_start_time = prm.get_double("Cohesion start time");
    s.law.cohesion_existing_only
      = prm.get_bool("Cohesion only for existing contacts");
    s.law.cohesion_range = prm.get_double("Cohesion range");
    s.law.bond_model     = bond_model_from_name(prm.get("Bond model"));
    s.law.bond_normalisation
      = bond_normalisation_from_name(prm.get("Bond normalisation"));
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    s.solver.tolerance      = prm.get_double("Tolerance");
    s.solver.max_sweeps     = prm.get_integer("Maximum sweeps");
    s.solver.first_check    = prm.get_integer("First check");
    s.solver.check_interval = prm.get_integer("Check interval");
    s.solver.relaxation     = prm.get_double("Relaxation");
    s.solver.threads        = prm.get_integer("Threads");
    s.solver.strips         = prm.get_integer("Strips");
    s.solver.kernel         = kernel_from_name(prm.get("Kernel"));
    s.solver.partition
      = prm.get("Partition") == "metis" ? Partition::metis : Partition::spatial;
    s.seed = prm.get_integer("Seed");
    prm.leave_subsection();

    prm.enter_subsection("Detection");
    s.alert_distance = prm.get_double("Alert distance");
    s.rough_distance = prm.get_double("Rough distance");
    s.rough_interval = prm.get_integer("Rough list interval");
    prm.leave_subsection();

    prm.enter_subsection("Rain box");
    rain_box.n_disks       = prm.get_integer("Number of disks");
    rain_box.min_diameter  = prm.get_double("Minimum diameter");
    rain_box.max_diameter  = prm.get_double("Maximum diameter");
    rain_box.width         = prm.get_double("Width");
    rain_box.density       = prm.get_double("Density");
    rain_box.drop_height   = prm.get_double("Drop height");
    rain_box.initial_speed = prm.get_double("Initial speed");
    rain_box.rough_floor   = prm.get("Floor") == "glued grains";
    rain_box.floor_bonds   = prm.get_bool("Floor bonds");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    output.directory         = prm.get("Directory");
    output.vtu_interval      = prm.get_double("VTU interval");
    output.csv_interval      = prm.get_integer("CSV interval");
    output.progress_interval = prm.get_double("Progress interval");
    output.rest_energy       = prm.get_double("Rest kinetic energy");
    prm.leave_subsection();
    require_non_negative("Output/VTU interval", output.vtu_interval);
    require_non_negative("Output/Rest kinetic energy", output.rest_energy);

    prm.enter_subsection("Checkpoint");
    checkpoint.restart_file = prm.get("Restart file");
    checkpoint.file_name    = prm.get("File name");
    checkpoint.interval     = prm.get_double("Interval");
    prm.leave_subsection();
    require_non_negative("Checkpoint/Interval", checkpoint.interval);

    s.check();
    rain_box.check();
  }
} // namespace slump::dem
