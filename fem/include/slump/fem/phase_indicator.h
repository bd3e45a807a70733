#pragma once

// The smoothed phase indicator of the two-phase (granular + air) continuum
// model and the blending of the material properties across the interface.
//
// Sign convention (shared by the whole level-set module): the level set phi
// is a signed distance that is NEGATIVE in the granular phase and POSITIVE in
// the air. The granular indicator is therefore the (smoothed) Heaviside of
// -phi:
//
//   H_eps(phi) = 1                                          phi <= -eps,
//              = 1/2 (1 - phi/eps - sin(pi phi/eps)/pi)      |phi| <  eps,
//              = 0                                          phi >=  eps,
//
// which is C^1, equals 1/2 on the interface and has the integral property
// int_{-eps}^{eps} (H_eps - H_sharp) dphi = 0 (it is odd about phi = 0 with
// respect to the sharp step), so that for a flat interface the smoothed area
// equals the sharp one. The half-width eps is set in units of the finest cell
// size (1-2 cells, as diffuse-interface solvers do).
//
// Blending (H = H_eps(phi)):
//   rho = rho_air + (rho_g - rho_air) H                (always arithmetic),
//   eta = eta_air + (eta_g - eta_air) H                (arithmetic), or
//   1/eta = H/eta_g + (1 - H)/eta_air                  (harmonic; ASPECT found
//                                                       it necessary above
//                                                       contrasts ~1e7).

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <string>

namespace slump
{
  namespace fem
  {
    /// Smoothed granular indicator H_eps(phi) (1 in the granular phase,
    /// phi < 0). eps > 0 is the half-width of the transition.
    inline double smoothed_heaviside(const double phi, const double eps)
    {
      if (phi <= -eps)
        return 1.;
      if (phi >= eps)
        return 0.;
      const double s = phi / eps;
      return 0.5
             * (1. - s
                - std::sin(dealii::numbers::PI * s) / dealii::numbers::PI);
    }

    /// dH_eps/dphi (non-positive, support [-eps, eps], integral -1).
    inline double smoothed_heaviside_derivative(const double phi,
                                                const double eps)
    {
      if (std::abs(phi) >= eps)
        return 0.;
      return -0.5 / eps * (1. + std::cos(dealii::numbers::PI * phi / eps));
    }

    /// Sharp granular indicator: 1 for phi < 0, 0 otherwise.
    inline double sharp_indicator(const double phi)
    {
      return phi < 0. ? 1. : 0.;
    }

    /// The smoothing width of the indicator and the properties of the air,
    /// with the blending rules. Declared inside the "Level set" subsection
    /// by LevelSetParameters.
    class PhaseIndicator
    {
    public:
      enum class ViscosityAveraging
      {
        arithmetic,
        harmonic
      };

      /// Half-width eps of the smoothed Heaviside in units of the finest cell
      /// size h_min (eps = smoothing_width * h_min).
      double smoothing_width = 1.5;

      /// rho_air / rho_granular (reference code: 1e-3).
      double density_ratio = 1e-3;

      /// Viscosity of the air in the units of the caller (reference: 1e-4).
      double air_viscosity = 1e-4;

      ViscosityAveraging viscosity_averaging = ViscosityAveraging::arithmetic;

      /// Density at indicator value H in [0, 1] for granular density rho_g.
      double density(const double H, const double rho_granular) const
      {
        const double rho_air = density_ratio * rho_granular;
        return rho_air + (rho_granular - rho_air) * H;
      }

      /// Blended viscosity at indicator value H in [0, 1] for a granular
      /// viscosity eta_g (the mu(I) viscosity, evaluated by the caller).
      double viscosity(const double H, const double eta_granular) const
      {
        if (viscosity_averaging == ViscosityAveraging::arithmetic)
          return air_viscosity + (eta_granular - air_viscosity) * H;
        // Harmonic mean; H in [0, 1] and both viscosities > 0.
        return 1. / (H / eta_granular + (1. - H) / air_viscosity);
      }

      /// Declare the entries into the current subsection.
      static void declare_parameters(dealii::ParameterHandler &prm);

      /// Read the entries from the current subsection.
      void parse_parameters(const dealii::ParameterHandler &prm);
    };
  } // namespace fem
} // namespace slump
