#pragma once

// The fingerprint of a run's input: the entries that define its physics and
// its discretisation, as (entry path, value) pairs in a fixed order. Every
// resumable state (a checkpoint, a prepared discrete column) carries the
// fingerprint of the input that made it, and a run that would continue from
// it compares that fingerprint with its own: a state made with other
// parameters is refused (exit code 2) with the entries that differ, their
// old and new values, unless the run names those entries in
// "Checkpoint/Allow changed entries" (ResumePolicy).

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace slump
{
  class Fingerprint
  {
  public:
    struct Entry
    {
      std::string path; // "Section/Subsection/Entry"
      std::string value;
    };

    struct Difference
    {
      std::string path;
      std::string saved;   // "(absent)" when the saved state lacks it
      std::string current; // "(absent)" when this input lacks it
    };

    /// Every entry of @p prm (all subsections) except the excluded ones: an
    /// excluded item ending in '/' is a whole subsection ("Output/"),
    /// otherwise one entry ("Case name", "Output/Directory").
    static Fingerprint of(const dealii::ParameterHandler &prm,
                          const std::vector<std::string> &excluded);

    void add(const std::string &path, const std::string &value);
    /// The shortest decimal text that reads back as @p value.
    void add(const std::string &path, double value);

    const std::vector<Entry> &entries() const
    {
      return list;
    }

    /// The entries whose values differ (numbers compared as numbers, so
    /// that "0.1" and "0.10" agree), in the order of this fingerprint, then
    /// those only @p current has.
    std::vector<Difference> differences(const Fingerprint &current) const;

    /// One "path = value" line per entry, and back.
    std::string        to_text() const;
    static Fingerprint from_text(const std::string &text);

  private:
    std::vector<Entry> list;
  };

  /// "Checkpoint/Allow changed entries": the entries that may differ
  /// between a saved state and the run that resumes from it.
  struct ResumePolicy
  {
    std::vector<std::string> allowed;

    /// Declares "Allow changed entries" in the current subsection.
    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(const dealii::ParameterHandler &prm);

    /// Whether @p path may change: it is listed whole, or a listed item is
    /// its end after a '/' ("End time" allows "Time stepping/End time").
    bool allows(const std::string &path) const;

    /// Throws BadInput unless every difference between @p saved and
    /// @p current is allowed. The message starts with @p what (e.g.
    /// "Checkpoint: 'out/checkpoint' was written"), lists each entry with
    /// its value there and here, and ends with @p remedy.
    void check(const Fingerprint &saved,
               const Fingerprint &current,
               const std::string &what,
               const std::string &remedy) const;
  };
} // namespace slump
