#pragma once

// The contact laws, all expressed as offsets of one local Signorini-Coulomb
// problem, as LMGC90 and Siconos write them (Jean 1999; Acary & Brogliato
// 2008).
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
//
// The solve is written once, as a template on the lanes it runs on: one
// contact (ScalarLanes, the unit tests and the scalar kernel) or the four
// or eight lanes of an AVX2 or AVX-512 vector (nsgs_sweep.h), so every NSGS
// kernel instantiates this function and nothing else. Its operations are
// additions, subtractions, multiplications, max and min, each rounded once
// by IEEE 754 in every lane type, and the kernels are compiled without
// contraction into fused multiply-adds, so one contact solved by any
// kernel gives the same bits.

#include <slump/dem/bond_model.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

  /// The lane operations of the local solve on one contact. max and min
  /// have the semantics of the SSE and AVX instructions (the second operand
  /// when the two compare equal, e.g. -0 and +0, or when either is NaN), so
  /// that a contact gives the same bits in a scalar and in a vector lane;
  /// and no branch (whether a contact opens or slides is unpredictable).
  struct ScalarLanes
  {
    using Value = double;
    static double broadcast(const double x)
    {
      return x;
    }
    static double max(const double a, const double b)
    {
#if defined(__SSE2__)
      return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
      return a > b ? a : b;
#endif
    }
    static double min(const double a, const double b)
    {
#if defined(__SSE2__)
      return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
      return a < b ? a : b;
#endif
    }
  };

  /// The law's normal offsets folded into one constant per contact,
  /// F_adh h - c_n / W_nn (computed once per step by the assembly):
  /// r~_n = max(0, r_n - u_n / W_nn + offset).
  inline double
  normal_offset(const double c_n, const double cohesion, const double inv_wnn)
  {
    return cohesion - c_n * inv_wnn;
  }

  /// One local Signorini-Coulomb solve (exact for the diagonal W of disks),
  /// on one contact or on the lanes of a vector (Lanes: broadcast, max,
  /// min; Value with the arithmetic operators).
  ///
  /// u_n, u_t: the current local velocities (which already contain the
  /// effect of the current impulses r_n, r_t); inv_wnn, inv_wtt: 1/W_nn and
  /// 1/W_tt; offset: normal_offset(c_n, F_adh h, 1/W_nn); cohesion: F_adh h
  /// (0 if not cohesive); mu; mu_shift: F_adh h for the shifted cone, 0 for
  /// the paper's rule. Returns the new impulses in r_n, r_t:
  ///   r_n = max(r_n - u_n / W_nn + offset, 0) - F_adh h,
  ///   s   = mu max(r_n + mu_shift, 0),
  ///   r_t = min(max(r_t - u_t / W_tt, -s), s).
  template <class Lanes, class V = typename Lanes::Value>
  inline void signorini_coulomb(const V u_n,
                                const V u_t,
                                V      &r_n,
                                V      &r_t,
                                const V inv_wnn,
                                const V inv_wtt,
                                const V offset,
                                const V cohesion,
                                const V mu,
                                const V mu_shift)
  {
    const V zero = Lanes::broadcast(0.);
    r_n          = Lanes::max(r_n - u_n * inv_wnn + offset, zero) - cohesion;
    const V s    = mu * Lanes::max(r_n + mu_shift, zero);
    r_t          = Lanes::min(Lanes::max(r_t - u_t * inv_wtt, zero - s), s);
  }

  /// The same on one contact with the law's offset c_n (the laws' unit
  /// tests): the assembly's normal_offset() and the kernels' solve.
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
    signorini_coulomb<ScalarLanes>(u_n,
                                   u_t,
                                   r_n,
                                   r_t,
                                   inv_wnn,
                                   inv_wtt,
                                   normal_offset(c_n, cohesion, inv_wnn),
                                   cohesion,
                                   mu,
                                   mu_shift);
  }
} // namespace slump::dem
