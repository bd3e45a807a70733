#include <slump/common/application.h>
#include <slump/common/parameter_file.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

namespace slump
{
  namespace
  {
    // Entry path -> "FILE:LINE" of the set line that gave it its value.
    std::map<std::string, std::string> &entry_locations()
    {
      static std::map<std::string, std::string> locations;
      return locations;
    }

    std::string trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r");
      if (b == std::string::npos)
        return "";
      return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
    }

    // An include's file: as written, then next to the including file.
    std::string include_path(const std::string &name,
                             const std::string &including_file)
    {
      if (std::ifstream(name))
        return name;
      const auto slash = including_file.rfind('/');
      return slash == std::string::npos
               ? name
               : including_file.substr(0, slash + 1) + name;
    }

    // The file's identity for the cycle check (its canonical path).
    std::string identity_of(const std::string &file_name)
    {
      std::error_code error;
      const auto      p = std::filesystem::canonical(file_name, error);
      return error ? file_name : p.string();
    }

    // A light reader of the ParameterHandler syntax (subsection / end /
    // set / include, '#' comments, '\' continuations) that records where
    // each entry is set and refuses include cycles (ParameterHandler would
    // recurse without end); ParameterHandler itself does the parsing and
    // reports the syntax errors.
    void record_locations(const std::string        &file_name,
                          std::vector<std::string> &sections,
                          std::vector<std::string> &open_files)
    {
      std::ifstream in(file_name);
      if (!in)
        return;
      open_files.push_back(identity_of(file_name));
      std::string  line, joined;
      unsigned int number = 0, first = 0;
      while (std::getline(in, line))
      {
        ++number;
        if (joined.empty())
          first = number;
        const auto hash = line.find('#');
        if (hash != std::string::npos)
          line.erase(hash);
        line = trim(line);
        if (!line.empty() && line.back() == '\\')
        {
          joined += line.substr(0, line.size() - 1) + " ";
          continue;
        }
        line = trim(joined + line);
        joined.clear();
        auto starts = [&](const char *word)
        {
          const std::string w(word);
          return line.compare(0, w.size(), w) == 0
                 && (line.size() == w.size() || line[w.size()] == ' '
                     || line[w.size()] == '\t');
        };
        if (starts("subsection"))
          sections.push_back(trim(line.substr(10)));
        else if (starts("end"))
        {
          if (!sections.empty())
            sections.pop_back();
        }
        else if (starts("set"))
        {
          const auto eq = line.find('=');
          if (eq == std::string::npos)
            continue;
          std::string path;
          for (const auto &s : sections)
            path += s + "/";
          path += trim(line.substr(3, eq - 3));
          entry_locations()[path] = file_name + ":" + std::to_string(first);
        }
        else if (starts("include"))
        {
          const std::string name = trim(line.substr(7));
          const std::string path = include_path(name, file_name);
          const std::string where
            = file_name + ":" + std::to_string(first) + ": include " + name;
          if (std::find(open_files.begin(), open_files.end(), identity_of(path))
              != open_files.end())
            throw BadInput(
              where + ": an include cycle (the file includes itself"
              + (identity_of(path) == open_files.back() ? ""
                                                        : " through " + path)
              + ")");
          if (open_files.size() > 32)
            throw BadInput(where + ": includes nested deeper than 32 files");
          record_locations(path, sections, open_files);
        }
      }
      open_files.pop_back();
    }

    void read_locations(const std::string &file_name)
    {
      entry_locations().clear();
      std::vector<std::string> sections, open_files;
      record_locations(file_name, sections, open_files);
    }
  } // namespace

  std::string entry_location(const std::string &path)
  {
    const auto it = entry_locations().find(path);
    return it == entry_locations().end() ? "" : it->second;
  }

  std::string locate_entry_message(const std::string &message)
  {
    std::string best;
    for (const auto &[path, where] : entry_locations())
      if (path.size() > best.size()
          && message.compare(0, path.size(), path) == 0
          && (message.size() == path.size() || message[path.size()] == ':'
              || message[path.size()] == ' '))
        best = path;
    return best.empty() ? message : entry_locations().at(best) + ": " + message;
  }

  void check_parameter_file(const std::string &file_name)
  {
    std::error_code error;
    if (std::filesystem::is_directory(file_name, error))
      throw BadInput("parameter file '" + file_name + "' is a directory");
    if (!std::ifstream(file_name))
      throw BadInput("cannot open parameter file '" + file_name + "'");
    read_locations(file_name);
  }

  void parse_parameter_file(dealii::ParameterHandler &prm,
                            const std::string        &file_name,
                            const RemovedEntries     &removed)
  {
    check_parameter_file(file_name);
    for (const auto &[path, where] : entry_locations())
    {
      const auto r = removed.find(path);
      if (r != removed.end())
        throw BadInput(where + ": " + path + ": this entry was removed; "
                       + r->second);
    }
    try
    {
      prm.parse_input(file_name,
                      "",
                      /*skip_undefined=*/false,
                      /*assert_mandatory_entries_are_found=*/false);
    }
    catch (const std::exception &e)
    {
      std::string m = describe_exception(e);
      // "Line <12> of file <a.prm>: ..." -> "a.prm:12: ..."
      std::smatch match;
      if (std::regex_search(m,
                            match,
                            std::regex("Line <(\\d+)> of file <([^>]*)>: ?")))
        m = match[2].str() + ":" + match[1].str() + ": " + match.suffix().str();
      throw BadInput(m);
    }
  }

  std::vector<std::pair<std::string, std::string>>
  entries_of(const dealii::ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
    return entries_of_text(text.str());
  }

  std::vector<std::pair<std::string, std::string>>
  entries_of_text(const std::string &text)
  {
    // deal.II's ShortPRM text: "subsection NAME", "set ENTRY = VALUE", "end".
    std::vector<std::pair<std::string, std::string>> entries;
    std::vector<std::string>                         sections;
    std::istringstream                               in(text);
    std::string                                      line;
    while (std::getline(in, line))
    {
      line = trim(line);
      if (line.rfind("subsection ", 0) == 0)
        sections.push_back(trim(line.substr(11)));
      else if (line == "end" && !sections.empty())
        sections.pop_back();
      else if (line.rfind("set ", 0) == 0
               && line.find('=') != std::string::npos)
      {
        const auto  eq = line.find('=');
        std::string path;
        for (const auto &s : sections)
          path += s + "/";
        entries.emplace_back(path + trim(line.substr(4, eq - 4)),
                             trim(line.substr(eq + 1)));
      }
    }
    return entries;
  }

  void print_parameters(const dealii::ParameterHandler &prm,
                        const std::string              &format,
                        std::ostream                   &out)
  {
    using F = dealii::ParameterHandler::OutputStyle;
    F style;
    if (format == "prm" || format.empty())
      style = F::PRM;
    else if (format == "short")
      style = F::ShortPRM;
    else if (format == "json")
      style = F::JSON;
    else if (format == "xml")
      style = F::XML;
    else if (format == "latex")
      style = F::LaTeX;
    else if (format == "markdown" || format == "description")
      style = F::Description;
    else
      throw BadInput("--print-parameters: unknown format '" + format
                     + "' (prm, short, json, xml, latex, markdown)");
    prm.print_parameters(out, style);
  }

} // namespace slump
