#include <slump/common/checks.h>
#include <slump/common/column_stability.h>
#include <slump/common/discrete_bridge.h>
#include <slump/common/log_spiral_mechanism.h>
#include <slump/common/rupture_angles.h>
#include <slump/common/summary_json.h>
#include <slump/common/theory_report.h>
#include <slump/common/threshold_lines.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <utility>

namespace slump
{
  namespace
  {
    constexpr double degrees = 180. / 3.14159265358979323846;

    // The eight threshold lines under the names the table, the JSON and the
    // map give them (a suffix to H_c): the plane law (Eq. 3's reading) by
    // default, "_invariant" for the 2-D invariant law, "_spiral" for the
    // log spiral instead of the planar wedge, "_reduced" for Davis's
    // reduced strength.
    std::array<std::pair<const char *, double>, 8>
    named_lines(const ThresholdLines &l)
    {
      return {{{"", l.plane_law.wedge},
               {"_invariant", l.invariant_law.wedge},
               {"_spiral", l.plane_law.spiral},
               {"_spiral_invariant", l.invariant_law.spiral},
               {"_reduced", l.plane_law_reduced.wedge},
               {"_reduced_invariant", l.invariant_law_reduced.wedge},
               {"_reduced_spiral", l.plane_law_reduced.spiral},
               {"_reduced_spiral_invariant", l.invariant_law_reduced.spiral}}};
    }

    // Davis's reduction needs psi <= phi for both readings: psi <=
    // atan(mu_s). A table row below that gets no reduced lines.
    bool reducible(double mu_s, double psi)
    {
      return psi <= std::atan(mu_s);
    }

    ThresholdLines lines_or_nan(double  l_c,
                                double  mu_s,
                                double  width,
                                FarSide side,
                                double  psi)
    {
      if (reducible(mu_s, psi))
        return threshold_lines(l_c, mu_s, width, side, psi);
      auto l              = threshold_lines(l_c, mu_s, width, side, 0.);
      l.plane_law_reduced = l.invariant_law_reduced = ThresholdPair();
      return l;
    }

    const char *far_side_name(FarSide side)
    {
      return side == FarSide::free_face ? "free face" : "symmetry plane";
    }
  } // namespace

