#pragma once

// ParaView output of a contact-dynamics run, written directly as VTK XML
// UnstructuredGrid (ASCII; no finite-element library involved):
//   particles_NNNNN.vtu: one vertex per disk with its radius, velocity,
//     angular velocity, rotation, cumulative displacement, net displacement
//     and number of cohesive (tensile) contacts; in ParaView use the
//     "Point Gaussian" representation with the radius as scale, or a Glyph
//     filter (sphere, scale by radius, factor 2);
//   contacts_NNNNN.vtu: one line per loaded contact (force chains), from
//     centre to centre (or centre to the contact point on a wall), with the
//     normal and tangential force (N per metre of thickness) and a cohesion
//     flag;
// and the PVD indexes particles.pvd and contacts.pvd with the times.

#include <slump/dem/simulation.h>

#include <string>
#include <utility>
#include <vector>

namespace slump::dem
{
  class VtuOutput
  {
  public:
    explicit VtuOutput(std::string directory = ".");

    /// Write both files for the current state and rewrite the PVD indexes.
    void write(const Simulation &simulation);

    /// Output times written so far (kept in a checkpoint).
    const std::vector<double> &times() const
    {
      return written;
    }
    void set_times(std::vector<double> t)
    {
      written = std::move(t);
    }

    /// After a restart: continue the series of @p times (a checkpoint's)
    /// as far as its files are in this directory, so that the PVD indexes
    /// list only files that exist (a restart into another directory starts
    /// a new series).
    void continue_series(const std::vector<double> &times);

  private:
    std::string         directory;
    std::vector<double> written;
    void                write_pvd(const std::string &stem) const;
  };
} // namespace slump::dem
