#include <slump/common/application.h>
#include <slump/common/parameter_file.h>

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

    // A light reader of the ParameterHandler syntax (subsection / end /
    // set / include, '#' comments, '\' continuations) that only records
    // where each entry is set; ParameterHandler itself does the parsing
    // and reports the syntax errors. An include is looked up as written,
    // then next to the including file.
    void record_locations(const std::string        &file_name,
                          std::vector<std::string> &sections,
                          const unsigned int        depth)
    {
      std::ifstream in(file_name);
      if (!in || depth > 16)
        return;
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
          std::string       path = name;
          if (!std::ifstream(path))
          {
            const auto slash = file_name.rfind('/');
            if (slash != std::string::npos)
              path = file_name.substr(0, slash + 1) + name;
          }
          record_locations(path, sections, depth + 1);
        }
      }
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

  void parse_parameter_file(dealii::ParameterHandler &prm,
                            const std::string        &file_name,
                            const RemovedEntries     &removed)
  {
    {
      std::ifstream probe(file_name);
      if (!probe)
        throw BadInput("cannot open parameter file '" + file_name + "'");
    }
    entry_locations().clear();
    {
      std::vector<std::string> sections;
      record_locations(file_name, sections, 0);
    }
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
    // deal.II's ShortPRM text: "subsection NAME", "set ENTRY = VALUE", "end".
    std::ostringstream text;
    prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
    std::vector<std::pair<std::string, std::string>> entries;
    std::vector<std::string>                         sections;
    std::istringstream                               in(text.str());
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
