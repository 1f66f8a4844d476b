// The force table of Wave/Source/Time function = table: a measured total
// normal force F(t) on the patch (e.g. an aggregate's projectile contact
// force, tools/aggregate_force_table.py), read and checked before any work.
//
// Format: CSV, '#' lines are comments; the first other line is the header,
// which must name the columns time_s and force_N (others are ignored); then
// one row per node, times in seconds strictly increasing from t >= 0, forces
// in newtons >= 0 (a contact pushes), finite, at least two rows. The force
// is linear between the nodes and zero outside the table.
#pragma once

#include <string>
#include <vector>

namespace cocoa::wave
{
  struct ForceTable
  {
    std::vector<double> times;  ///< [s]
    std::vector<double> forces; ///< [N]
  };

  /// Read @p path. A problem throws InputError naming the file and the line
  /// ("line 7 of 'f.csv': the time 0.1 s does not exceed the previous 0.1 s").
  ForceTable
  read_force_table(const std::string &path);

  /// The integral of the table's linear interpolant [N s].
  double
  force_table_impulse(const ForceTable &table);
} // namespace cocoa::wave
