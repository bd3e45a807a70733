#include <deal.II/base/exceptions.h>

#include <slump/common/application.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

namespace slump
{
  std::string describe_exception(const std::exception &e)
  {
    std::string text;
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
    {
      std::ostringstream info;
      d->print_info(info);
      text = info.str();
    }
    else
      text = e.what();
    // One line: collapse whitespace runs, strip deal.II's angle brackets
    // around the line number and the file name.
    text = std::regex_replace(text, std::regex("\\s+"), " ");
    text = std::regex_replace(text, std::regex("^ +| +$"), "");
    return text;
  }

  CommandLine CommandLine::parse(int                             argc,
                                 char                          **argv,
                                 const std::vector<std::string> &valued,
                                 const std::vector<std::string> &known_flags)
  {
    CommandLine cl;
    auto        takes_value = [&](const std::string &k)
    {
      return k == "print-parameters"
             || std::find(valued.begin(), valued.end(), k) != valued.end();
    };
    for (int i = 1; i < argc; ++i)
    {
      std::string a = argv[i];
      if (a == "-h" || a == "--help")
      {
        cl.help = true;
        continue;
      }
      if (a.rfind("--", 0) == 0)
      {
        std::string key       = a.substr(2), value;
        const auto  eq        = key.find('=');
        bool        has_value = eq != std::string::npos;
        if (has_value)
          value = key.substr(eq + 1), key = key.substr(0, eq);
        if (takes_value(key))
        {
          if (!has_value)
          {
            if (key == "print-parameters"
                && (i + 1 >= argc || argv[i + 1][0] == '-'
                    || std::string(argv[i + 1]).find(".prm")
                         != std::string::npos))
              value = "prm";
            else if (i + 1 < argc)
              value = argv[++i];
            else
              throw BadInput("option --" + key + " needs a value");
          }
          if (key == "print-parameters")
            cl.print_format = value;
          else
            cl.options[key] = value;
        }
        else
        {
          if (has_value)
            throw BadInput("option --" + key + " takes no value");
          if (std::find(known_flags.begin(), known_flags.end(), key)
              == known_flags.end())
            throw BadInput("unknown option --" + key + " (see --help)");
          cl.flags.push_back(key);
        }
        continue;
      }
      if (!cl.parameter_file.empty())
        throw BadInput("more than one parameter file given ('"
                       + cl.parameter_file + "' and '" + a + "')");
      cl.parameter_file = a;
    }
    return cl;
  }

  bool CommandLine::has_flag(const std::string &name) const
  {
    return std::find(flags.begin(), flags.end(), name) != flags.end();
  }

  int run_program(const std::string &program, const std::function<int()> &body)
  {
    try
    {
      return body();
    }
    catch (const BadInput &e)
    {
      std::cerr << program << ": error: " << locate_entry_message(e.what())
                << std::endl;
      return exit_bad_input;
    }
    catch (const std::invalid_argument &e)
    {
      std::cerr << program << ": error: " << e.what() << std::endl;
      return exit_bad_input;
    }
    catch (const std::exception &e)
    {
      std::cerr << program << ": error: " << describe_exception(e) << std::endl;
      return exit_failure;
    }
    catch (...)
    {
      std::cerr << program << ": error: unknown exception" << std::endl;
      return exit_failure;
    }
  }
} // namespace slump
