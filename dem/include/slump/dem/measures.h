#pragma once

// Packing measures: the solid fraction of a rectangular region, the
// coordination number Z and the cohesive coordination Z_c (the paper's
// Fig. 12: mean number of tensile cohesive contacts per grain).

#include <slump/common/summary_json.h>

#include <slump/dem/simulation.h>

namespace slump::dem
{
  /// Area of the disks inside [x0, x1] x [y0, y1] divided by the area of
  /// the rectangle. Disks cut by the boundary count with the part inside
  /// (integrated over 64 strips per disk: relative error below 1e-4).
  double solid_fraction(const Disks &disks,
                        double       x0,
                        double       x1,
                        double       y0,
                        double       y1);

  struct Coordination
  {
    double   z          = 0.; // 2 N_c / N, N_c disk-disk contacts with r_n != 0
    double   z_cohesive = 0.; // 2 N_t / N, N_t cohesive contacts with r_n < 0
    unsigned n_contacts = 0, n_tensile = 0;
  };

  /// From the last step's contacts (disk-disk only; walls excluded).
  Coordination coordination(const Simulation &simulation);

  /// The adhesion threshold a run's normalisation gives its contacts,
  /// against one mean grain weight: per_bond is the mean over the last
  /// step's loaded disk-disk contacts of F_adh / (Bond m_p g) (m_p the mean
  /// grain mass of Eq. 14), the factor that turns the run's Bond number into
  /// the Bond number of the bridge (Eqs. 15-22), F_mean = per_bond Bond m_p
  /// g. 1 for the mean grain mass; about 1/4 for Eq. 11's pair mass.
  struct AdhesionStatistics
  {
    double   per_bond        = 0.;
    double   mean_grain_mass = 0.; // m_p, kg/m
    unsigned n_contacts      = 0;
  };
  AdhesionStatistics adhesion_statistics(const Simulation &simulation);

  /// The cohesion figures of a run's summary.json: bond_model,
  /// bond_normalisation, adhesion_per_bond, adhesion_over_weight (Bond
  /// times adhesion_per_bond: the mean F_adh / (m_p g) used), and
  /// mean_grain_mass.
  void summarise_cohesion(const Simulation &simulation, Summary &summary);
} // namespace slump::dem
