// Checkpoint of a Simulation: the field "simulation" of a
// slump::CheckpointRecord (magic "SLUMPDEM", format version
// Simulation::checkpoint_version, a CRC-32 of the data; see
// common/checkpoint_record.h). The field holds everything a step reads that
// is not recomputed from it: time and step, the disks, the walls, the rough
// contact list in its sweep order with the impulses of the last step (warm
// start), the cohesion flags, the generator state and the rebuild
// bookkeeping. A restart from it therefore continues the uninterrupted
// trajectory bit for bit.

#include <slump/common/byte_stream.h>
#include <slump/common/checkpoint_record.h>
#include <slump/common/errors.h>

#include <slump/dem/simulation.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace slump::dem
{
  namespace
  {
    using Writer = slump::ByteWriter;
    using Reader = slump::ByteReader;

    template <typename IO> void disks_io(IO &io, Disks &d)
    {
      for (auto *v : d.fields())
      {
        if constexpr (std::is_same_v<IO, Writer>)
          io.put(*v);
        else
          io.get(*v);
      }
    }
  } // namespace

  void Simulation::write_checkpoint(slump::CheckpointRecord &record) const
  {
    Writer w;
    w.put(current_time);
    w.put(n_steps);
    w.put<std::uint8_t>(cohesion_on);
    w.put<std::uint8_t>(rebuild_needed);
    w.put(steps_since_rebuild);
    w.put(rebuild_alert);
    w.put(rebuild_rough);
    w.put(max_move2);
    w.put(x_rebuild);
    w.put(y_rebuild);
    w.put(rng.state);
    Disks d = sys.disks;
    disks_io(w, d);
    w.put<std::uint64_t>(sys.walls.size());
    for (const auto &wall : sys.walls)
    {
      w.put<std::uint8_t>(std::uint8_t(wall.kind));
      for (double v : {wall.px,
                       wall.py,
                       wall.qx,
                       wall.qy,
                       wall.nx,
                       wall.ny,
                       wall.vx,
                       wall.vy,
                       wall.radius})
        w.put(v);
      w.put<std::uint8_t>(wall.active);
      w.put<std::uint8_t>(wall.cohesive);
      w.put(wall.name);
    }
    const auto &g = contact_graph;
    w.put(g.a);
    w.put(g.b);
    w.put(g.wall);
    w.put(g.r_n);
    w.put(g.r_t);
    w.put(g.cohesive);
    w.put(g.adhesion);
    w.put(g.wnn);
    w.put(g.wtt);
    w.put(g.inv_wnn);
    w.put(g.inv_wtt);
    w.put(g.slot_of);
    w.put(g.segments);
    w.put(g.tasks.strips);
    w.put(g.n_colours);
    w.put(stats);
    record.set_bytes("simulation", w.bytes);
  }

  void Simulation::write_checkpoint(const std::string         &file_name,
                                    const std::vector<double> &extra) const
  {
    slump::CheckpointRecord record(checkpoint_magic, checkpoint_version);
    write_checkpoint(record);
    record.set("extra", extra);
    record.write(file_name);
  }

  std::vector<double> Simulation::read_checkpoint(const std::string &file_name)
  {
    const auto record = slump::CheckpointRecord::read(file_name,
                                                      checkpoint_magic,
                                                      checkpoint_version);
    read_checkpoint(record, file_name);
    return record.has("extra") ? record.reals("extra") : std::vector<double>();
  }

  void Simulation::read_checkpoint(const slump::CheckpointRecord &record,
                                   const std::string             &file_name)
  {
    const std::string &bytes = record.bytes("simulation");
    Reader             r{bytes, 0, file_name};
    current_time        = r.get<double>();
    n_steps             = r.get<std::uint64_t>();
    cohesion_on         = r.get<std::uint8_t>();
    rebuild_needed      = r.get<std::uint8_t>();
    steps_since_rebuild = r.get<unsigned>();
    rebuild_alert       = r.get<double>();
    rebuild_rough       = r.get<double>();
    max_move2           = r.get<double>();
    r.get(x_rebuild);
    r.get(y_rebuild);
    rng.state = r.get<decltype(rng.state)>();
    disks_io(r, sys.disks);
    sys.walls.resize(r.get<std::uint64_t>());
    for (auto &wall : sys.walls)
    {
      const auto kind = r.get<std::uint8_t>();
      if (kind > std::uint8_t(Wall::Kind::disk))
        throw std::runtime_error("checkpoint '" + file_name
                                 + "': unknown wall kind");
      wall.kind = Wall::Kind(kind);
      for (double *v : {&wall.px,
                        &wall.py,
                        &wall.qx,
                        &wall.qy,
                        &wall.nx,
                        &wall.ny,
                        &wall.vx,
                        &wall.vy,
                        &wall.radius})
        *v = r.get<double>();
      wall.active   = r.get<std::uint8_t>();
      wall.cohesive = r.get<std::uint8_t>();
      r.get(wall.name);
    }
    auto &g = contact_graph;
    r.get(g.a);
    r.get(g.b);
    r.get(g.wall);
    r.get(g.r_n);
    r.get(g.r_t);
    r.get(g.cohesive);
    r.get(g.adhesion);
    r.get(g.wnn);
    r.get(g.wtt);
    r.get(g.inv_wnn);
    r.get(g.inv_wtt);
    r.get(g.slot_of);
    r.get(g.segments);
    g.renew_identity(); // a list of its own: the next step's contacts
    contact_set    = ContactSet(); // are assembled anew
    g.tasks.strips = r.get<unsigned>();
    r.get(g.n_colours);
    stats = r.get<RunStatistics>();
    if (r.pos != bytes.size())
      throw slump::BadInput("checkpoint '" + file_name
                            + "' is corrupt: trailing bytes");
    const std::size_t n = sys.disks.size();
    for (auto *v : sys.disks.fields())
      if (v->size() != n)
        throw slump::BadInput("checkpoint '" + file_name
                              + "' is corrupt: disk arrays differ in size");
    // The contact list must refer to existing disks and walls.
    const std::size_t np = g.a.size();
    bool              ok = g.slot_of.size() == (np ? n : g.slot_of.size());
    for (auto *v :
         {&g.r_n, &g.r_t, &g.adhesion, &g.wnn, &g.wtt, &g.inv_wnn, &g.inv_wtt})
      ok = ok && v->size() == np;
    ok = ok && g.b.size() == np && g.wall.size() == np
         && g.cohesive.size() == np;
    for (std::size_t p = 0; ok && p < np; ++p)
      ok = g.a[p] < n && g.b[p] < (g.wall[p] ? sys.walls.size() : n);
    for (const auto &seg : g.segments)
      ok = ok && seg.begin <= seg.end && seg.end <= np
           && seg.block < g.tasks.size();
    ok = ok && g.tasks.strips >= 2 && g.tasks.strips <= 64
         && (g.n_colours.empty() || g.n_colours.size() == g.tasks.size());
    for (const auto s : g.slot_of)
      ok = ok && s < n;
    if (!ok)
      throw slump::BadInput("checkpoint '" + file_name
                            + "' is corrupt: its contact list does not "
                              "match its disks and walls");
    diagnostics = StepDiagnostics();
  }
} // namespace slump::dem
