#pragma once

// The cohesive bonds between grains: which contacts are cohesive, with which
// adhesion threshold F_adh, and when a bond breaks. The paper (Sec. III A)
// states only that F_adh is "the maximum value attainable by a force in
// extension before the contact is disrupted and opens", proportional to a
// Bond number and "the mean weight of the grains involved in the contact";
// the rest is a choice, and each choice is a .prm entry (Contact law/Bond
// model, Contact law/Bond normalisation). The NSGS kernels only see the
// per-contact cohesive impulse F_adh h; everything here is bookkeeping
// before the assembly (which pairs are cohesive, F_adh) and after the solve
// (which bonds broke).
//
// Bond models (Contact law/Bond model):
//   range:           a pair is cohesive while its gap at mid-step is within
//                    the cohesion range (an open cohesive pair within the
//                    range is pulled shut with a tension of at most F_adh);
//                    with "existing contacts only" a pair that opens beyond
//                    the range loses its cohesion for good;
//   force threshold: a bond forms on a pair whose gap is within the cohesion
//                    range (with "existing contacts only": at the moment
//                    cohesion is switched on), holds the contact shut with a
//                    tension of at most F_adh whatever the gap, and breaks
//                    for good when the tension would exceed F_adh, i.e. when
//                    the solved normal impulse reaches -F_adh h (the
//                    Signorini condition with the shifted impulse
//                    r~_n = r_n + F_adh h is at its bound r~_n = 0, so the
//                    contact opens). This is the paper's sentence read
//                    literally, and the law of LMGC90's cohesive-until-broken
//                    contacts.
//
// Bond normalisations (Contact law/Bond normalisation), F_adh = Bond m g:
//   pair mass:       m = m_ij = (2/m_i + 2/m_j)^-1 (Eq. 11; m/4 for two
//                    equal grains, m_i/2 against a wall of infinite mass);
//   harmonic mean:   m = (1/2 (1/m_i + 1/m_j))^-1, the harmonic mean of the
//                    two masses (m for two equal grains, 2 m_i against a
//                    wall): four times Eq. 11 for every pair;
//   mean grain mass: m = m_p = rho pi d^2 / 4, the mass of a grain of the
//                    mean diameter d (Eq. 14, the normalisation of the
//                    bridge Eqs. 15-22), the same for every pair.

#include <cstdint>
#include <string>
#include <vector>

namespace slump::dem
{
  struct Disks;
  struct BodySlot;
  class ContactGraph;
  class ContactSet;

  enum class BondModel
  {
    range,
    force_threshold
  };

  enum class BondNormalisation
  {
    pair_mass,
    harmonic_mean,
    mean_grain_mass
  };

  /// The .prm names ("range", "force threshold"; "pair mass", "harmonic
  /// mean", "mean grain mass") and back; from_name throws
  /// std::invalid_argument for an unknown name.
  std::string       bond_model_name(BondModel model);
  BondModel         bond_model_from_name(const std::string &name);
  std::string       bond_normalisation_name(BondNormalisation normalisation);
  BondNormalisation bond_normalisation_from_name(const std::string &name);

  /// The states of ContactGraph::cohesive for a rough pair.
  namespace bond_state
  {
    constexpr std::uint8_t none    = 0; // not cohesive (or broken for good)
    constexpr std::uint8_t allowed = 1; // cohesive within the range (range
                                        // model), or may bond on contact
    constexpr std::uint8_t bonded = 2;  // a force-threshold bond
  }                                     // namespace bond_state

  /// Mass of a grain of the mean diameter, rho pi d^2 / 4 (Eq. 14's m_p),
  /// with d the mean diameter of the disks and rho their mean density
  /// (total mass over total area). 0 for no disks.
  double mean_grain_mass(const Disks &disks);

  /// The mass that multiplies Bond g in F_adh for a pair of masses m_i, m_j
  /// (m_j = infinity for a wall) under a normalisation; m_p: the mean grain
  /// mass.
  double adhesion_mass(BondNormalisation normalisation,
                       double            m_i,
                       double            m_j,
                       double            m_p);

  /// F_adh of a pair: Bond g adhesion_mass(...). bond = 0 gives 0.
  struct AdhesionRule
  {
    double            bond            = 0.;
    double            gravity         = 9.81;
    double            mean_grain_mass = 0.; // m_p, kg/m
    BondNormalisation normalisation   = BondNormalisation::pair_mass;

    double force(double m_i, double m_j) const;
  };

  /// The per-step rule of a bond model: whether cohesion acts on a rough
  /// pair in the step's problem, given its gap at mid-step, updating the
  /// pair's state (a range pair that opened beyond the range with
  /// existing_only, or a force-threshold bond beyond the alert distance,
  /// is broken; an allowed force-threshold pair within the range bonds).
  struct BondRule
  {
    BondModel model          = BondModel::range;
    bool      existing_only  = false;
    double    range          = 0.; // m
    double    alert_distance = 0.; // m: a bond farther apart is broken

    bool acts(double gap, std::uint8_t &state) const
    {
      if (state == bond_state::none)
        return false;
      if (model == BondModel::range)
      {
        if (gap <= range)
          return true;
        if (existing_only)
          state = bond_state::none; // broken for good
        return false;
      }
      if (state == bond_state::bonded)
      {
        if (gap <= alert_distance)
          return true;
        state = bond_state::none;
        return false;
      }
      if (gap <= range)
      {
        state = bond_state::bonded;
        return true;
      }
      return false;
    }

    /// The state of a pair when cohesion is switched on: with
    /// existing_only, cohesive (range) or bonded (force threshold) when the
    /// gap is within the range, else none; otherwise allowed.
    std::uint8_t initial_state(double gap) const
    {
      if (!existing_only)
        return bond_state::allowed;
      if (gap > range)
        return bond_state::none;
      return model == BondModel::range ? bond_state::allowed
                                       : bond_state::bonded;
    }
  };

  /// The force-threshold breaking rule, after the solve: every cohesive
  /// contact whose normal impulse reached -F_adh h (r~_n = r_n + F_adh h at
  /// its bound 0: the tension needed to hold it would exceed F_adh) and
  /// that opens beyond the range by the end of the step (its mid-step gap
  /// from ContactGraph::fine_test, the velocities of its body slots) loses
  /// its bond for good, and its tensile warm start is dropped, in the graph
  /// and in its packed lane. Returns the number of bonds broken.
  unsigned break_saturated_bonds(ContactSet                  &contacts,
                                 const std::vector<BodySlot> &velocities,
                                 double                       theta_h,
                                 double                       range,
                                 ContactGraph                &graph);
} // namespace slump::dem
