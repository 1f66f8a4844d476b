// XDMF (version 2, the format ParaView's "XDMF Reader" opens) beside an
// HDF5 time series of points: receivers or particles, one temporal
// collection of Polyvertex grids whose coordinates and attributes are
// hyperslabs of the HDF5 file's [nt x n (x c)] datasets, so nothing is
// copied. ParaView: File > Open the .xmf; "Warp By Vector" on displacement.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cocoa
{
  /// One HDF5 dataset shown as a point attribute.
  struct XdmfField
  {
    std::string name;           ///< the attribute's name in ParaView
    std::string dataset;        ///< path inside the HDF5 file ("velocity")
    unsigned    components = 1; ///< 1 (scalar) or 3 (vector)
    bool        per_time   = true; ///< [nt x n (x c)]; false: [n (x c)], every step
  };

  /// A time series of @p n_points points in one HDF5 file.
  struct XdmfPointSeries
  {
    std::string         h5_file;  ///< as the .xmf refers to it: relative to the .xmf
    std::string         name;     ///< of the collection
    std::vector<double> times;    ///< [nt], the time values ParaView shows [s]
    std::size_t         n_points = 0;
    XdmfField           geometry; ///< 3 components: the coordinates [m]
    std::vector<XdmfField> fields;
  };

  /// The XDMF text of @p s (pure: tested without files). Throws
  /// std::invalid_argument for an empty series, a geometry that is not
  /// 3-component, or a field of 2 or more than 3 components.
  std::string
  xdmf_point_series(const XdmfPointSeries &s);

  /// Write xdmf_point_series(@p s) to @p path atomically.
  void
  write_xdmf_point_series(const std::string &path, const XdmfPointSeries &s);

  /// @p h5_path with its extension replaced by ".xmf".
  std::string
  xdmf_path_for(const std::string &h5_path);

  /// The file name part of @p path (what an .xmf beside it refers to).
  std::string
  file_name_of(const std::string &path);
} // namespace cocoa
