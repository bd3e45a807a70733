#include <slump/dem/contact_law.h>
#include <slump/dem/contact_set.h>

#include <stdexcept>

namespace slump::dem
{
  void ContactSet::clear(const bool                        cone,
                         const SweepTasks                 &sweep_tasks,
                         const std::vector<std::uint32_t> &idle_slot,
                         const std::uint64_t               graph)
  {
    if (idle_slot.size() != sweep_tasks.size())
      throw std::invalid_argument("ContactSet::clear: one idle slot per task "
                                  "needed");
    previous = graph != 0 && graph == graph_id ? count : 0;
    graph_id = graph;
    count    = 0;
    segments.clear();
    used_blocks  = 0;
    lanes_used   = 8;
    shifted_cone = cone;
    tasks        = sweep_tasks;
    idle         = idle_slot;
  }

  void ContactSet::begin_segment(const unsigned block, const unsigned colour)
  {
    const auto n = unsigned(size()), first = unsigned(used_blocks);
    segments.push_back({block, colour, n, n, first, first});
    lanes_used = 8; // the segment starts a block of its own
  }

  void ContactSet::open_block()
  {
    if (used_blocks == storage.size())
      storage.resize(storage.size() + storage.size() / 2 + 16);
    ++used_blocks;
    lanes_used = 0;
  }

  void ContactSet::pad_block()
  {
    if (lanes_used == 8)
      return;
    // The idle lanes of the last block: both bodies the idle slot, every
    // constant and impulse zero but 1/W = 1 (the check sweeps use W).
    PackedBlock        &P  = storage[used_blocks - 1];
    const std::uint32_t at = 4 * idle[segments.back().block];
    for (unsigned l = lanes_used; l < 8; ++l)
    {
      P.at_i[l] = P.at_j[l] = at;
      for (double *f : {P.nx,
                        P.ny,
                        P.li,
                        P.lj,
                        P.si,
                        P.sj,
                        P.offset,
                        P.cohesion,
                        P.mu,
                        P.r_n,
                        P.r_t})
        f[l] = 0.;
      P.inv_wnn[l] = P.inv_wtt[l] = 1.;
    }
    lanes_used = 8;
  }

  void ContactSet::end_segment()
  {
    pad_block();
    ContactSegment &s = segments.back();
    s.end             = unsigned(size());
    s.end_block       = unsigned(used_blocks);
    if (s.end == s.begin)
      segments.pop_back();
  }

} // namespace slump::dem
