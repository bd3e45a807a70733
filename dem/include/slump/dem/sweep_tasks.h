#pragma once

// The tasks of an NSGS sweep and their phases.
//
// The disks are split into `strips` strips (ContactGraph::rebuild) and the
// contacts into tasks: the interior of strip k (both bodies in it, or a
// disk of it and a wall), the interface between strips k and k + 1, and a
// remainder (contacts between strips further apart, none for strips wider
// than a contact). A sweep visits them in four phases:
//   0: the interiors,
//   1: the interfaces between k and k + 1 for even k,
//   2: those for odd k,
//   3: the remainder.
// The tasks of one phase share no body (two interiors touch different
// strips; the interfaces 0-1 and 2-3 do too), so they may be swept in any
// order, or at once by several threads, with the same result bit for bit;
// the phases follow one another. The task order (interiors 0, 1, ..., the
// even interfaces, the odd ones, the remainder) numbers the tasks; the
// colour orders of the step are drawn in it and the Quad sums combined in
// it.

namespace slump::dem
{
  struct SweepTasks
  {
    unsigned strips = 2; // >= 2

    static constexpr unsigned n_phases = 4;

    unsigned size() const
    {
      return 2 * strips;
    }
    /// The task of the contacts inside strip k.
    unsigned interior(const unsigned k) const
    {
      return k;
    }
    /// The task of the contacts between strips k and k + 1.
    unsigned interface(const unsigned k) const
    {
      return strips + (k % 2 == 0 ? k / 2 : strips / 2 + k / 2);
    }
    /// The task of the contacts between strips further apart.
    unsigned remainder() const
    {
      return 2 * strips - 1;
    }
    /// The task of a contact between a body of strip a and one of strip b.
    unsigned of(const unsigned a, const unsigned b) const
    {
      if (a == b)
        return interior(a);
      const unsigned low = a < b ? a : b, high = a < b ? b : a;
      return high == low + 1 ? interface(low) : remainder();
    }
    /// Phase p is the tasks [phase_begin(p), phase_begin(p + 1)).
    unsigned phase_begin(const unsigned p) const
    {
      const unsigned begin[n_phases + 1]
        = {0, strips, strips + strips / 2, 2 * strips - 1, 2 * strips};
      return begin[p];
    }
  };
} // namespace slump::dem
