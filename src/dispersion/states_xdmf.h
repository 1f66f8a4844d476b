// The XDMF files beside states.h5 (common/xdmf.h): the particles of the
// early phase (Dimorphos-centred, body frame) and of the late phase
// (barycentric, ecliptic J2000) as two point time series for ParaView.
#pragma once

#include "common/xdmf.h"

#include <string>
#include <vector>

namespace cocoa::dispersion
{
  /// The early snapshots of @p n particles at @p times [s] in @p h5_file.
  XdmfPointSeries
  early_states_xdmf(const std::string &h5_file, std::size_t n, const std::vector<double> &times);

  /// The late-phase epochs (states.h5 late/).
  XdmfPointSeries
  late_states_xdmf(const std::string &h5_file, std::size_t n, const std::vector<double> &times);
} // namespace cocoa::dispersion
