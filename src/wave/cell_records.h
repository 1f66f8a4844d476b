// Per-cell records keyed by deal.II's partition-independent cell id: how a
// wave checkpoint stores what lives on cells (the cells' dof values, the
// quadrature-point state), so that a run on another number of ranks, whose
// cells lie on other ranks and in another order, finds each cell's values.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace cocoa::wave
{
  /// CellId::to_binary<3>(): the same on every partition of one mesh.
  using CellKey = std::array<unsigned int, 4>;

  /// Fixed-width records, one per cell.
  struct CellRecords
  {
    std::size_t          width = 0; ///< values per cell
    std::vector<CellKey> keys;
    std::vector<double>  values; ///< keys.size() x width, row-major

    /// Append a cell's @p width values.
    void
    add(const CellKey &key, const double *v);

    /// Keys as doubles (every entry is exact below 2^32), n x 4, for HDF5.
    std::vector<double>
    keys_as_doubles() const;

    /// The inverse of keys_as_doubles() with its values; a shape that does
    /// not fit is a std::runtime_error naming @p what.
    static CellRecords
    from_doubles(const std::vector<double> &keys, const std::vector<double> &values,
                 std::size_t width, const std::string &what);
  };

  /// Lookup over the records of several ranks' checkpoints.
  class CellLookup
  {
  public:
    explicit CellLookup(const std::vector<const CellRecords *> &parts);

    /// The cell's values, or nullptr if no record has it.
    const double *
    find(const CellKey &key) const;

    std::size_t
    width() const
    {
      return width_;
    }
    std::size_t
    size() const
    {
      return index.size();
    }

  private:
    std::size_t                       width_ = 0;
    std::map<CellKey, const double *> index;
  };
} // namespace cocoa::wave
