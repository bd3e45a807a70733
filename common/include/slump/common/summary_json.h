#pragma once

// summary.json of a run: a flat JSON object of the run's figures (numbers,
// integers, booleans, strings and null), written atomically (to a temporary
// file renamed over the target) so that an interrupted write never destroys
// an earlier summary.

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace slump
{
  class Summary
  {
  public:
    using Value
      = std::variant<std::nullptr_t, bool, long long, double, std::string>;

    void set(const std::string &key, double value);
    void set(const std::string &key, int value);
    void set(const std::string &key, long long value);
    void set(const std::string &key, unsigned long value);
    void set(const std::string &key, bool value);
    void set(const std::string &key, const std::string &value);
    void set(const std::string &key, const char *value);
    /// null when the optional is empty (e.g. a rupture angle not measured).
    void set(const std::string &key, const std::optional<double> &value);

    /// Add (or replace) every figure of @p other, in its order.
    void append(const Summary &other);

    /// The JSON text (keys in insertion order; non-finite numbers as null).
    std::string to_json() const;

    /// Write to `path` atomically.
    void write(const std::string &path) const;

  private:
    std::vector<std::pair<std::string, Value>> entries;
    void set_value(const std::string &key, Value value);
  };

  /// Write `text` to `path` through a temporary file and a rename.
  void write_file_atomically(const std::string &path, const std::string &text);

} // namespace slump
