#include <slump/common/discrete_bridge.h>

#include <slump/dem/bond_model.h>
#include <slump/dem/contact_graph.h>
#include <slump/dem/contact_set.h>
#include <slump/dem/disks.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace slump::dem
{
  std::string bond_model_name(const BondModel model)
  {
    return model == BondModel::range ? "range" : "force threshold";
  }

  BondModel bond_model_from_name(const std::string &name)
  {
    if (name == "range")
      return BondModel::range;
    if (name == "force threshold")
      return BondModel::force_threshold;
    throw std::invalid_argument("Contact law/Bond model = " + name
                                + ": must be range or force threshold");
  }

  std::string bond_normalisation_name(const BondNormalisation normalisation)
  {
    switch (normalisation)
    {
      case BondNormalisation::pair_mass:
        return "pair mass";
      case BondNormalisation::harmonic_mean:
        return "harmonic mean";
      case BondNormalisation::mean_grain_mass:
        return "mean grain mass";
    }
    return "";
  }

  BondNormalisation bond_normalisation_from_name(const std::string &name)
  {
    for (const auto n : {BondNormalisation::pair_mass,
                         BondNormalisation::harmonic_mean,
                         BondNormalisation::mean_grain_mass})
      if (name == bond_normalisation_name(n))
        return n;
    throw std::invalid_argument("Contact law/Bond normalisation = " + name
                                + ": must be pair mass, harmonic mean or "
                                  "mean grain mass");
  }

  double mean_grain_mass(const Disks &d)
  {
    if (d.size() == 0)
      return 0.;
    double area = 0.;
    for (const double r : d.radius)
      area += M_PI * r * r;
    const double density = d.total_mass() / area;
    const double mean_d  = 2. * d.mean_radius();
    return density * M_PI * mean_d * mean_d / 4.;
  }

  double adhesion_mass(const BondNormalisation normalisation,
                       const double            m_i,
                       const double            m_j,
                       const double            m_p)
  {
    switch (normalisation)
    {
      case BondNormalisation::pair_mass:
        // Eq. 11, through the bridge's definition of it.
        return slump::adhesion_force(1., m_i, m_j, 1.);
      case BondNormalisation::harmonic_mean:
        return 2. / (1. / m_i + (std::isinf(m_j) ? 0. : 1. / m_j));
      case BondNormalisation::mean_grain_mass:
        return m_p;
    }
    return 0.;
  }

  double AdhesionRule::force(const double m_i, const double m_j) const
  {
    if (!(bond > 0.) || !(gravity > 0.))
      return 0.;
    // In the order of slump::adhesion_force (Eq. 11): Bond m g.
    return bond * adhesion_mass(normalisation, m_i, m_j, mean_grain_mass)
           * gravity;
  }

  unsigned break_saturated_bonds(ContactSet                  &c,
                                 const std::vector<BodySlot> &v,
                                 const double                 theta_h,
                                 const double                 range,
                                 ContactGraph                &g)
  {
    unsigned broken = 0;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.cohesion(k) > 0. && c.r_n(k) + c.cohesion(k) <= 0.)
      {
        const std::uint32_t p = c.pair(k);
        const BodySlot     &a = v[c.i(k)], &b = v[c.j(k)];
        const double u_n = (b.vx - a.vx) * c.nx(k) + (b.vy - a.vy) * c.ny(k);
        if (g.gap[p] + theta_h * u_n <= range)
          continue; // at the threshold, but not opening

        g.cohesive[p] = bond_state::none;
        g.r_n[p]      = 0.;
        g.r_t[p]      = 0.;
        c.reset_impulses(k);
        ++broken;
      }
    return broken;
  }
} // namespace slump::dem
