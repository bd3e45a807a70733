#pragma once

// The rough contact list (pairs of bodies closer than the rough alert
// distance, rebuilt every few steps from a uniform cell grid) and its
// ordering for the Gauss-Seidel sweeps.
//
// A pair (a, b) has a disk a and either a disk b > a or a wall
// (wall = true, b the wall's index). The pairs carry the impulses of the
// previous step (the warm start) and the cohesion flag across rebuilds.
//
// Ordering. The disks are split into strips of equal work (sweep_tasks.h:
// `strips` of them, 8 by default); a pair whose bodies lie in one strip
// belongs to its interior, a pair across the cut between two neighbouring
// strips to their interface, and the sweep's tasks are these (the
// remainder: pairs between strips further apart, none while the strips are
// wider than a pair). The work of a strip is the number of its pairs in
// the step's problem, estimated at the rebuild by the close pairs (gap
// within the alert distance). Two partitions: a spatial split (the
// default), across the longer side of the packing at the quantiles of the
// close pairs' midpoints, and METIS's partition of the graph of close pairs
// into as many parts (vertex weight: a disk's close pairs), which
// minimises the cut but numbers the parts in no spatial order (the pairs
// between parts that are not numbered k and k + 1 go to the remainder,
// swept on one thread). Within each task the pairs are sorted by a greedy
// colouring of the contact graph (no two pairs of a colour share a disk),
// so that consecutive updates of a sweep are independent and a kernel can
// solve a colour's contacts side by side; the tasks of one phase share no
// disk and can be swept by two threads at once. The colouring changes
// neither the mathematics nor the result of a sweep: the updates inside one
// colour commute exactly.

#include <slump/dem/disks.h>
#include <slump/dem/sweep_tasks.h>
#include <slump/dem/wall.h>

#include <cstdint>
#include <vector>

namespace slump::dem
{
  struct AdhesionRule;

  /// How the disks are split into the strips of the sweep.
  enum class Partition
  {
    spatial, // at the quantiles of the close pairs along the longer side
    metis    // METIS's partition of the graph of close pairs
  };

  struct Segment
  {
    unsigned block, colour; // block: the task (sweep_tasks.h)
    unsigned begin, end;    // range in the pair list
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
    // The solver's slot of each disk: the disks of strip 0 first, then
    // those of strip 1 and so on, each in cell order, so that two threads
    // sweeping two strips write to separate memory (no false sharing) and
    // neighbours sit together.
    std::vector<std::uint32_t> slot_of;
    std::vector<Segment>       segments; // task-colour ranges, task order
    SweepTasks                 tasks;    // the strips of the last rebuild
    /// Changes at every rebuild (unique in the process; 0: never built),
    /// so that the step's contacts can tell they come from the same list.
    std::uint64_t identity = 0;
    /// A new identity (after the list was replaced, e.g. by a checkpoint).
    void                  renew_identity();
    std::vector<unsigned> n_colours; // per task

    std::size_t size() const
    {
      return a.size();
    }

    /// Rebuild from the disks and active walls: every pair with a gap below
    /// rough_distance. Impulses and cohesion flags of pairs that were in the
    /// old list are kept; new pairs get zero impulses and the cohesion flag
    /// new_pair_cohesive. adhesion_rule: F_adh of a pair (bond_model.h).
    /// The strips (>= 2) balance the close pairs (gap <= alert_distance).
    void rebuild(const Disks             &disks,
                 const std::vector<Wall> &walls,
                 double                   rough_distance,
                 const AdhesionRule      &adhesion_rule,
                 bool                     new_pair_cohesive,
                 double                   alert_distance = 0.,
                 Partition                partition      = Partition::spatial,
                 unsigned                 strips         = 8);

    /// The fine test of every pair at the middle configuration
    /// q_m = q + s v (s = (1 - theta) h): its gap, the unit normal (from a
    /// to b; from the wall to the disk) and the approach velocity u_n^- at
    /// the start of the step, into gap, nx, ny, un0. A pair of disks is
    /// tested without a branch (the square roots and divisions of
    /// consecutive pairs overlap); a pair with an inactive wall gets an
    /// infinite gap.
    void
    fine_test(const Disks &disks, const std::vector<Wall> &walls, double s);
    std::vector<double> gap, nx, ny, un0; // of the last fine_test

  private:
    void find_pairs(const Disks             &disks,
                    const std::vector<Wall> &walls,
                    double                   rough_distance,
                    double                   alert_distance);
    /// side[k]: the strip of disk k (< tasks.strips), from the new pairs.
    void split(const Disks               &disks,
               Partition                  partition,
               std::vector<std::uint8_t> &side);
    /// The task of each new pair (its block) and its colour.
    void colour(const std::vector<std::uint8_t> &side,
                std::vector<std::uint8_t>       &block,
                std::vector<std::uint8_t>       &colour) const;
    // Scratch, kept to avoid reallocations.
    std::vector<std::uint32_t> cell_start, cell_disks, new_a, new_b;
    std::vector<double>        xm, ym; // middle configuration
    std::vector<std::uint8_t>  new_wall, new_close;
  };
} // namespace slump::dem
