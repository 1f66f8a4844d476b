#include "wave/cell_records.h"

#include <stdexcept>

namespace cocoa::wave
{
  void
  CellRecords::add(const CellKey &key, const double *v)
  {
    keys.push_back(key);
    values.insert(values.end(), v, v + width);
  }

  std::vector<double>
  CellRecords::keys_as_doubles() const
  {
    std::vector<double> out;
    out.reserve(4 * keys.size());
    for (const auto &k : keys)
      out.insert(out.end(), k.begin(), k.end());
    return out;
  }

  CellRecords
  CellRecords::from_doubles(const std::vector<double> &keys, const std::vector<double> &values,
                            std::size_t width, const std::string &what)
  {
    CellRecords r;
    r.width      = width;
    const auto n = keys.size() / 4;
    if (keys.size() % 4 != 0 || values.size() != n * width)
      throw std::runtime_error(what + ": " + std::to_string(keys.size()) + " key entries and " +
                               std::to_string(values.size()) + " values do not make records of " +
                               std::to_string(width) + " values per cell");
    r.keys.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      for (unsigned c = 0; c < 4; ++c)
        r.keys[i][c] = static_cast<unsigned int>(keys[4 * i + c]);
    r.values = values;
    return r;
  }

  CellLookup::CellLookup(const std::vector<const CellRecords *> &parts)
  {
    bool first = true;
    for (const auto *p : parts)
      {
        if (p->keys.empty())
          continue;
        if (!first && p->width != width_)
          throw std::runtime_error("cell records of different widths (" + std::to_string(p->width) +
                                   " and " + std::to_string(width_) + " values per cell)");
        width_ = p->width;
        first  = false;
        for (std::size_t i = 0; i < p->keys.size(); ++i)
          if (!index.emplace(p->keys[i], p->values.data() + i * p->width).second)
            throw std::runtime_error("a cell appears in two ranks' records");
      }
  }

  const double *
  CellLookup::find(const CellKey &key) const
  {
    const auto it = index.find(key);
    return it == index.end() ? nullptr : it->second;
  }
} // namespace cocoa::wave
