#include "common/csv.h"

#include "common/error.h"
#include "common/file_integrity.h"
#include "common/output_directory.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cocoa
{
  std::string
  format_number(double v)
  {
    if (std::isnan(v))
      return "nan";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }

  CsvWriter::CsvWriter(std::vector<std::string> columns)
    : columns(std::move(columns))
  {}

  void
  CsvWriter::row(const std::vector<double> &values)
  {
    if (values.size() != columns.size())
      throw std::logic_error("CsvWriter: row has the wrong number of cells");
    for (std::size_t i = 0; i < values.size(); ++i)
      body += (i ? "," : "") + format_number(values[i]);
    body += "\n";
  }

  void
  CsvWriter::row_text(const std::vector<std::string> &cells)
  {
    if (cells.size() != columns.size())
      throw std::logic_error("CsvWriter: row has the wrong number of cells");
    for (std::size_t i = 0; i < cells.size(); ++i)
      body += (i ? "," : "") + cells[i];
    body += "\n";
  }

  std::string
  CsvWriter::str() const
  {
    std::string head;
    for (std::size_t i = 0; i < columns.size(); ++i)
      head += (i ? "," : "") + columns[i];
    return head + "\n" + body;
  }

  void
  CsvWriter::write(const std::string &path) const
  {
    write_file_atomically(path, str());
  }

  CsvTable::CsvTable(const std::string &path)
    : path(path)
  {
    verify_file(path);
    std::ifstream in(path);
    if (!in)
      throw InputError("Cannot open the table '" + path + "'.");
    std::string line;
    if (!std::getline(in, line))
      throw InputError("The table '" + path + "' is empty.");
    {
      std::istringstream h(line);
      std::string        name;
      while (std::getline(h, name, ','))
        {
          while (!name.empty() && (name.back() == '\r' || name.back() == ' '))
            name.pop_back();
          header.push_back(name);
        }
    }
    data.resize(header.size());
    int line_no = 1;
    while (std::getline(in, line))
      {
        ++line_no;
        if (line.empty() || line[0] == '#')
          continue;
        std::istringstream r(line);
        std::string        cell;
        std::size_t        c = 0;
        while (std::getline(r, cell, ','))
          {
            if (c >= header.size())
              throw InputError("Line " + std::to_string(line_no) + " of '" +
                               path + "' has more cells than the header.");
            char * end = nullptr;
            double v   = std::strtod(cell.c_str(), &end);
            if (end == cell.c_str())
              throw InputError("Line " + std::to_string(line_no) + " of '" +
                               path + "': '" + cell + "' is not a number.");
            data[c++].push_back(v);
          }
        if (c != header.size())
          throw InputError("Line " + std::to_string(line_no) + " of '" + path +
                           "' has " + std::to_string(c) + " cells, the header " +
                           std::to_string(header.size()) +
                           " (truncated file?).");
        ++n_rows;
      }
  }

  bool
  CsvTable::has(const std::string &name) const
  {
    for (const auto &h : header)
      if (h == name)
        return true;
    return false;
  }

  const std::vector<double> &
  CsvTable::column(const std::string &name) const
  {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name)
        return data[i];
    throw InputError("The table '" + path + "' has no column '" + name + "'.");
  }

  void
  CsvTable::require(const std::vector<std::string> &names) const
  {
    std::string missing;
    for (const auto &n : names)
      if (!has(n))
        missing += (missing.empty() ? "" : ", ") + n;
    if (!missing.empty())
      throw InputError("The table '" + path + "' lacks the column(s) " +
                       missing + "; was it written by this version of cocoa?");
  }
} // namespace cocoa
