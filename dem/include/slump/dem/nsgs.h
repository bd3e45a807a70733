#pragma once

// Non-smooth Gauss-Seidel (NSGS) on the contacts of one time step.
//
// The unknowns are the contact impulses r. Rigid disks need no assembled
// Delassus matrix: each local update reads the current velocities of its two
// bodies, solves its local Signorini-Coulomb problem exactly
// (signorini_coulomb) and adds the impulse change back to the two bodies, so
// that the velocities always equal v_free + M^-1 H r.
//
// The contacts are stored as a structure of arrays in the order of the
// contact graph (block, then colour). A sweep visits block 0, block 1 and
// the interface block; inside each block the colours are visited in an order
// drawn at random (seeded) once per time step, not per sweep (a re-shuffle
// every sweep costs cache misses and brings nothing: the updates inside a
// colour commute). With two threads, blocks 0 and 1 run at once (they share
// no disk) and the interface follows: two barriers per sweep, and the same
// result bit for bit as one thread.
//
// Convergence: LMGC90's "Quad" criterion, evaluated in a check sweep after
// first_check sweeps and then every check_interval sweeps (a check sweep
// costs 1.2 plain ones, and a dense step needs hundreds). With dV = W (r - r')
// the change of local velocity over the check sweep and rbar = (r + r') / 2,
// over the N active contacts (rbar != 0):
//   QuadDV   = sqrt(<|dV|^2>) / sqrt(<|W rbar|^2>),
//   QuadDVR  = sqrt(<|dV|^2 |rbar|^2>) / <rbar.W rbar>,
//   MeanDVoR = |sum rbar.dV| / sum rbar.W rbar,
// and the step has converged when all three are below the tolerance. The
// residual reported is the largest of the three.

#include <slump/dem/contact_graph.h>
#include <slump/dem/rng.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace slump::dem
{
  /// A body as the solver sees it: its velocity and inverse mass in one
  /// 32-byte record, so that a contact update reaches a body through one
  /// aligned 256-bit load and store (the SIMD kernel) and the slots of the
  /// 4,200-disk column take 134 kB. A disk is the slot of its index; each
  /// wall contact has a slot of its own after the disks (the wall's
  /// velocity, zero inverse mass), so that no two contacts share a wall
  /// slot.
  struct alignas(32) BodySlot
  {
    double vx, vy, w; // velocity and angular velocity
    double inv_mass;  // 1/m (0 for a wall)
  };

  /// The rotational constants of a body slot, beside the slots (only
  /// copied into the contacts, see ContactSet::copy_body_constants).
  struct BodyLever
  {
    double lever; // R, from the centre to the contact point (0: wall)
    double spin;  // R / I: angular velocity change per unit r_t
  };

  /// The active contacts of one step, in sweep order, one array per field.
  /// The impulse acts on body j along n and on body i against it; n points
  /// from i to j, t = (n_y, -n_x).
  struct ContactSet
  {
    std::vector<std::uint32_t> ij;   // body slots i, j interleaved
    std::vector<std::uint32_t> pair; // index in the contact graph
    std::vector<double>        nx, ny;
    std::vector<double>        inv_wnn, inv_wtt; // 1/W_nn, 1/W_tt
    std::vector<double>        wnn, wtt;         // for the Quad check
    std::vector<double>        c_n;              // law offset, m/s
    std::vector<double>        cohesion;         // F_adh h (0: not cohesive)
    std::vector<double>        shifted;          // cohesion - c_n / W_nn
    std::vector<double>        mu;
    // Per contact copies of the bodies' lever arms and R / I, read as
    // contiguous vectors by the kernels (the inverse masses come with the
    // velocities in the body slots).
    std::vector<double>  li, lj, si, sj;
    std::vector<double>  gap;      // gap at the middle of the step
    std::vector<double>  r_n, r_t; // impulses, N s / m
    std::vector<Segment> segments; // ranges of the graph's segments
    bool shifted_cone = false;     // friction threshold mu (r_n + F_adh h)

    std::size_t size() const
    {
      return pair.size();
    }
    std::uint32_t i(std::size_t k) const
    {
      return ij[2 * k];
    }
    std::uint32_t j(std::size_t k) const
    {
      return ij[2 * k + 1];
    }

    void clear();

    /// Fill li ... sj from the levers of the body slots (after the last
    /// push_back).
    void copy_body_constants(const std::vector<BodyLever> &levers);

    /// Append one contact between slots i and j with the local Delassus
    /// matrix diag(w_nn, w_tt) and its inverse.
    void push_back(std::uint32_t i,
                   std::uint32_t j,
                   std::uint32_t pair,
                   double        nx,
                   double        ny,
                   double        w_nn,
                   double        w_tt,
                   double        inv_w_nn,
                   double        inv_w_tt,
                   double        c_n,
                   double        cohesion,
                   double        mu,
                   double        gap,
                   double        r_n,
                   double        r_t);
  };

  using SlotVelocities = std::vector<BodySlot>;

  class PackedContacts;

  struct SolverParameters
  {
    double   tolerance  = 1.666e-4; // Quad tolerance
    unsigned max_sweeps = 1000;
    // The first convergence check after first_check sweeps (a settled
    // packing converges there), then one every check_interval sweeps.
    unsigned first_check    = 2;
    unsigned check_interval = 10;
    double   relaxation     = 1.;
    unsigned threads        = 1; // 1 or 2

    void check() const;
  };

  struct SolveStatistics
  {
    unsigned      sweeps    = 0;
    double        residual  = 0.;
    bool          converged = true;
    std::uint64_t updates   = 0; // local solves performed
  };

  class NsgsSolver
  {
  public:
    NsgsSolver();
    ~NsgsSolver();
    NsgsSolver(const NsgsSolver &)            = delete;
    NsgsSolver &operator=(const NsgsSolver &) = delete;

    /// Add the current impulses of the contacts to the slot velocities
    /// (the warm start: v = v_free + M^-1 H r0).
    static void apply_impulses(const ContactSet &contacts, SlotVelocities &v);

    /// Sweep until the Quad criterion holds or max_sweeps. The colour
    /// order of each block is drawn from rng.
    /// Number of block sweeps done by the second thread so far (the caller
    /// sweeps a block itself when the second thread has not started it).
    std::uint64_t worker_blocks() const;

    SolveStatistics solve(ContactSet             &contacts,
                          SlotVelocities         &v,
                          const SolverParameters &parameters,
                          Rng                    &rng);

  private:
    struct Workers;
    std::unique_ptr<Workers> workers;
    // The step's contacts packed for the AVX-512 kernel (nsgs_simd.h).
    std::unique_ptr<PackedContacts> packed;
  };
} // namespace slump::dem
