#include <boost/crc.hpp>

#include <slump/common/byte_stream.h>
#include <slump/common/checkpoint_record.h>
#include <slump/common/errors.h>
#include <slump/common/summary_json.h>

#include <fstream>
#include <sstream>

namespace slump
{
  namespace
  {
    const char *type_name(const std::size_t index)
    {
      static const char *names[] = {"number", "count", "list", "bytes"};
      return index < 4 ? names[index] : "unknown";
    }

    std::string read_string(ByteReader &r)
    {
      std::string s;
      r.get(s);
      return s;
    }
  } // namespace

  CheckpointRecord::CheckpointRecord(const std::string  &magic,
                                     const std::uint32_t version)
      : magic(magic)
      , version(version)
  {
  }

  void CheckpointRecord::set(const std::string &name, const double value)
  {
    fields[name] = value;
  }

  void CheckpointRecord::set(const std::string &name, const std::uint64_t value)
  {
    fields[name] = value;
  }

  void CheckpointRecord::set(const std::string         &name,
                             const std::vector<double> &values)
  {
    fields[name] = values;
  }

  void CheckpointRecord::set_bytes(const std::string &name,
                                   const std::string &bytes)
  {
    fields[name] = bytes;
  }

  bool CheckpointRecord::has(const std::string &name) const
  {
    return fields.count(name) > 0;
  }

  template <typename T>
  const T &CheckpointRecord::get(const std::string &name) const
  {
    const auto        it = fields.find(name);
    const std::string where
      = "checkpoint" + (source.empty() ? "" : " '" + source + "'");
    if (it == fields.end())
      throw BadInput(where + " has no field '" + name
                     + "' (written by another version of this program?)");
    if (!std::holds_alternative<T>(it->second))
      throw BadInput(where + ": the field '" + name + "' is a "
                     + type_name(it->second.index()) + ", not a "
                     + type_name(Value(T()).index()));
    return std::get<T>(it->second);
  }

  double CheckpointRecord::real(const std::string &name) const
  {
    return get<double>(name);
  }

  std::uint64_t CheckpointRecord::count(const std::string &name) const
  {
    return get<std::uint64_t>(name);
  }

  const std::vector<double> &
  CheckpointRecord::reals(const std::string &name) const
  {
    return get<std::vector<double>>(name);
  }

  const std::string &CheckpointRecord::bytes(const std::string &name) const
  {
    return get<std::string>(name);
  }

  std::uint32_t CheckpointRecord::checksum(const std::string &bytes)
  {
    boost::crc_32_type crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
  }

  std::string CheckpointRecord::to_bytes() const
  {
    ByteWriter payload;
    payload.put(fingerprint.to_text());
    payload.put<std::uint64_t>(fields.size());
    for (const auto &[name, value] : fields)
    {
      payload.put(name);
      payload.put<std::uint8_t>(value.index());
      if (const auto *d = std::get_if<double>(&value))
        payload.put(*d);
      else if (const auto *n = std::get_if<std::uint64_t>(&value))
        payload.put(*n);
      else if (const auto *v = std::get_if<std::vector<double>>(&value))
        payload.put(*v);
      else
        payload.put(std::get<std::string>(value));
    }
    ByteWriter header;
    header.bytes = magic.substr(0, 8);
    header.bytes.resize(8, ' ');
    header.put(version);
    header.put<std::uint64_t>(payload.bytes.size());
    header.put(checksum(payload.bytes));
    return header.bytes + payload.bytes;
  }

  CheckpointRecord CheckpointRecord::from_bytes(const std::string  &bytes,
                                                const std::string  &source,
                                                const std::string  &magic,
                                                const std::uint32_t version)
  {
    const std::string what = "checkpoint '" + source + "'";
    if (bytes.size() < 8 || bytes.compare(0, 8, magic) != 0)
      throw BadInput(what + " is not a checkpoint of this program (no " + magic
                     + " header)");
    ByteReader r(bytes, 8, source);
    const auto v = r.get<std::uint32_t>();
    if (v != version)
      throw BadInput(what + " has format version " + std::to_string(v)
                     + ", this program reads version "
                     + std::to_string(version));
    const auto length = r.get<std::uint64_t>();
    const auto crc    = r.get<std::uint32_t>();
    if (bytes.size() - r.pos != length)
      throw BadInput(
        what + " is truncated: " + std::to_string(bytes.size() - r.pos)
        + " bytes of data, the header announces " + std::to_string(length));
    if (checksum(bytes.substr(r.pos)) != crc)
      throw BadInput(what
                     + " is corrupt: its data do not match their checksum");

    CheckpointRecord record(magic, version);
    record.source      = source;
    record.fingerprint = Fingerprint::from_text(read_string(r));
    const auto n       = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k)
    {
      const std::string name = read_string(r);
      switch (r.get<std::uint8_t>())
      {
        case 0:
          record.fields[name] = r.get<double>();
          break;
        case 1:
          record.fields[name] = r.get<std::uint64_t>();
          break;
        case 2:
        {
          std::vector<double> values;
          r.get(values);
          record.fields[name] = values;
          break;
        }
        case 3:
          record.fields[name] = read_string(r);
          break;
        default:
          r.corrupt("the field '" + name + "' has an unknown type");
      }
    }
    if (r.pos != bytes.size())
      r.corrupt("trailing bytes");
    return record;
  }

  void CheckpointRecord::write(const std::string &file_name) const
  {
    try
    {
      write_file_atomically(file_name, to_bytes());
    }
    catch (const std::exception &e)
    {
      throw RunFailure("cannot write the checkpoint '" + file_name
                       + "': " + e.what());
    }
  }

  CheckpointRecord CheckpointRecord::read(const std::string  &file_name,
                                          const std::string  &magic,
                                          const std::uint32_t version)
  {
    std::ifstream f(file_name, std::ios::binary);
    if (!f)
      throw BadInput("cannot open the checkpoint '" + file_name + "'");
    std::ostringstream s;
    s << f.rdbuf();
    return from_bytes(s.str(), file_name, magic, version);
  }
} // namespace slump
