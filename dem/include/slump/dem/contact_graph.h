#pragma once

// The rough contact list (pairs of bodies closer than the rough alert
// distance, rebuilt every few steps from a uniform cell grid) and its
// ordering for the Gauss-Seidel sweeps.
//
// A pair (a, b) has a disk a and either a disk b > a or a wall
// (wall = true, b the wall's index). The pairs carry the impulses of the
// previous step (the warm start) and the cohesion flag across rebuilds.
//
// Ordering. The disks are split at the median abscissa into two blocks; a
// pair whose bodies lie in one block belongs to it, a pair across the cut to
// the interface block. Within each block the pairs are sorted by a greedy
// colouring of the contact graph (no two pairs of a colour share a disk), so
// that consecutive updates of a sweep are independent and the processor can
// overlap them; the two blocks share no disk and can be swept by two threads
// at once, the interface after them. The colouring changes neither the
// mathematics nor the result of a sweep: the updates inside one colour
// commute exactly.

#include <slump/dem/disks.h>
#include <slump/dem/wall.h>

#include <cstdint>
#include <vector>

namespace slump::dem
{
  struct AdhesionRule;

  struct Segment
  {
    unsigned block, colour;
    unsigned begin, end; // range in the pair list
  };

  class ContactGraph
  {
  public:
    // One array per field, in sweep order.
    std::vector<std::uint32_t> a, b;
    std::vector<std::uint8_t>  wall;     // 1: b is a wall index
    std::vector<double>        r_n, r_t; // impulses of the last step
    std::vector<std::uint8_t>  cohesive; // cohesion allowed for the pair
    std::vector<double>        adhesion; // F_adh of the pair, N/m
    // Local Delassus matrix W = diag(W_nn, W_tt) of the pair and its
    // inverse (they depend on the masses and radii only).
    std::vector<double> wnn, wtt, inv_wnn, inv_wtt;
    // The solver's slot of each disk: the disks of block 0 first, then
    // those of block 1, each in cell order, so that the two threads write
    // to separate memory (no false sharing) and neighbours sit together.
    std::vector<std::uint32_t> slot_of;
    std::vector<Segment>       segments; // block-colour ranges
    unsigned                   n_colours[3] = {0, 0, 0};

    std::size_t size() const
    {
      return a.size();
    }

    /// Rebuild from the disks and active walls: every pair with a gap below
    /// rough_distance. Impulses and cohesion flags of pairs that were in the
    /// old list are kept; new pairs get zero impulses and the cohesion flag
    /// new_pair_cohesive. adhesion_rule: F_adh of a pair (bond_model.h).
    void rebuild(const Disks             &disks,
                 const std::vector<Wall> &walls,
                 double                   rough_distance,
                 const AdhesionRule      &adhesion_rule,
                 bool                     new_pair_cohesive);

  private:
    void find_pairs(const Disks             &disks,
                    const std::vector<Wall> &walls,
                    double                   rough_distance);
    // Scratch, kept to avoid reallocations.
    std::vector<std::uint32_t> cell_start, cell_disks, new_a, new_b;
    std::vector<std::uint8_t>  new_wall;
  };
} // namespace slump::dem
