#include <deal.II/base/utilities.h>

#include <slump/common/errors.h>
#include <slump/common/fingerprint.h>
#include <slump/common/parameter_file.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace slump
{
  namespace
  {
    bool excluded_path(const std::string              &path,
                       const std::vector<std::string> &excluded)
    {
      for (const auto &e : excluded)
        if (!e.empty() && e.back() == '/' ? path.compare(0, e.size(), e) == 0
                                          : path == e)
          return true;
      return false;
    }

    // The numbers of a value ("0.1", "0, -1"), or false when it is not a
    // list of numbers.
    bool numbers_of(const std::string &value, std::vector<double> &numbers)
    {
      numbers.clear();
      for (const auto &item : dealii::Utilities::split_string_list(value, ','))
      {
        const std::string t   = dealii::Utilities::trim(item);
        char             *end = nullptr;
        const double      v   = std::strtod(t.c_str(), &end);
        if (t.empty() || end != t.c_str() + t.size())
          return false;
        numbers.push_back(v);
      }
      return !numbers.empty();
    }

    bool same_value(const std::string &a, const std::string &b)
    {
      if (a == b)
        return true;
      std::vector<double> x, y;
      return numbers_of(a, x) && numbers_of(b, y) && x == y;
    }
  } // namespace

  Fingerprint Fingerprint::of(const dealii::ParameterHandler &prm,
                              const std::vector<std::string> &excluded)
  {
    Fingerprint f;
    for (const auto &[path, value] : entries_of(prm))
      if (!excluded_path(path, excluded))
        f.add(path, value);
    return f;
  }

  void Fingerprint::add(const std::string &path, const std::string &value)
  {
    list.push_back({path, value});
  }

  void Fingerprint::add(const std::string &path, const double value)
  {
    std::ostringstream s;
    for (int digits = 6; digits <= 17; ++digits)
    {
      s.str("");
      s << std::setprecision(digits) << value;
      if (std::strtod(s.str().c_str(), nullptr) == value)
        break;
    }
    add(path, s.str());
  }

  std::vector<Fingerprint::Difference>
  Fingerprint::differences(const Fingerprint &current) const
  {
    std::vector<Difference> d;
    auto find = [](const std::vector<Entry> &l, const std::string &path)
    {
      return std::find_if(l.begin(),
                          l.end(),
                          [&](const Entry &e) { return e.path == path; });
    };
    for (const auto &e : list)
    {
      const auto c = find(current.list, e.path);
      if (c == current.list.end())
        d.push_back({e.path, e.value, "(absent)"});
      else if (!same_value(e.value, c->value))
        d.push_back({e.path, e.value, c->value});
    }
    for (const auto &c : current.list)
      if (find(list, c.path) == list.end())
        d.push_back({c.path, "(absent)", c.value});
    return d;
  }

  std::string Fingerprint::to_text() const
  {
    std::string text;
    for (const auto &e : list)
      text += e.path + " = " + e.value + "\n";
    return text;
  }

  Fingerprint Fingerprint::from_text(const std::string &text)
  {
    Fingerprint        f;
    std::istringstream in(text);
    std::string        line;
    while (std::getline(in, line))
    {
      const auto eq = line.find(" = ");
      if (eq != std::string::npos)
        f.add(line.substr(0, eq), line.substr(eq + 3));
    }
    return f;
  }

  void ResumePolicy::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry(
      "Allow changed entries",
      "",
      dealii::Patterns::Anything(),
      "A run resumes only from a state (checkpoint, restart file, prepared "
      "column) made with the same physical and numerical parameters: any "
      "other difference stops it with exit code 2, naming the entries that "
      "differ and their values. This comma-separated list names the entries "
      "that may differ, by their whole path (Time stepping/End time) or by "
      "their last part (End time), e.g. a longer end time for a run that "
      "goes on. Output and checkpoint entries may always change.");
  }

  void ResumePolicy::parse_parameters(const dealii::ParameterHandler &prm)
  {
    allowed.clear();
    for (const auto &item :
         dealii::Utilities::split_string_list(prm.get("Allow changed entries"),
                                              ','))
      if (!dealii::Utilities::trim(item).empty())
        allowed.push_back(dealii::Utilities::trim(item));
  }

  bool ResumePolicy::allows(const std::string &path) const
  {
    for (const auto &a : allowed)
      if (path == a
          || (path.size() > a.size()
              && path.compare(path.size() - a.size(), a.size(), a) == 0
              && path[path.size() - a.size() - 1] == '/'))
        return true;
    return false;
  }

  void ResumePolicy::check(const Fingerprint &saved,
                           const Fingerprint &current,
                           const std::string &what,
                           const std::string &remedy) const
  {
    std::string listed;
    for (const auto &d : saved.differences(current))
      if (!allows(d.path))
        listed += (listed.empty() ? "" : "; ") + d.path + " = " + d.saved
                  + " there, " + d.current + " here";
    if (!listed.empty())
      throw BadInput(what + " with other parameters: " + listed + ". "
                     + remedy);
  }
} // namespace slump
