// Binary checkpoint of a Simulation. Layout: the 8 bytes "SLUMPDEM", a
// uint32 format version, a uint64 payload length, the payload. The payload
// holds everything a step reads that is not recomputed from it: time and
// step, the disks, the walls, the rough contact list in its sweep order with
// the impulses of the last step (warm start), the cohesion flags, the
// generator state and the rebuild bookkeeping. A restart from it therefore
// continues the uninterrupted trajectory bit for bit.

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
    constexpr char magic[8] = {'S', 'L', 'U', 'M', 'P', 'D', 'E', 'M'};

    struct Writer
    {
      std::string                bytes;
      template <typename T> void put(const T &v)
      {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes.append(reinterpret_cast<const char *>(&v), sizeof(T));
      }
      template <typename T> void put(const std::vector<T> &v)
      {
        put<std::uint64_t>(v.size());
        bytes.append(reinterpret_cast<const char *>(v.data()),
                     v.size() * sizeof(T));
      }
      void put(const std::string &s)
      {
        put<std::uint64_t>(s.size());
        bytes.append(s);
      }
    };

    struct Reader
    {
      const std::string &bytes;
      std::size_t        pos = 0;
      const std::string &file;
      void               need(std::size_t n) const
      {
        if (pos + n > bytes.size())
          throw std::runtime_error("checkpoint '" + file
                                   + "' is truncated or corrupt (record at "
                                     "byte "
                                   + std::to_string(pos)
                                   + " runs past the end)");
      }
      template <typename T> T get()
      {
        need(sizeof(T));
        T v;
        std::memcpy(&v, bytes.data() + pos, sizeof(T));
        pos += sizeof(T);
        return v;
      }
      template <typename T> void get(std::vector<T> &v)
      {
        const auto n = get<std::uint64_t>();
        need(n * sizeof(T));
        v.resize(n);
        std::memcpy(v.data(), bytes.data() + pos, n * sizeof(T));
        pos += n * sizeof(T);
      }
      void get(std::string &s)
      {
        const auto n = get<std::uint64_t>();
        need(n);
        s.assign(bytes.data() + pos, n);
        pos += n;
      }
    };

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

  void Simulation::write_checkpoint(const std::string         &file_name,
                                    const std::vector<double> &extra) const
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
    for (unsigned k = 0; k < 3; ++k)
      w.put(g.n_colours[k]);
    w.put(stats);
    w.put(extra);

    std::string out(magic, 8);
    Writer      header;
    header.put(checkpoint_version);
    header.put<std::uint64_t>(w.bytes.size());
    out += header.bytes + w.bytes;
    // Through a temporary file: an interrupted write leaves the old one.
    const std::string tmp = file_name + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f.write(out.data(), std::streamsize(out.size()));
      if (!f)
        throw std::runtime_error("cannot write checkpoint '" + tmp + "'");
    }
    if (std::rename(tmp.c_str(), file_name.c_str()) != 0)
      throw std::runtime_error("cannot rename checkpoint '" + tmp + "' to '"
                               + file_name + "'");
  }

  std::vector<double> Simulation::read_checkpoint(const std::string &file_name)
  {
    std::ifstream f(file_name, std::ios::binary);
    if (!f)
      throw std::runtime_error("cannot open checkpoint '" + file_name + "'");
    std::stringstream buffer;
    buffer << f.rdbuf();
    const std::string bytes = buffer.str();
    if (bytes.size() < 8 || std::memcmp(bytes.data(), magic, 8) != 0)
      throw std::runtime_error("checkpoint '" + file_name
                               + "' is not a slump-dem checkpoint (no "
                                 "SLUMPDEM header)");
    Reader     r{bytes, 8, file_name};
    const auto version = r.get<std::uint32_t>();
    if (version != checkpoint_version)
      throw std::runtime_error(
        "checkpoint '" + file_name + "' has format version "
        + std::to_string(version) + ", this slump-dem reads version "
        + std::to_string(checkpoint_version));
    const auto length = r.get<std::uint64_t>();
    if (bytes.size() - r.pos != length)
      throw std::runtime_error("checkpoint '" + file_name
                               + "' is truncated or corrupt: "
                               + std::to_string(bytes.size() - r.pos)
                               + " bytes of data, the header "
                                 "announces "
                               + std::to_string(length));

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
    for (unsigned k = 0; k < 3; ++k)
      g.n_colours[k] = r.get<unsigned>();
    stats = r.get<RunStatistics>();
    std::vector<double> extra;
    r.get(extra);
    if (r.pos != bytes.size())
      throw std::runtime_error("checkpoint '" + file_name
                               + "' is corrupt: trailing bytes");
    const std::size_t n = sys.disks.size();
    for (auto *v : sys.disks.fields())
      if (v->size() != n)
        throw std::runtime_error("checkpoint '" + file_name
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
      ok = ok && seg.begin <= seg.end && seg.end <= np && seg.block < 3;
    for (const auto s : g.slot_of)
      ok = ok && s < n;
    if (!ok)
      throw std::runtime_error("checkpoint '" + file_name
                               + "' is corrupt: its contact list does not "
                                 "match its disks and walls");
    diagnostics = StepDiagnostics();
    return extra;
  }
} // namespace slump::dem
