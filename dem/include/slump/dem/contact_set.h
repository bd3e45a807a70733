#pragma once

// The contacts of one time step as the NSGS kernels read them, written once
// per step by the assembly (Simulation::assemble).
//
// The contacts are stored in the order of the contact graph (task of the
// sweep, sweep_tasks.h, then colour), eight at a time in blocks of eight lanes
// (PackedBlock, 896 bytes): every field a kernel reads for its eight contacts
// side by side, so that a kernel needs a single pointer and every field is one
// aligned load at a fixed displacement (one 512-bit load for AVX-512, two
// 256-bit ones for AVX2, eight scalar ones for the scalar kernel: the same
// layout for every kernel). Each colour segment is padded to whole blocks with
// idle lanes (both bodies the block's idle slot, at rest with zero inverse
// mass, every constant zero but 1/W = 1: the local solve returns r = 0 and
// leaves the slot unchanged), so no kernel has a scalar tail. The contacts of a
// colour share no body, so the lanes of a block never collide; the overflow
// colour (63), which may hold dependent contacts, gets one contact per
// block.
//
// The bodies are reached through 32-byte slots (BodySlot): one aligned
// 256-bit load and store per body in the vector kernels. A disk is the
// slot the contact graph gives it; then come the idle slots (one per task
// of the sweep, so that two threads never write the same one; each in a
// 64-byte cache line of its own, since the vector kernels store the idle
// lanes too: two idle slots in one line made the two threads' padded
// blocks fight for it) and one slot per wall contact, so that no two
// contacts share a wall slot.

#include <slump/dem/contact_law.h>
#include <slump/dem/sweep_tasks.h>

#include <cstdint>
#include <vector>

namespace slump::dem
{
  /// A body as the solver sees it: its velocity and inverse mass in one
  /// 32-byte record (the slots of the 4,200-disk column take 134 kB).
  struct alignas(32) BodySlot
  {
    double vx, vy, w; // velocity and angular velocity
    double inv_mass;  // 1/m (0 for a wall)
  };

  using SlotVelocities = std::vector<BodySlot>;

  /// The rotational constants of a body slot (copied into its contacts).
  struct BodyLever
  {
    double lever; // R, from the centre to the contact point (0: wall)
    double spin;  // R / I: angular velocity change per unit r_t
  };

  /// Eight contacts, one lane each. The impulse acts on body j along n and
  /// on body i against it; n points from i to j, t = (n_y, -n_x).
  struct alignas(64) PackedBlock
  {
    // Offsets of the two body slots in doubles from the first slot
    // (4 x slot index).
    std::uint32_t at_i[8], at_j[8];
    double        nx[8], ny[8];
    double        li[8], lj[8];           // lever arms R_i, R_j (0: wall)
    double        si[8], sj[8];           // R / I of the bodies
    double        inv_wnn[8], inv_wtt[8]; // 1/W_nn, 1/W_tt
    double        offset[8];              // normal_offset(c_n, F_adh h, 1/W_nn)
    double        cohesion[8];            // F_adh h (0: not cohesive)
    double        mu[8];
    double        r_n[8], r_t[8]; // impulses, N s / m
  };

  /// A colour of one task of the sweep: contacts [begin, end) in blocks
  /// [first_block, end_block).
  struct ContactSegment
  {
    unsigned block, colour; // block: the task (sweep_tasks.h)
    unsigned begin, end;
    unsigned first_block, end_block;
  };

  /// The active contacts of one step, in sweep order.
  class ContactSet
  {
  public:
    std::vector<ContactSegment> segments; // in task order
    SweepTasks                  tasks;
    bool shifted_cone = false; // threshold mu (r_n + F_adh h)

    std::size_t size() const
    {
      return count;
    }

    /// Contact k's index in the contact graph.
    std::uint32_t pair(std::size_t k) const
    {
      return pairs[k];
    }

    /// The packed blocks (segments give their ranges).
    PackedBlock *blocks()
    {
      return storage.data();
    }
    const PackedBlock *blocks() const
    {
      return storage.data();
    }
    std::size_t n_blocks() const
    {
      return used_blocks;
    }

    /// Start a new step: no contacts, in the tasks of `tasks`; the idle
    /// lanes of task t will point at body slot idle_slot[t] (one per task,
    /// each alone in its cache line). graph: the identity of
    /// the contact graph the step's contacts come from
    /// (ContactGraph::identity; 0: none). Until the step's contacts depart
    /// from the last step's, pushed in the same order from the same graph,
    /// each contact is already in its lane with its constants and its
    /// impulses (the warm start): push_back then writes only what changes
    /// from one step to the next (normal, offset, cohesion, mu).
    void clear(bool                              shifted_cone,
               const SweepTasks                 &tasks,
               const std::vector<std::uint32_t> &idle_slot,
               std::uint64_t                     graph = 0);

    /// Open the segment of one colour of one task; the contacts pushed
    /// until end_segment() belong to it.
    void begin_segment(unsigned block, unsigned colour);
    void end_segment();

