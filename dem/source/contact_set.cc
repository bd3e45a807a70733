#include <slump/dem/contact_law.h>
#include <slump/dem/contact_set.h>

namespace slump::dem
{
  void ContactSet::clear(const bool cone, const std::uint32_t idle_slot[3])
  {
    segments.clear();
    pair.clear();
    lane_of.clear();
    used_blocks  = 0;
    lanes_used   = 8;
    shifted_cone = cone;
    for (unsigned b = 0; b < 3; ++b)
      idle[b] = idle_slot[b];
  }

  void ContactSet::begin_segment(const unsigned block, const unsigned colour)
  {
    const auto n = unsigned(size()), first = unsigned(used_blocks);
    segments.push_back({block, colour, n, n, first, first});
    lanes_used = 8; // the segment starts a block of its own
  }

  void ContactSet::pad_block()
  {
    if (lanes_used == 8)
      return;
    // The idle lanes of the last block: both bodies the idle slot, every
    // constant and impulse zero.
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
                        P.inv_wnn,
                        P.inv_wtt,
                        P.offset,
                        P.cohesion,
                        P.mu,
                        P.wnn,
                        P.wtt,
                        P.r_n,
                        P.r_t})
        f[l] = 0.;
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

  void ContactSet::push_back(const std::uint32_t i,
                             const std::uint32_t j,
                             const std::uint32_t pair_,
                             const double        nx,
                             const double        ny,
                             const double        w_nn,
                             const double        w_tt,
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
    {
      if (used_blocks == storage.size())
        storage.resize(storage.size() + storage.size() / 2 + 16);
      ++used_blocks;
      lanes_used = 0;
    }
    PackedBlock   &P = storage[used_blocks - 1];
    const unsigned l = lanes_used++;
    P.at_i[l]        = 4 * i;
    P.at_j[l]        = 4 * j;
    P.nx[l]          = nx;
    P.ny[l]          = ny;
    P.li[l]          = lever_i.lever;
    P.lj[l]          = lever_j.lever;
    P.si[l]          = lever_i.spin;
    P.sj[l]          = lever_j.spin;
    P.inv_wnn[l]     = inv_w_nn;
    P.inv_wtt[l]     = inv_w_tt;
    P.offset[l]      = normal_offset(c_n, cohesion, inv_w_nn);
    P.cohesion[l]    = cohesion;
    P.mu[l]          = mu;
    P.wnn[l]         = w_nn;
    P.wtt[l]         = w_tt;
    P.r_n[l]         = r_n;
    P.r_t[l]         = r_t;
    lane_of.push_back(std::uint32_t(8 * (used_blocks - 1) + l));
    pair.push_back(pair_);
    // The overflow colour may hold contacts that share a body: one per
    // block, so that they are solved one after the other.
    if (segments.back().colour == 63)
      pad_block();
  }
} // namespace slump::dem