  void TheoryReport::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    prm.enter_subsection("Material");
    prm.declare_entry("Static friction",
                      "0.38",
                      Double(0.),
                      "Macroscopic static friction mu_s (the paper's "
                      "continuum runs: 0.38).");
    prm.declare_entry("Cohesive length",
                      "0.1",
                      Double(0.),
                      "l_c = tau_c / (rho g) (Eq. 4), in the length unit of "
                      "the column.");
    prm.declare_entry("Dilatancy angle",
                      "0",
                      Double(0., 90.),
                      "Dilatancy angle psi (degrees) for Davis's reduced "
                      "strength and the Roscoe and Arthur rupture angles; 0 "
                      "for an incompressible material (the continuum of "
                      "slump and of the paper). At most atan(mu_s).");
    prm.leave_subsection();
    prm.enter_subsection("Column");
    prm.declare_entry("Height", "1", Double(0.), "Column height H0.");
    prm.declare_entry("Free width",
                      "2",
                      Double(0.),
                      "Horizontal extent available to the failure wedge "
                      "from the free face (the column's full width when both "
                      "faces are free).");
    prm.declare_entry("Far side",
                      "free face",
                      dealii::Patterns::Selection("free face|symmetry plane"),
                      "What bounds the column at the free width: a second "
                      "free face (mechanisms may leave through it), or the "
                      "symmetry plane of a symmetric column (the paper's "
                      "continuum runs solve the half column of half width "
                      "R0; mechanisms must leave through the top within "
                      "it).");
    prm.leave_subsection();
    prm.enter_subsection("Discrete bridge");
    prm.declare_entry("Discrete slope",
                      "0.45",
                      Double(0.),
                      "Measured slope k of the discrete boundary H_c/d = k "
                      "Bond (paper: 0.45).");
    prm.declare_entry("Bond number",
                      "125",
                      Double(0.),
                      "Bond = F_adh / (m g) for the Rumpf-Richefeu figures.");
    prm.declare_entry("Solid fraction",
                      "0.82",
                      Double(0., 1.),
                      "phi of the packing (paper: 0.82 at Bond 125).");
    prm.declare_entry("Cohesive coordination",
                      "1.3",
                      Double(0.),
                      "Z_c, mean number of tensile contacts per grain (paper: "
                      "1.3 at Bond 125).");
    prm.declare_entry("Friction",
                      "0.3",
                      Double(0.),
                      "Macroscopic friction mu_s assumed for the discrete "
                      "packing (paper: 0.3 for contact friction 0.5).");
    prm.leave_subsection();
    prm.enter_subsection("Table");
    prm.declare_entry("Minimum friction", "0", Double(0.), "First mu_s row.");
    prm.declare_entry("Maximum friction", "0.6", Double(0.), "Last mu_s row.");
    prm.declare_entry("Rows", "7", Integer(1, 10000), "Number of rows.");
    prm.leave_subsection();
    prm.enter_subsection("Map");
    prm.declare_entry("Maximum cohesive length",
                      "0.5",
                      Double(0.),
                      "Last l_c row of the stability-map lines (--map), "
                      "from l_c = 0, in the length unit of the column.");
    prm.declare_entry("Rows", "26", Integer(2, 10000), "Number of rows.");
    prm.leave_subsection();
  }

  void TheoryReport::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    static_friction = prm.get_double("Static friction");
    cohesive_length = prm.get_double("Cohesive length");
    dilatancy_angle = prm.get_double("Dilatancy angle") / degrees;
    prm.leave_subsection();
    prm.enter_subsection("Column");
    height     = prm.get_double("Height");
    free_width = prm.get_double("Free width");
    far_side   = prm.get("Far side") == "free face" ? FarSide::free_face
                                                    : FarSide::symmetry_plane;
    prm.leave_subsection();
    prm.enter_subsection("Discrete bridge");
    discrete_slope        = prm.get_double("Discrete slope");
    bond                  = prm.get_double("Bond number");
    solid_fraction        = prm.get_double("Solid fraction");
    cohesive_coordination = prm.get_double("Cohesive coordination");
    bridge_friction       = prm.get_double("Friction");
    prm.leave_subsection();
    prm.enter_subsection("Table");
    table_friction_min = prm.get_double("Minimum friction");
    table_friction_max = prm.get_double("Maximum friction");
    table_rows         = prm.get_integer("Rows");
    prm.leave_subsection();
    prm.enter_subsection("Map");
    map_max_cohesive_length = prm.get_double("Maximum cohesive length");
    map_rows                = prm.get_integer("Rows");
    prm.leave_subsection();
    require(reducible(static_friction, dilatancy_angle),
            "Material/Dilatancy angle",
            dilatancy_angle * degrees,
            "must not exceed atan(mu_s) = "
              + std::to_string(std::atan(static_friction) * degrees)
              + " deg (Davis's reduction needs psi <= phi)");
    require_positive("Column/Height", height);
    require_positive("Column/Free width", free_width);
    require_positive("Discrete bridge/Discrete slope", discrete_slope);
    require(table_friction_max >= table_friction_min,
            "Table/Maximum friction",
            table_friction_max,
            "must be >= Table/Minimum friction");
  }

  void TheoryReport::write(std::ostream &out) const
  {
    const double mu = static_friction, lc = cohesive_length;
    const auto   plane = MohrCoulombMaterial::from_plane_law(lc, mu);
    out << std::setprecision(5);
    out << "slump stability theory\n"
        << "======================\n\n"
        << "Material: mu_s = " << mu << ", l_c = tau_c/(rho g) = " << lc
        << "\n\n"
        << "Mohr-Coulomb wedge, the paper's plane law (tan phi = mu_s):\n"
        << "  H_c = 4 l_c / (sqrt(mu_s^2+1) - mu_s) = "
        << critical_height(lc, mu) << "  (H_c/l_c = " << critical_height(1., mu)
        << ")   [Eq. 3]\n"
        << "  rupture angle alpha = atan(mu_s)/2 + pi/4 = "
        << rupture_angle(mu) * degrees << " deg   [Eq. 5]\n"
        << "  wedge width at the threshold H_c / tan(alpha) = "
        << critical_height(lc, mu) / std::tan(rupture_angle(mu)) << "\n";
    if (mu < 1.)
    {
      const auto inv = MohrCoulombMaterial::from_invariant_law(lc, mu);
      out << "Same wedge with the 2-D invariant law (sin phi = mu_s, "
             "c = tau_c / cos phi):\n"
          << "  H_c = 4 l_c / (1 - mu_s) = " << inv.critical_height()
          << "  (H_c/l_c = " << 4. / (1. - mu)
          << "), alpha = " << inv.rupture_angle() * degrees << " deg\n";
    }
    out << "\nWedge height H_0(alpha) of the plane law:\n";
    for (double a_deg : {40., 45., 50., 55., 60., 65., 70., 80.})
      if (a_deg / degrees > plane.friction_angle)
        out << "  alpha = " << std::setw(4) << a_deg
            << " deg: H_0 = " << plane.wedge_height(a_deg / degrees) << "\n";

    const auto verdict = analyse_column(plane, height, free_width);
    out << "\nColumn H0 = " << height << ", free width " << free_width << ": "
        << (verdict.stable ? "STABLE" : "FAILS") << " (" << verdict.mechanism
        << ")\n";
    if (lc > 0.)
    {
      const double full = full_wedge_width(plane);
      out << "  Eq. 3 holds for free widths >= " << full
          << " (the critical wedge itself is "
          << plane.critical_height() / std::tan(plane.rupture_angle())
          << " wide)\n";
      if (free_width < full)
        out << "  this column is narrower: flatter planes leave through the "
               "opposite face and carry its whole width, so Eq. 3 does not "
               "apply; the truncated-plane threshold for this width is H_c "
               "= "
            << critical_height_of_finite_column(plane, free_width) << "\n";
    }

    write_threshold_lines(out);
    write_rupture_angles(out);

    const double k = discrete_slope, mub = bridge_friction;
    const double n = cohesion_length_scale_from_slope(k, mub);
    out << "\nDiscrete-continuum bridge (mu_s = " << mub << "):\n"
        << "  discrete slope k = " << k << " -> L = n d with n = " << n
        << "   [Eq. 17]\n"
        << "  l_c/d = pi/(4n) Bond = " << cohesive_length_per_bond(n)
        << " Bond   [Eq. 21]\n"
        << "  with n = 9: l_c/d = " << cohesive_length_per_bond(9.)
        << " Bond (paper: 0.087 +- 0.005)\n"
        << "Rumpf-Richefeu (phi = " << solid_fraction
        << ", Z_c = " << cohesive_coordination << "):\n"
        << "  sigma_c/(rho g d) = phi Z_c Bond/4 = "
        << rumpf_tensile_strength_over_diameter(solid_fraction,
                                                cohesive_coordination,
                                                bond)
        << " at Bond " << bond << "   [Eq. 18]\n"
        << "  l_c/d = mu_s phi Z_c Bond/4 = "
        << rumpf_cohesive_length_over_diameter(mub,
                                               solid_fraction,
                                               cohesive_coordination,
                                               1.)
        << " Bond   [Eq. 22]\n"
        << "  H_c/d = "
        << rumpf_critical_height_over_diameter(mub,
                                               solid_fraction,
                                               cohesive_coordination,
                                               1.)
        << " Bond   [Eq. 20]\n";
  }

  void TheoryReport::write_threshold_lines(std::ostream &out) const
  {
    const double mu = static_friction, psi = dilatancy_angle;
    const double inf = std::numeric_limits<double>::infinity();
    const auto   cut = threshold_lines(1., mu, inf, far_side, psi);
    auto         row = [&](const char *name, const ThresholdPair &p)
    {
      out << "  " << std::left << std::setw(34) << name << std::right
          << std::setw(9) << p.wedge << std::setw(12) << p.spiral << "\n";
    };
    out << "\nLines that bracket the continuum threshold, H_c/l_c of the "
           "vertical cut:\n"
        << "  " << std::setw(34) << "" << std::setw(9) << "wedge"
        << std::setw(12) << "log spiral"
        << "\n";
    row("plane law (tan phi = mu_s)", cut.plane_law);
    if (mu < 1.)
      row("invariant law (sin phi = mu_s)", cut.invariant_law);
    const std::string davis
      = "Davis, psi = " + std::to_string(int(std::lround(psi * degrees)))
        + " deg, ";
    row((davis + "plane law").c_str(), cut.plane_law_reduced);
    if (mu < 1.)
      row((davis + "invariant law").c_str(), cut.invariant_law_reduced);
    out << "  (wedge: Eq. 3's limit analysis; log spiral: the rotational "
           "upper bound, Chen 1975;\n   Davis 1968: the same for the "
           "strength a material dilating at psi has on its\n   velocity "
           "characteristics; at psi = 0 the invariant law becomes the plane "
           "law)\n";
    if (cohesive_length > 0.)
    {
      const auto col
        = threshold_lines(cohesive_length, mu, free_width, far_side, psi);
      out << "Column of width " << free_width << " (" << far_side_name(far_side)
          << " behind), l_c = " << cohesive_length
          << ": H_c = " << col.plane_law.wedge << " (wedge), "
          << col.plane_law.spiral << " (spiral)";
      if (mu < 1.)
        out << "; invariant law " << col.invariant_law.wedge << ", "
            << col.invariant_law.spiral;
      out << "\n";
    }
  }

  void TheoryReport::write_rupture_angles(std::ostream &out) const
  {
    const double mu = static_friction, psi = dilatancy_angle;
    out << "\nRupture angles (deg, plane law"
        << (mu < 1. ? " / invariant law" : "")
        << "):\n  Coulomb pi/4 + phi/2 = "
        << coulomb_rupture_angle(std::atan(mu)) * degrees;
    if (mu < 1.)
      out << " / " << coulomb_rupture_angle(std::asin(mu)) * degrees;
    out << "   [Eq. 5]\n  Roscoe pi/4 + psi/2 = "
        << roscoe_rupture_angle(psi) * degrees
        << " (the velocity characteristics)\n  Arthur pi/4 + (phi + psi)/4 = "
        << arthur_rupture_angle(std::atan(mu), psi) * degrees;
    if (mu < 1.)
      out << " / " << arthur_rupture_angle(std::asin(mu), psi) * degrees;
    out << "\n  chord of the critical log spiral = "
        << log_spiral_vertical_cut(MohrCoulombMaterial::from_plane_law(1., mu))
               .chord_angle()
             * degrees;
    if (mu < 1.)
      out << " / "
          << log_spiral_vertical_cut(
               MohrCoulombMaterial::from_invariant_law(1., mu))
                 .chord_angle()
               * degrees;
    out << "\n";
  }

  void TheoryReport::write_map(std::ostream &out) const
  {
    out << "l_c";
    const auto names = named_lines(ThresholdLines());
    for (const auto &[suffix, value] : names)
      out << ",H_c" << suffix;
    out << "\n" << std::setprecision(6);
    for (int i = 0; i < map_rows; ++i)
    {
      const double l = map_max_cohesive_length * i / (map_rows - 1);
      out << l;
      for (const auto &[suffix, value] : named_lines(lines_or_nan(
             l, static_friction, free_width, far_side, dilatancy_angle)))
        out << ',' << value;
      out << '\n';
    }
  }

  void TheoryReport::write_table(std::ostream &out) const
  {
    out << "mu_s,Hc_over_lc,alpha_deg,Hc_over_lc_invariant,"
           "n_from_slope,lc_over_d_per_bond,rumpf_Hc_over_d_per_bond";
    const auto names = named_lines(ThresholdLines());
    for (std::size_t k = 2; k < names.size(); ++k)
      out << ",Hc_over_lc" << names[k].first;
    out << ",alpha_invariant_deg,alpha_roscoe_deg,alpha_arthur_deg,"
           "alpha_arthur_invariant_deg,alpha_spiral_chord_deg,"
           "alpha_spiral_chord_invariant_deg\n";
    out << std::setprecision(6);
    for (int i = 0; i < table_rows; ++i)
    {
      const double mu = table_rows == 1
                          ? table_friction_min
                          : table_friction_min
                              + (table_friction_max - table_friction_min) * i
                                  / (table_rows - 1);
      const double n  = cohesion_length_scale_from_slope(discrete_slope, mu);
      out << mu << ',' << critical_height(1., mu) << ','
          << rupture_angle(mu) * degrees << ','
          << (mu < 1. ? 4. / (1. - mu) : NAN) << ',' << n << ','
          << cohesive_length_per_bond(n) << ','
          << rumpf_critical_height_over_diameter(mu,
                                                 solid_fraction,
                                                 cohesive_coordination,
                                                 1.);
      write_table_lines(out, mu);
      out << '\n';
    }
  }

  void TheoryReport::write_table_lines(std::ostream &out, double mu) const
  {
    const double inf = std::numeric_limits<double>::infinity();
    const double psi = dilatancy_angle;
    const auto   lines
      = named_lines(lines_or_nan(1., mu, inf, far_side, dilatancy_angle));
    for (std::size_t k = 2; k < lines.size(); ++k)
      out << ',' << lines[k].second;
    const bool   inv       = mu < 1.;
    const double phi_plane = std::atan(mu);
    const double phi_inv   = inv ? std::asin(mu) : NAN;
    const double chord
      = log_spiral_vertical_cut(MohrCoulombMaterial::from_plane_law(1., mu))
          .chord_angle();
    const double chord_inv
      = inv ? log_spiral_vertical_cut(
                MohrCoulombMaterial::from_invariant_law(1., mu))
                .chord_angle()
            : NAN;
    out << ',' << (inv ? coulomb_rupture_angle(phi_inv) * degrees : NAN) << ','
        << roscoe_rupture_angle(psi) * degrees << ','
        << (reducible(mu, psi) ? arthur_rupture_angle(phi_plane, psi) * degrees
                               : NAN)
        << ','
        << (inv && reducible(mu, psi)
              ? arthur_rupture_angle(phi_inv, psi) * degrees
              : NAN)
        << ',' << chord * degrees << ',' << chord_inv * degrees;
  }

  void TheoryReport::write_json_lines(Summary &j) const
  {
    const double mu = static_friction, lc = cohesive_length;
    const double psi = dilatancy_angle;
    const double inf = std::numeric_limits<double>::infinity();
    j.set("dilatancy_angle_deg", psi * degrees);
    for (const auto &[suffix, value] :
         named_lines(threshold_lines(1., mu, inf, far_side, psi)))
      if (*suffix)
        j.set(std::string("critical_height_over_lc") + suffix, value);
    j.set("column_far_side", far_side_name(far_side));
    if (lc > 0.)
      for (const auto &[suffix, value] :
           named_lines(threshold_lines(lc, mu, free_width, far_side, psi)))
        if (*suffix)
          j.set(std::string("column_threshold") + suffix, value);
    const auto plane
      = log_spiral_vertical_cut(MohrCoulombMaterial::from_plane_law(1., mu));
    j.set("spiral_chord_angle_deg", plane.chord_angle() * degrees);
    j.set("spiral_reach_over_lc", plane.reach);
    j.set("arthur_angle_deg",
          arthur_rupture_angle(std::atan(mu), psi) * degrees);
    j.set("roscoe_angle_deg", roscoe_rupture_angle(psi) * degrees);
    if (mu < 1.)
    {
      const auto inv = log_spiral_vertical_cut(
        MohrCoulombMaterial::from_invariant_law(1., mu));
      j.set("spiral_chord_angle_invariant_deg", inv.chord_angle() * degrees);
      j.set("spiral_reach_over_lc_invariant", inv.reach);
      j.set("rupture_angle_invariant_deg",
            coulomb_rupture_angle(std::asin(mu)) * degrees);
      j.set("arthur_angle_invariant_deg",
            arthur_rupture_angle(std::asin(mu), psi) * degrees);
    }
  }

  void TheoryReport::write_json(std::ostream &out) const
  {
    const double mu = static_friction, lc = cohesive_length;
    const auto   plane   = MohrCoulombMaterial::from_plane_law(lc, mu);
    const auto   verdict = analyse_column(plane, height, free_width);
    const double mub     = bridge_friction;
    const double n = cohesion_length_scale_from_slope(discrete_slope, mub);
    Summary      j;
    j.set("static_friction", mu);
    j.set("cohesive_length", lc);
    j.set("critical_height", critical_height(lc, mu));
    j.set("critical_height_over_lc", critical_height(1., mu));
    j.set("rupture_angle_deg", rupture_angle(mu) * degrees);
    if (mu < 1.)
      j.set("critical_height_over_lc_invariant",
            critical_height_invariant_law(1., mu));
    j.set("column_height", height);
    j.set("column_free_width", free_width);
    j.set("column_stable",
          far_side == FarSide::free_face
            ? verdict.stable
            : height < critical_height_of_half_column(plane, free_width));
    j.set("column_safety_factor", verdict.safety_factor);
    j.set("column_critical_angle_deg", verdict.critical_angle * degrees);
    j.set("column_truncated", verdict.truncated);
    if (lc > 0.)
    {
      j.set("full_wedge_width", full_wedge_width(plane));
      j.set("column_threshold", wedge_threshold(plane, free_width, far_side));
    }
    write_json_lines(j);
    j.set("discrete_slope", discrete_slope);
    j.set("bridge_friction", mub);
    j.set("n", n);
    j.set("lc_over_d_per_bond", cohesive_length_per_bond(n));
    j.set("bond", bond);
    j.set("solid_fraction", solid_fraction);
    j.set("cohesive_coordination", cohesive_coordination);
    j.set("rumpf_tensile_strength_over_d",
          rumpf_tensile_strength_over_diameter(solid_fraction,
                                               cohesive_coordination,
                                               bond));
    j.set("rumpf_lc_over_d_per_bond",
          rumpf_cohesive_length_over_diameter(
            mub, solid_fraction, cohesive_coordination, 1.));
    j.set("rumpf_Hc_over_d_per_bond",
          rumpf_critical_height_over_diameter(
            mub, solid_fraction, cohesive_coordination, 1.));
    out << j.to_json();
  }
} // namespace slump