    /// Append one contact between slots i and j (levers: their BodyLever)
    /// with the inverse of the local Delassus matrix diag(W_nn, W_tt), the
    /// law's offset c_n, F_adh h and mu, and the warm-start impulses.
    void push_back(std::uint32_t    i,
                   std::uint32_t    j,
                   std::uint32_t    pair,
                   double           nx,
                   double           ny,
                   double           inv_w_nn,
                   double           inv_w_tt,
                   double           c_n,
                   double           cohesion,
                   double           mu,
                   double           r_n,
                   double           r_t,
                   const BodyLever &lever_i,
                   const BodyLever &lever_j);

    // The fields of contact k (in push order).
    std::uint32_t i(std::size_t k) const
    {
      return block(k).at_i[lane_of[k] % 8] / 4;
    }
    std::uint32_t j(std::size_t k) const
    {
      return block(k).at_j[lane_of[k] % 8] / 4;
    }
    double nx(std::size_t k) const
    {
      return block(k).nx[lane_of[k] % 8];
    }
    double ny(std::size_t k) const
    {
      return block(k).ny[lane_of[k] % 8];
    }
    double cohesion(std::size_t k) const
    {
      return block(k).cohesion[lane_of[k] % 8];
    }
    double mu(std::size_t k) const
    {
      return block(k).mu[lane_of[k] % 8];
    }
    double spin_i(std::size_t k) const
    {
      return block(k).si[lane_of[k] % 8];
    }
    double spin_j(std::size_t k) const
    {
      return block(k).sj[lane_of[k] % 8];
    }
    double r_n(std::size_t k) const
    {
      return block(k).r_n[lane_of[k] % 8];
    }
    double r_t(std::size_t k) const
    {
      return block(k).r_t[lane_of[k] % 8];
    }

    /// Zero the impulses of contact k in its lane (the warm start of the
    /// next step, should its lane be reused in place).
    void reset_impulses(std::size_t k)
    {
      PackedBlock &P        = storage[lane_of[k] / 8];
      P.r_n[lane_of[k] % 8] = P.r_t[lane_of[k] % 8] = 0.;
    }

  private:
    void               pad_block();  // idle lanes to the end of the block
    void               open_block(); // a new last block
    const PackedBlock &block(std::size_t k) const
    {
      return storage[lane_of[k] / 8];
    }
    // Blocks [0, used_blocks) are the step's; the storage only grows, so
    // that a step writes every lane once (no clearing pass).
    std::vector<PackedBlock> storage;
    std::size_t              used_blocks = 0;
    // Per contact: the index in the graph and 8 x block + lane; the first
    // count are the step's (the rest, the last step's, may be reused).
    std::vector<std::uint32_t> pairs, lane_of;
    std::size_t                count    = 0;
    std::size_t                previous = 0; // of the last step, reusable
    std::uint64_t              graph_id = 0;
    std::vector<std::uint32_t> idle;           // per task
    unsigned                   lanes_used = 8; // in the last block
  };

  inline void ContactSet::push_back(const std::uint32_t i,
                                    const std::uint32_t j,
                                    const std::uint32_t pair_,
                                    const double        nx,
                                    const double        ny,
                                    const double        inv_w_nn,
                                    const double        inv_w_tt,
                                    const double        c_n,
                                    const double        cohesion,
                                    const double        mu,
                                    const double        r_n,
                                    const double        r_t,
                                    const BodyLever    &lever_i,
                                    const BodyLever    &lever_j)
  {
    if (lanes_used == 8)
      open_block();
    PackedBlock        &P    = storage[used_blocks - 1];
    const unsigned      l    = lanes_used++;
    const std::uint32_t lane = std::uint32_t(8 * (used_blocks - 1) + l);
    P.nx[l]                  = nx;
    P.ny[l]                  = ny;
    P.offset[l]              = normal_offset(c_n, cohesion, inv_w_nn);
    P.cohesion[l]            = cohesion;
    P.mu[l]                  = mu;
    if (count < previous && pairs[count] == pair_ && lane_of[count] == lane)
      ++count; // the rest is in place since the last step
    else
    {
      previous = 0; // the lanes from here on are new
      if (count == pairs.size())
      {
        pairs.resize(2 * count + 64);
        lane_of.resize(2 * count + 64);
      }
      pairs[count]   = pair_;
      lane_of[count] = lane;
      ++count;
      P.at_i[l]    = 4 * i;
      P.at_j[l]    = 4 * j;
      P.li[l]      = lever_i.lever;
      P.lj[l]      = lever_j.lever;
      P.si[l]      = lever_i.spin;
      P.sj[l]      = lever_j.spin;
      P.inv_wnn[l] = inv_w_nn;
      P.inv_wtt[l] = inv_w_tt;
      P.r_n[l]     = r_n;
      P.r_t[l]     = r_t;
    }
    // The overflow colour may hold contacts that share a body: one per
    // block, so that they are solved one after the other.
    if (segments.back().colour == 63)
      pad_block();
  }
} // namespace slump::dem
