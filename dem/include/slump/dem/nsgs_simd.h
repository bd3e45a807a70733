#pragma once

// The NSGS kernel vectorised over eight contacts of one colour with AVX-512.
//
// Two layouts share one eight-contact update (update_eight): the ContactSet
// in place (sweep_range_simd: fourteen arrays, the last 1-7 contacts of a
// colour left to the scalar kernel), used until the first convergence
// check of a step, and, for a step that has not converged by then, a
// packed copy of the step's contacts (sweep_blocks_simd): blocks of eight
// (one lane per contact), each block holding all the fields of its eight
// contacts side by side (PackedBlock, 1 kB), so that the loop needs a
// single pointer, every field is one aligned 512-bit load at a fixed
// displacement, and no index arithmetic or register spill remains. Each
// colour segment is padded to whole blocks with idle lanes (all constants
// zero: the local solve returns r = 0 and leaves the idle body slot
// unchanged), so no scalar tail is left either. The bodies of a block are
// reached through 32-byte slots (BodySlot): one aligned 256-bit load and
// store per body and a transpose in registers, no gathers or scatters; the
// contacts of a colour share no body, so the lanes never collide.
//
// It is compiled for AVX-512 with a target pragma and chosen at run time
// when the processor has it (simd_available()), so the build itself stays
// portable (no -march=native). The arithmetic is the scalar kernel's; the
// compiler contracts it into fused multiply-adds in its own way and the
// Quad sums are reduced in another order, so the last bits of a run differ
// between the two kernels (each is deterministic). SLUMP_DEM_SCALAR=1 in
// the environment forces the scalar kernel.

#include <slump/dem/nsgs.h>

#include <cstdint>
#include <vector>

namespace slump::dem
{
  /// True when the AVX-512 kernel can run here (and is not disabled).
  bool simd_available();

  /// Use the AVX-512 kernel where available (true, the default) or always
  /// the scalar one (false; for benchmarks and tests).
  void enable_simd(bool on);

  /// Sums of the Quad criterion over a check sweep (nsgs.h), one set per
  /// block of the sweep.
  struct QuadSums
  {
    double n_active = 0., dv2 = 0., dv2rr = 0., wr2 = 0., wrr = 0., dvr = 0.;
    void   add(const QuadSums &o)
    {
      n_active += o.n_active;
      dv2 += o.dv2;
      dv2rr += o.dv2rr;
      wr2 += o.wr2;
      wrr += o.wrr;
      dvr += o.dvr;
    }
  };

  /// Eight contacts, one lane each, every field of ContactSet the kernel
  /// reads (see ContactSet for their meaning). at_i, at_j: the offsets of
  /// the two body slots in doubles from the first slot (4 x slot index).
  struct alignas(64) PackedBlock
  {
    std::uint32_t at_i[8], at_j[8];
    double        nx[8], ny[8], li[8], lj[8], si[8], sj[8];
    double        inv_wnn[8], inv_wtt[8], shifted[8], cohesion[8], mu[8];
    double        wnn[8], wtt[8];
    double        r_n[8], r_t[8];
  };

  /// The packed copy of a ContactSet for the AVX-512 kernel: the segments
  /// below the overflow colour, each padded to whole blocks.
  class PackedContacts
  {
  public:
    /// Pack the contacts of c (its current impulses included). An idle
    /// lane of a segment of block b points at the body slot idle_slot[b],
    /// which must hold zero velocity and zero inverse mass.
    void pack(const ContactSet &c, const std::uint32_t idle_slot[3]);

    /// Copy the impulses of the packed lanes back to c.
    void unpack_impulses(ContactSet &c) const;

    /// Blocks [first(s), end(s)) hold segment s of the ContactSet (empty
    /// for the overflow colour, which the scalar kernel sweeps).
    unsigned first(unsigned s) const
    {
      return segment_blocks[s];
    }
    unsigned end(unsigned s) const
    {
      return segment_blocks[s + 1];
    }
    PackedBlock *data()
    {
      return blocks.data();
    }

  private:
    static constexpr std::uint32_t idle = ~std::uint32_t(0);
    std::vector<PackedBlock>       blocks;
    std::vector<std::uint32_t> segment_blocks; // first block of each segment
    std::vector<std::uint32_t> lane_contact;   // contact of a lane, or idle
  };

  /// Sweep the contacts [begin, begin + 8 m) of one colour of c in place
  /// (the m whole groups of eight; the caller sweeps the rest), the bodies'
  /// slots at body; adds the Quad sums of a check sweep to sums. Used before
  /// the packed copy pays (see NsgsSolver).
  template <bool check, bool relax>
  void sweep_range_simd(ContactSet &c,
                        BodySlot   *body,
                        unsigned    begin,
                        unsigned    end,
                        double      omega,
                        QuadSums   &sums);

  /// Sweep the blocks [first, end) of one colour, the bodies' slots at body;
  /// adds the Quad sums of a check sweep to sums.
  template <bool check, bool relax>
  void sweep_blocks_simd(PackedBlock *blocks,
                         unsigned     first,
                         unsigned     end,
                         BodySlot    *body,
                         double       omega,
                         bool         shifted_cone,
                         QuadSums    &sums);
} // namespace slump::dem
