#include "common/run_identity.h"

#include <algorithm>
#include <sstream>

namespace cocoa
{
  const std::vector<std::string> &
  non_physics_entries()
  {
    static const std::vector<std::string> entries = {"DEM/Threads",
                                                     "DEM/Checkpoint/At signal",
                                                     "DEM/Output/Progress interval",
                                                     "Wave/Checkpoint/Interval",
                                                     "Wave/Checkpoint/At signal",
                                                     "Wave/Time stepping/Progress interval",
                                                     "Dispersion/Checkpoint/Interval",
                                                     "Dispersion/Checkpoint/At signal"};
    return entries;
  }

  namespace
  {
    std::string
    trimmed(const std::string &s)
    {
      const auto a = s.find_first_not_of(" \t");
      const auto b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? "" : s.substr(a, b - a + 1);
    }

    /// @p value with a leading folder of @p folders replaced.
    std::string
    neutral_path(const std::string                                      &value,
                 const std::vector<std::pair<std::string, std::string>> &folders)
    {
      for (const auto &[folder, placeholder] : folders)
        if (!folder.empty() && value.compare(0, folder.size(), folder) == 0 &&
            (value.size() == folder.size() || value[folder.size()] == '/'))
          return placeholder + value.substr(folder.size());
      return value;
    }
  } // namespace

  std::string
  run_identity(const std::string                                      &text,
               const std::vector<std::pair<std::string, std::string>> &folders,
               const std::vector<std::string>                         &dropped)
  {
    std::istringstream       in(text);
    std::ostringstream       out;
    std::vector<std::string> sections;
    std::string              line;
    while (std::getline(in, line))
      {
        const std::string t = trimmed(line);
        if (t.rfind("subsection ", 0) == 0)
          sections.push_back(trimmed(t.substr(11)));
        else if (t == "end" && !sections.empty())
          sections.pop_back();
        else if (t.rfind("set ", 0) == 0 && t.find(" = ") != std::string::npos)
          {
            const auto  eq   = t.find(" = ");
            std::string path = trimmed(t.substr(4, eq - 4));
            for (auto s = sections.rbegin(); s != sections.rend(); ++s)
              path = *s + "/" + path;
            if (std::find(dropped.begin(), dropped.end(), path) != dropped.end())
              continue;
            out << line.substr(0, line.find(" = ") + 3) << neutral_path(t.substr(eq + 3), folders)
                << "\n";
            continue;
          }
        else if (t.rfind("# input ", 0) == 0)
          {
            out << "# input " << neutral_path(t.substr(8), folders) << "\n";
            continue;
          }
        out << line << "\n";
      }
    return out.str();
  }
} // namespace cocoa
