#pragma once

// Binary serialisation of plain data into a byte string and back, for the
// checkpoint records of both solvers: values of trivially copyable types,
// vectors of them and strings (each vector and string preceded by its
// length). Reading checks every length against what is left, so that a
// damaged record gives slump::BadInput naming its source, never a read past
// the end or an allocation of a corrupt size.

#include <slump/common/errors.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace slump
{
  struct ByteWriter
  {
    std::string bytes;

    template <typename T> void put(const T &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      bytes.append(reinterpret_cast<const char *>(&v), sizeof(T));
    }
    template <typename T> void put(const std::vector<T> &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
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

  struct ByteReader
  {
    /// Read @p bytes from @p position; @p source names them in messages.
    ByteReader(const std::string &bytes,
               const std::size_t  position,
               const std::string &source)
        : bytes(bytes)
        , pos(position)
        , source(source)
    {
    }

    const std::string &bytes;
    std::size_t        pos;
    const std::string &source;

    [[noreturn]] void corrupt(const std::string &what) const
    {
      throw BadInput("checkpoint '" + source + "' is corrupt: " + what);
    }
    /// @p count items of @p size bytes must be left.
    void need(const std::uint64_t count, const std::size_t size = 1) const
    {
      if (count > (bytes.size() - pos) / size)
        corrupt("a field at byte " + std::to_string(pos)
                + " runs past the end");
    }
    template <typename T> T get()
    {
      static_assert(std::is_trivially_copyable_v<T>);
      need(1, sizeof(T));
      T v;
      std::memcpy(&v, bytes.data() + pos, sizeof(T));
      pos += sizeof(T);
      return v;
    }
    template <typename T> void get(std::vector<T> &v)
    {
      const auto n = get<std::uint64_t>();
      need(n, sizeof(T));
      v.resize(n);
      if (n > 0)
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
} // namespace slump
