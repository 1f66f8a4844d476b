#include "common/parameters.h"

#include "common/error.h"
#include "common/parameter_binding.h"

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace cocoa
{
  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r\n");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r\n");
      return s.substr(b, e - b + 1);
    }

    /// The message of a deal.II exception without the source location and
    /// stack trace that deal.II adds for developers.
    std::string
    describe(const dealii::ExceptionBase &e)
    {
      std::ostringstream os;
      e.print_info(os);
      std::string s = trim(os.str());
      // deal.II's messages indent continuation lines; keep them readable.
      return s;
    }

    /// Normalise whitespace so that "Poisson  ratio" matches "Poisson ratio".
    std::string
    squeeze(const std::string &s)
    {
      std::string out;
      bool        space = false;
      for (char c : trim(s))
        {
          if (c == ' ' || c == '\t')
            {
              space = true;
              continue;
            }
          if (space && !out.empty())
            out += ' ';
          space = false;
          out += c;
        }
      return out;
    }
  } // namespace

  std::pair<std::vector<std::string>, std::string>
  split_path(const std::string &path)
  {
    std::vector<std::string> parts;
    std::string              part;
    std::istringstream       in(path);
    while (std::getline(in, part, '/'))
      parts.push_back(trim(part));
    if (parts.empty() || parts.back().empty())
      throw InputError("'" + path +
                       "' is not a parameter path; expected "
                       "\"Section/Subsection/Name\".");
    std::string name = parts.back();
    parts.pop_back();
    return {parts, name};
  }

  void
  declare(ParameterHandler &           prm,
          const std::string &          path,
          const std::string &          default_value,
          const Patterns::PatternBase &pattern,
          const std::string &          unit,
          const std::string &          doc)
  {
    declare_with_note(prm, path, default_value, pattern, unit, doc, "");
  }

  void
  declare_with_note(ParameterHandler &           prm,
                    const std::string &          path,
                    const std::string &          default_value,
                    const Patterns::PatternBase &pattern,
                    const std::string &          unit,
                    const std::string &          doc,
                    const std::string &          note)
  {
    if (unit.empty() || doc.empty())
      throw std::logic_error("cocoa: parameter '" + path +
                             "' is declared without a unit or a doc string");
    const auto [sections, name] = split_path(path);
    for (const auto &s : sections)
      prm.enter_subsection(s);
    // The pattern (bounds, choices) goes into the doc string, so that
    // --print-parameters, which prints the doc strings, shows it.
    std::string       text   = "[" + unit + "] " + doc;
    const std::string values = values_text(pattern, note);
    if (!values.empty())
      text += " Values: " + values + ".";
    prm.declare_entry(name, default_value, pattern, text);
    for (std::size_t i = 0; i < sections.size(); ++i)
      prm.leave_subsection();
  }

  std::string
  values_text(const Patterns::PatternBase &pattern, const std::string &note)
  {
    if (dynamic_cast<const Patterns::Anything *>(&pattern) != nullptr)
      return "";
    return pattern.description() + note;
  }

  void
  ParameterSource::read(ParameterHandler &              prm,
                        const std::string &             file,
                        const std::vector<std::string> &overrides)
  {
    file_      = file;
    overrides_ = overrides;
    if (!file.empty())
      {
        std::ifstream in(file);
        if (!in)
          throw InputError("Cannot open the parameter file '" + file +
                           "': check the path (it is relative to the "
                           "current directory).");
        try
          {
            prm.parse_input(in, file, "", false);
          }
        catch (const dealii::ExceptionBase &e)
          {
            throw InputError("Error in the parameter file '" + file +
                             "':\n  " + describe(e) +
                             "\n  (run with --print-parameters to list every "
                             "entry with its pattern and unit)");
          }
      }
    for (const auto &o : overrides)
      {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
          throw InputError("The override --set '" + o +
                           "' has no '='; write --set \"Section/Sub/Name=value\".");
        const auto [sections, name] = split_path(o.substr(0, eq));
        const std::string value     = trim(o.substr(eq + 1));
        std::vector<std::string> path = sections;
        if (!prm.subsection_path_exists(path))
          {
            std::string p;
            for (const auto &s : sections)
              p += s + "/";
            throw InputError("The override --set '" + o +
                             "' names the subsection '" + p +
                             "', which does not exist (see --print-parameters).");
          }
        std::string text;
        for (const auto &s : sections)
          text += "subsection " + s + "\n";
        text += "set " + name + " = " + value + "\n";
        for (std::size_t i = 0; i < sections.size(); ++i)
          text += "end\n";
        try
          {
            std::istringstream in(text);
            prm.parse_input(in, "--set " + o, "", false);
          }
        catch (const dealii::ExceptionBase &e)
          {
            throw InputError("Error in the override --set '" + o + "':\n  " +
                             describe(e));
          }
      }
  }

  std::string
  ParameterSource::origin(const std::string &path) const
  {
    const auto [sections, name] = split_path(path);
    // The last override wins.
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
      {
        const auto eq = it->find('=');
        if (eq == std::string::npos)
          continue;
        const auto [s2, n2] = split_path(it->substr(0, eq));
        std::vector<std::string> a, b;
        for (const auto &x : sections)
          a.push_back(squeeze(x));
        for (const auto &x : s2)
          b.push_back(squeeze(x));
        if (a == b && squeeze(n2) == squeeze(name))
          return "--set override '" + *it + "'";
      }
    if (!file_.empty())
      {
        std::ifstream            in(file_);
        std::string              line;
        std::vector<std::string> stack;
        int                      line_no = 0;
        int                      found   = 0;
        while (std::getline(in, line))
          {
            ++line_no;
            std::string l = line.substr(0, line.find('#'));
            l             = trim(l);
            if (l.rfind("subsection ", 0) == 0)
              stack.push_back(squeeze(l.substr(11)));
            else if (l == "end" && !stack.empty())
              stack.pop_back();
            else if (l.rfind("set ", 0) == 0)
              {
                const auto eq = l.find('=');
                if (eq == std::string::npos)
                  continue;
                const std::string n = squeeze(l.substr(4, eq - 4));
                std::vector<std::string> a;
                for (const auto &x : sections)
                  a.push_back(squeeze(x));
                if (n == squeeze(name) && stack == a)
                  found = line_no;
              }
          }
        if (found > 0)
          return "file '" + file_ + "', line " + std::to_string(found);
      }
    return "default value";
  }

  std::string
  Parameters::get(const std::string &path) const
  {
    const auto [sections, name] = split_path(path);
    return prm.get(sections, name);
  }

  double
  Parameters::get_double(const std::string &path) const
  {
    const auto [sections, name] = split_path(path);
    return prm.get_double(sections, name);
  }

  long
  Parameters::get_integer(const std::string &path) const
  {
    const auto [sections, name] = split_path(path);
    return prm.get_integer(sections, name);
  }

  bool
  Parameters::get_bool(const std::string &path) const
  {
    const auto [sections, name] = split_path(path);
    return prm.get_bool(sections, name);
  }

  std::vector<std::string>
  Parameters::get_list(const std::string &path) const
  {
    std::vector<std::string> out;
    std::string              item;
    std::istringstream       in(get(path));
    while (std::getline(in, item, ','))
      {
        item = trim(item);
        if (!item.empty())
          out.push_back(item);
      }
    return out;
  }

  std::vector<double>
  Parameters::get_doubles(const std::string &path) const
  {
    std::vector<double> out;
    for (const std::string &item : get_list(path))
      try
        {
          std::size_t used = 0;
          out.push_back(std::stod(item, &used));
          if (used != item.size())
            throw std::invalid_argument(item);
        }
      catch (const std::exception &)
        {
          throw error(path, "'" + item + "' is not a number.");
        }
    return out;
  }

  std::vector<double>
  Parameters::non_negative_doubles(const std::string &path) const
  {
    const std::vector<double> out = get_doubles(path);
    for (double x : out)
      if (!(x >= 0))
        throw error(path, "the values must not be negative (nor NaN).");
    return out;
  }

  InputError
  Parameters::error(const std::string &path, const std::string &message) const
  {
    return InputError("Entry '" + path + "' = '" + get(path) + "' (" +
                      source.origin(path) + "): " + message);
  }

  double
  Parameters::positive(const std::string &path, const std::string &why) const
  {
    const double v = get_double(path);
    if (!(v > 0) || !std::isfinite(v))
      throw error(path, why.empty() ? "the value must be positive." : why);
    return v;
  }

  double
  Parameters::non_negative(const std::string &path,
                           const std::string &why) const
  {
    const double v = get_double(path);
    if (!(v >= 0) || !std::isfinite(v))
      throw error(path, why.empty() ? "the value must not be negative." : why);
    return v;
  }

  double
  Parameters::in_open_interval(const std::string &path,
                               double             lo,
                               double             hi,
                               const std::string &why) const
  {
    const double v = get_double(path);
    if (!(v > lo && v < hi))
      {
        std::ostringstream os;
        os << (why.empty() ? "the value" : why) << " must lie in (" << lo
           << ", " << hi << ").";
        throw error(path, os.str());
      }
    return v;
  }

  double
  Parameters::in_closed_interval(const std::string &path,
                                 double             lo,
                                 double             hi,
                                 const std::string &why) const
  {
    const double v = get_double(path);
    if (!(v >= lo && v <= hi))
      {
        std::ostringstream os;
        os << (why.empty() ? "the value" : why) << " must lie in [" << lo
           << ", " << hi << "].";
        throw error(path, os.str());
      }
    return v;
  }

  std::string
  parameters_as_text(const ParameterHandler &prm)
  {
    std::ostringstream os;
    prm.print_parameters(os,
                         ParameterHandler::OutputStyle(
                           ParameterHandler::PRM | ParameterHandler::Short));
    return os.str();
  }
} // namespace cocoa
