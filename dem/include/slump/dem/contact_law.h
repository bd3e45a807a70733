#pragma once

// The contact laws, all expressed as offsets of one local Signorini-Coulomb
// problem (numerics.md, "Discrete").
//
// With the local relative velocity u = (u_n, u_t) at the end of the step,
// the impulse r = (r_n, r_t) (force times the time step h) and the diagonal
// local Delassus matrix W = diag(W_nn, W_tt) of two centred disks, a contact
// solves
//
//   r~_n = r_n + F_adh h >= 0,  u_n + c_n >= 0,  r~_n (u_n + c_n) = 0,
//   |r_t| <= s,  and u_t = 0 when |r_t| < s (Coulomb),
//
// where the laws only choose the offsets:
//   inelastic:    c_n = max(0, g / (theta h)): a contact acts only if the gap
//                 g predicted at the middle of the step closes by its end;
//   restitution:  c_n = e min(u_n^-, 0) when g <= 0 (Newton's law,
//                 u_n+ >= -e u_n^- with u_n^- the approach velocity at the
//                 start of the step); an open contact (g > 0) is not solved;
//   cohesion:     F_adh = Bond m g with m the pair mass of Eq. 11, m_ij =
//                 (2/m_i + 2/m_j)^-1 (a wall's mass is infinite), or another
//                 normalisation; the pairs it acts on are those of the bond
//                 model (bond_model.h): tension down to -F_adh h is allowed;
//   friction:     s = mu max(r_n, 0) (the paper: the threshold comes from the
//                 normal force without the cohesive contribution) or
//                 s = mu r~_n (LMGC90: the cone apex shifted by cohesion).
//
// For disks W_nt = 0, so the normal and the tangential problems decouple
// and the local solve is exact in one pass.

#include <slump/dem/bond_model.h>

#include <algorithm>

namespace slump::dem
{
  enum class NormalLaw
  {
    inelastic,
    restitution
  };

  enum class FrictionThreshold
  {
    paper,       // s = mu max(r_n, 0)
    shifted_cone // s = mu (r_n + F_adh h) (LMGC90)
  };

  struct ContactLaw
  {
    NormalLaw         normal_law          = NormalLaw::inelastic;
    double            restitution         = 0.1; // e in [0, 1]
    double            friction            = 0.5; // disk-disk mu_c
    double            wall_friction       = 0.5; // disk-wall mu
    double            bond                = 0.;  // F_adh / (m_ij g)
    FrictionThreshold friction_threshold  = FrictionThreshold::shifted_cone;
    double            cohesion_start_time = 0.;    // cohesion acts from then on
    bool      cohesion_existing_only      = false; // only contacts present then
    double    cohesion_range              = 1e-6;  // m, gap up to which it acts
    BondModel bond_model                  = BondModel::range;
    BondNormalisation bond_normalisation  = BondNormalisation::pair_mass;

    /// Throws std::invalid_argument naming the first bad value.
    void check() const;
  };

  /// One local Signorini-Coulomb solve (exact for the diagonal W of disks).
  ///
  /// u_n, u_t: the current local velocities (which already contain the
  /// effect of the current impulses r_n, r_t); inv_wnn, inv_wtt: 1/W_nn and
  /// 1/W_tt; c_n: the law's offset; cohesion: F_adh h (0 if not cohesive);
  /// mu; mu_shift: F_adh h for the shifted cone, 0 for the paper's rule.
  /// Returns the new impulses in r_n, r_t.
  inline void signorini_coulomb(const double u_n,
                                const double u_t,
                                double      &r_n,
                                double      &r_t,
                                const double inv_wnn,
                                const double inv_wtt,
                                const double c_n,
                                const double cohesion,
                                const double mu,
                                const double mu_shift)
  {
    const double r_tilde = std::max(0., r_n + cohesion - (u_n + c_n) * inv_wnn);
    r_n                  = r_tilde - cohesion;
    const double s       = mu * std::max(r_n + mu_shift, 0.);
    r_t                  = std::min(std::max(r_t - u_t * inv_wtt, -s), s);
  }
} // namespace slump::dem
