#pragma once

// Parameter files: parsing one into a ParameterHandler with one-line error
// messages that name the file, the line and the entry (includes followed),
// the location of every entry set, entries that were removed (named with
// their replacement), and the printed list of every entry.

#include <deal.II/base/parameter_handler.h>

#include <slump/common/errors.h>

#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace slump
{
  /// Entries a program no longer reads (path "Section/Entry"), each with
  /// what to write instead ("Material model/mu(I)/Static friction").
  using RemovedEntries = std::map<std::string, std::string>;

  /// Check that @p file_name is a readable regular file and that its
  /// includes (followed as parse_parameter_file() follows them) form no
  /// cycle: throws BadInput ("FILE:LINE: include of 'NAME' ...") for a
  /// file that includes itself, directly or through others.
  void check_parameter_file(const std::string &file_name);

  /// Parse `file_name` into prm (after check_parameter_file()). Throws BadInput
  /// with a one-line message
  /// ("FILE:LINE: ...") for a missing file, an undeclared entry, a value of
  /// the wrong type or a malformed line, and for an entry of @p removed
  /// (naming its replacement). Entries not in the file keep their defaults.
  void parse_parameter_file(dealii::ParameterHandler &prm,
                            const std::string        &file_name,
                            const RemovedEntries     &removed = {});

  /// "FILE:LINE" of the `set` line that gave the entry `path` ("Section/
  /// Subsection/Entry") its value in the files read by the last
  /// parse_parameter_file() (includes followed; the last `set` wins, as in
  /// ParameterHandler), or "" when the entry kept its default. A BadInput
  /// thrown after parsing whose message starts with such a path ("Output/
  /// Directory: must not be empty") is reported by run_program() with this
  /// location in front, like the parse errors.
  std::string entry_location(const std::string &path);

  /// `message` with "FILE:LINE: " in front when it starts with the path of
  /// an entry set in the parsed file (the longest such path), else as is.
  std::string locate_entry_message(const std::string &message);

  /// Every entry of @p prm with its value, as ("Section/Entry", value)
  /// pairs in the order ParameterHandler prints them.
  std::vector<std::pair<std::string, std::string>>
  entries_of(const dealii::ParameterHandler &prm);

  /// The same pairs read from a parameter file's text in deal.II's short
  /// form ("subsection", "set ENTRY = VALUE", "end"; e.g. original.prm).
  std::vector<std::pair<std::string, std::string>>
  entries_of_text(const std::string &text);

  /// Write all parameters with their defaults and documentation in `format`:
  /// prm, json, xml, markdown (deal.II's ShortPRM without docs for
  /// "short"), or latex.
  void print_parameters(const dealii::ParameterHandler &prm,
                        const std::string              &format,
                        std::ostream                   &out);

} // namespace slump
