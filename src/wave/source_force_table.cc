#include "wave/source_force_table.h"

#include "common/error.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cocoa::wave
{
  namespace
  {
    std::vector<std::string>
    split_cells(const std::string &line)
    {
      std::vector<std::string> cells;
      std::istringstream       in(line);
      std::string              cell;
      while (std::getline(in, cell, ','))
        {
          const auto a = cell.find_first_not_of(" \t\r");
          const auto b = cell.find_last_not_of(" \t\r");
          cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
        }
      return cells;
    }

    /// Where a problem is: "line 7 of 'f.csv'".
    std::string
    where(int line, const std::string &path)
    {
      return "line " + std::to_string(line) + " of the force table '" + path + "'";
    }

    /// The position of @p name in the header, else InputError.
    std::size_t
    column_of(const std::vector<std::string> &header, const std::string &name, int line,
              const std::string &path)
    {
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name)
          return i;
      throw InputError("The header (" + where(line, path) + ") has no column '" + name +
                       "'; a force table has the columns time_s and force_N.");
    }

    /// A finite number, else InputError naming the column.
    double
    finite_cell(const std::vector<std::string> &cells, std::size_t c, const std::string &name,
                int line, const std::string &path)
    {
      if (c >= cells.size())
        throw InputError(where(line, path) + " has " + std::to_string(cells.size()) +
                         " cells, too few for the column '" + name + "'.");
      const char  *text = cells[c].c_str();
      char        *end  = nullptr;
      const double v    = std::strtod(text, &end);
      if (end == text || *end != '\0')
        throw InputError(where(line, path) + ": " + name + " '" + cells[c] + "' is not a number.");
      if (!std::isfinite(v))
        throw InputError(where(line, path) + ": " + name + " '" + cells[c] +
                         "' is not a finite number.");
      return v;
    }

    /// The checks of one node against the table so far.
    void
    check_node(const ForceTable &table, double t, double f, int line, const std::string &path)
    {
      if (table.times.empty() && t < 0)
        throw InputError(where(line, path) + ": the first time " + std::to_string(t) +
                         " s is before the impact (t = 0).");
      if (!table.times.empty() && !(t > table.times.back()))
        throw InputError(where(line, path) + ": the time " + std::to_string(t) +
                         " s does not exceed the previous one (" +
                         std::to_string(table.times.back()) + " s); times must increase strictly.");
      if (f < 0)
        throw InputError(where(line, path) + ": the force " + std::to_string(f) +
                         " N is negative; a contact pushes (force_N >= 0 along the "
                         "source direction).");
    }
  } // namespace

  ForceTable
  read_force_table(const std::string &path)
  {
    std::ifstream in(path);
    if (!in)
      throw InputError("Cannot open the force table '" + path + "'.");
    ForceTable  table;
    std::string line;
    int         n  = 0;
    std::size_t ct = 0, cf = 0;
    bool        have_header = false;
    while (std::getline(in, line))
      {
        ++n;
        const auto cells = split_cells(line);
        if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
          continue;
        if (!have_header)
          {
            ct          = column_of(cells, "time_s", n, path);
            cf          = column_of(cells, "force_N", n, path);
            have_header = true;
            continue;
          }
        const double t = finite_cell(cells, ct, "time_s", n, path);
        const double f = finite_cell(cells, cf, "force_N", n, path);
        check_node(table, t, f, n, path);
        table.times.push_back(t);
        table.forces.push_back(f);
      }
    if (table.times.size() < 2)
      throw InputError("The force table '" + path + "' has fewer than two rows (" +
                       std::to_string(table.times.size()) + " in " + std::to_string(n) +
                       " lines); it needs at least two.");
    if (!(force_table_impulse(table) > 0))
      throw InputError("The force table '" + path + "' has zero force at every node.");
    return table;
  }

  double
  force_table_impulse(const ForceTable &table)
  {
    double I = 0;
    for (std::size_t i = 1; i < table.times.size(); ++i)
      I += 0.5 * (table.forces[i] + table.forces[i - 1]) * (table.times[i] - table.times[i - 1]);
    return I;
  }
} // namespace cocoa::wave
