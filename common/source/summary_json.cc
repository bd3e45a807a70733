#include <slump/common/summary_json.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace slump
{
  void Summary::set_value(const std::string &key, Value value)
  {
    for (auto &entry : entries)
      if (entry.first == key)
      {
        entry.second = std::move(value);
        return;
      }
    entries.emplace_back(key, std::move(value));
  }

  void Summary::append(const Summary &other)
  {
    for (const auto &[key, value] : other.entries)
      set_value(key, value);
  }

  void Summary::set(const std::string &key, double value)
  {
    set_value(key, value);
  }
  void Summary::set(const std::string &key, int value)
  {
    set_value(key, static_cast<long long>(value));
  }
  void Summary::set(const std::string &key, long long value)
  {
    set_value(key, value);
  }
  void Summary::set(const std::string &key, unsigned long value)
  {
    set_value(key, static_cast<long long>(value));
  }
  void Summary::set(const std::string &key, bool value)
  {
    set_value(key, value);
  }
  void Summary::set(const std::string &key, const std::string &value)
  {
    set_value(key, value);
  }
  void Summary::set(const std::string &key, const char *value)
  {
    set_value(key, std::string(value));
  }
  void Summary::set(const std::string &key, const std::optional<double> &value)
  {
    if (value)
      set_value(key, *value);
    else
      set_value(key, nullptr);
  }

  namespace
  {
    // JSON string literal of s (quotes and escapes).
    std::string json_quote(const std::string &s)
    {
      std::ostringstream out;
      out << '"';
      for (const char c : s)
        switch (c)
        {
          case '"':
            out << "\\\"";
            break;
          case '\\':
            out << "\\\\";
            break;
          case '\n':
            out << "\\n";
            break;
          case '\t':
            out << "\\t";
            break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              out << "\\u" << std::hex << std::setw(4) << std::setfill('0')
                  << static_cast<int>(c) << std::dec;
            else
              out << c;
        }
      out << '"';
      return out.str();
    }
  } // namespace

  std::string Summary::to_json() const
  {
    std::ostringstream out;
    out << "{\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
    {
      out << "  " << json_quote(entries[i].first) << ": ";
      const Value &v = entries[i].second;
      if (std::holds_alternative<std::nullptr_t>(v))
        out << "null";
      else if (const bool *b = std::get_if<bool>(&v))
        out << (*b ? "true" : "false");
      else if (const long long *n = std::get_if<long long>(&v))
        out << *n;
      else if (const double *x = std::get_if<double>(&v))
      {
        if (std::isfinite(*x))
          out << std::setprecision(12) << *x;
        else
          out << "null";
      }
      else
        out << json_quote(std::get<std::string>(v));
      out << (i + 1 < entries.size() ? ",\n" : "\n");
    }
    out << "}\n";
    return out.str();
  }

  void Summary::write(const std::string &path) const
  {
    write_file_atomically(path, to_json());
  }

  void write_file_atomically(const std::string &path, const std::string &text)
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw std::runtime_error("cannot write " + tmp);
      out << text;
      out.flush();
      if (!out)
        throw std::runtime_error("cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
} // namespace slump
