#include "coupling/pipeline_timing.h"

#include "common/output_directory.h"
#include "common/progress.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace cocoa::coupling
{
  namespace
  {
    /// The rows of pipeline_timing.csv as (stage, whole line), in order.
    std::vector<std::pair<std::string, std::string>>
    read_rows(const std::string &path)
    {
      std::vector<std::pair<std::string, std::string>> rows;
      if (!fs::exists(path))
        return rows;
      std::istringstream in(read_text_file(path));
      std::string        line;
      std::getline(in, line); // header
      while (std::getline(in, line))
        {
          const auto c = line.find(',');
          if (c != std::string::npos)
            rows.emplace_back(line.substr(0, c), line);
        }
      return rows;
    }
  } // namespace

  void
  record_time(const std::string &dir, const std::string &step, double seconds)
  {
    const std::string                  path = dir + "/pipeline_timing.csv";
    std::map<std::string, std::string> rows;
    std::vector<std::string>           order;
    for (const auto &[k, line] : read_rows(path))
      {
        if (!rows.count(k))
          order.push_back(k);
        rows[k] = line;
      }
    if (!rows.count(step))
      order.push_back(step);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", seconds);
    rows[step]       = step + "," + buf;
    std::string text = "stage,wall_time_s\n";
    for (const auto &k : order)
      text += rows[k] + "\n";
    write_file_atomically(path, text);
  }

  std::string
  stage_times(const std::string &dir)
  {
    std::string times;
    for (const auto &[k, line] : read_rows(dir + "/pipeline_timing.csv"))
      times += (times.empty() ? "" : ", ") + k + " " +
               Progress::format_duration(std::stod(line.substr(k.size() + 1)));
    return times;
  }
} // namespace cocoa::coupling
