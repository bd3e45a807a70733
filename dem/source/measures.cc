#include <slump/dem/measures.h>

#include <algorithm>
#include <cmath>

namespace slump::dem
{
  double solid_fraction(const Disks &d,
                        const double x0,
                        const double x1,
                        const double y0,
                        const double y1)
  {
    if (!(x1 > x0) || !(y1 > y0))
      return 0.;
    double area = 0.;
    for (std::size_t k = 0; k < d.size(); ++k)
    {
      const double x = d.x[k], y = d.y[k], r = d.radius[k];
      if (x + r <= x0 || x - r >= x1 || y + r <= y0 || y - r >= y1)
        continue;
      if (x - r >= x0 && x + r <= x1 && y - r >= y0 && y + r <= y1)
      {
        area += M_PI * r * r;
        continue;
      }
      // Strips in x: the chord [y - c, y + c] clipped to [y0, y1]. The
      // substitution x = x_c + r sin(t) makes the integrand smooth.
      const double ta = std::asin(std::clamp((x0 - x) / r, -1., 1.));
      const double tb = std::asin(std::clamp((x1 - x) / r, -1., 1.));
      const int    n  = 64;
      double       s  = 0.;
      for (int i = 0; i < n; ++i)
      {
        const double t  = ta + (i + 0.5) * (tb - ta) / n;
        const double c  = r * std::cos(t);
        const double lo = std::max(y - c, y0), hi = std::min(y + c, y1);
        if (hi > lo)
          s += (hi - lo) * r * std::cos(t); // dx = r cos t dt
      }
      area += s * (tb - ta) / n;
    }
    return area / ((x1 - x0) * (y1 - y0));
  }

  Coordination coordination(const Simulation &sim)
  {
    Coordination result;
    const auto  &c = sim.contacts();
    const auto  &g = sim.graph();
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      if (g.wall[c.pair(k)] || c.r_n(k) == 0.)
        continue;
      ++result.n_contacts;
      if (c.cohesion(k) > 0. && c.r_n(k) < 0.)
        ++result.n_tensile;
    }
    const double n = double(sim.system().disks.size());
    if (n > 0.)
    {
      result.z          = 2. * result.n_contacts / n;
      result.z_cohesive = 2. * result.n_tensile / n;
    }
    return result;
  }

  AdhesionStatistics adhesion_statistics(const Simulation &sim)
  {
    AdhesionStatistics result;
    const auto        &d   = sim.system().disks;
    const auto        &c   = sim.contacts();
    const auto        &g   = sim.graph();
    const auto         n   = sim.parameters().law.bond_normalisation;
    result.mean_grain_mass = mean_grain_mass(d);
    double sum             = 0.;
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      const std::uint32_t p = c.pair(k);
      if (g.wall[p] || c.r_n(k) == 0.)
        continue;
      sum += adhesion_mass(n,
                           d.mass[g.a[p]],
                           d.mass[g.b[p]],
                           result.mean_grain_mass);
      ++result.n_contacts;
    }
    if (result.n_contacts > 0 && result.mean_grain_mass > 0.)
      result.per_bond = sum / result.n_contacts / result.mean_grain_mass;
    return result;
  }

  void summarise_cohesion(const Simulation &sim, Summary &s)
  {
    const auto              &law = sim.parameters().law;
    const AdhesionStatistics a   = adhesion_statistics(sim);
    s.set("bond_model", bond_model_name(law.bond_model));
    s.set("bond_normalisation",
          bond_normalisation_name(law.bond_normalisation));
    s.set("cohesion_range", law.cohesion_range);
    s.set("adhesion_per_bond",
          a.n_contacts ? std::optional<double>(a.per_bond)
                       : std::optional<double>());
    s.set("adhesion_over_weight",
          a.n_contacts ? std::optional<double>(law.bond * a.per_bond)
                       : std::optional<double>());
    s.set("mean_grain_mass", a.mean_grain_mass);
  }
} // namespace slump::dem
