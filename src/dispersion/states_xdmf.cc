#include "dispersion/states_xdmf.h"

namespace cocoa::dispersion
{
  namespace
  {
    XdmfPointSeries
    states_xdmf(const std::string &h5_file, std::size_t n, const std::vector<double> &times,
                const std::string &phase)
    {
      XdmfPointSeries x;
      x.h5_file  = h5_file;
      x.name     = phase + "_particles";
      x.times    = times;
      x.n_points = n;
      x.geometry = {"position_m", phase + "/position_m", 3, true};
      x.fields   = {{"velocity_m_s", phase + "/velocity_m_s", 3, true},
                    {"status", phase + "/status", 1, true},
                    {"mass_kg", "particles/mass_kg", 1, false},
                    {"radius_m", "particles/radius_m", 1, false},
                    {"population", "particles/population", 1, false},
                    {"launch_time_s", "particles/launch_time_s", 1, false}};
      return x;
    }
  } // namespace

  XdmfPointSeries
  early_states_xdmf(const std::string &h5_file, std::size_t n, const std::vector<double> &times)
  {
    return states_xdmf(h5_file, n, times, "early");
  }

  XdmfPointSeries
  late_states_xdmf(const std::string &h5_file, std::size_t n, const std::vector<double> &times)
  {
    XdmfPointSeries x = states_xdmf(h5_file, n, times, "late");
    x.fields.push_back({"beta", "late/beta", 1, false});
    return x;
  }
} // namespace cocoa::dispersion
