#include "common/surface_receivers.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/output_directory.h"
#include "common/receiver_metrics.h"
#include "common/xdmf.h"

#include <cmath>

namespace cocoa
{
  void
  SurfaceHistory::project_radial(const std::vector<double> &rhat)
  {
    const std::size_t nt = n_times(), nr = n_receivers();
    radial_displacement.assign(nt * nr, 0.0);
    radial_velocity.assign(nt * nr, 0.0);
    radial_acceleration.assign(nt * nr, 0.0);
    for (std::size_t i = 0; i < nr; ++i)
      for (std::size_t k = 0; k < nt; ++k)
        {
          double su = 0, sv = 0, sa = 0;
          for (unsigned d = 0; d < 3; ++d)
            {
              su += displacement[(k * nr + i) * 3 + d] * rhat[i * 3 + d];
              sv += velocity[(k * nr + i) * 3 + d] * rhat[i * 3 + d];
              sa += acceleration[(k * nr + i) * 3 + d] * rhat[i * 3 + d];
            }
          radial_displacement[k * nr + i] = su;
          radial_velocity[k * nr + i]     = sv;
          radial_acceleration[k * nr + i] = sa;
        }
  }

  ReceiverSummary
  summarize(const SurfaceHistory &h, const ReceiverThresholds &th)
  {
    const std::size_t nt = h.n_times(), nr = h.n_receivers();
    ReceiverSummary   s;
    s.peak_vr.resize(nr), s.peak_ar.resize(nr), s.peak_ur.resize(nr);
    s.rise_time.resize(nr), s.arrival_time.resize(nr);
    const auto &V = h.velocity;
    for (std::size_t i = 0; i < nr; ++i)
      {
        std::vector<double> a(nt), b(nt), c(nt), speed(nt);
        for (std::size_t k = 0; k < nt; ++k)
          {
            a[k]     = h.radial_velocity[k * nr + i];
            b[k]     = h.radial_acceleration[k * nr + i];
            c[k]     = h.radial_displacement[k * nr + i];
            speed[k] = std::sqrt(V[(k * nr + i) * 3] * V[(k * nr + i) * 3] +
                                 V[(k * nr + i) * 3 + 1] * V[(k * nr + i) * 3 + 1] +
                                 V[(k * nr + i) * 3 + 2] * V[(k * nr + i) * 3 + 2]);
          }
        s.peak_vr[i]      = peak(a);
        s.peak_ar[i]      = peak(b);
        s.peak_ur[i]      = peak(c);
        s.rise_time[i]    = rise_time(h.time, a, th.rise_low, th.rise_high);
        s.arrival_time[i] = arrival_time(h.time, speed, th.arrival_fraction);
      }
    return s;
  }

  void
  write_surface_history(const std::string &path, const SurfaceHistory &h,
                        const std::string &stage, const std::string &description)
  {
    const std::size_t nt = h.n_times(), nr = h.n_receivers();
    AtomicFile        file(path);
    H5Writer          h5(file.temp());
    h5.attribute("stage", stage);
    h5.attribute("description", description);
    h5.write("time", h.time, "s");
    h5.write("receivers/position", h.position, {nr, 3}, "m");
    h5.write("receivers/theta_deg", h.theta_deg, "deg");
    h5.write("receivers/azimuth_deg", h.azimuth_deg, "deg");
    h5.write("receivers/depth", h.depth, "m");
    h5.write("displacement", h.displacement, {nt, nr, 3}, "m");
    h5.write("velocity", h.velocity, {nt, nr, 3}, "m/s");
    h5.write("acceleration", h.acceleration, {nt, nr, 3}, "m/s^2");
    h5.write("radial/displacement", h.radial_displacement, {nt, nr}, "m");
    h5.write("radial/velocity", h.radial_velocity, {nt, nr}, "m/s");
    h5.write("radial/acceleration", h.radial_acceleration, {nt, nr}, "m/s^2");
    h5.close();
    file.commit();
    write_xdmf_point_series(xdmf_path_for(path), surface_history_xdmf(path, h));
  }

  XdmfPointSeries
  surface_history_xdmf(const std::string &path, const SurfaceHistory &h)
  {
    XdmfPointSeries x;
    x.h5_file  = file_name_of(path);
    x.name     = "receivers";
    x.times    = h.time;
    x.n_points = h.n_receivers();
    x.geometry = {"position", "receivers/position", 3, false};
    for (const char *q : {"displacement", "velocity", "acceleration"})
      {
        x.fields.push_back({q, q, 3, true});
        x.fields.push_back({std::string("radial_") + q, std::string("radial/") + q, 1, true});
      }
    x.fields.push_back({"theta_deg", "receivers/theta_deg", 1, false});
    x.fields.push_back({"azimuth_deg", "receivers/azimuth_deg", 1, false});
    x.fields.push_back({"depth", "receivers/depth", 1, false});
    return x;
  }

  void
  write_surface_summary(const std::string &path, const SurfaceHistory &h,
                        const ReceiverSummary &s)
  {
    CsvWriter csv({"theta_deg", "depth_m", "peak_vr_m_s", "peak_ar_m_s2", "peak_ur_m",
                   "rise_time_s", "azimuth_deg", "arrival_time_s"});
    for (std::size_t i = 0; i < h.n_receivers(); ++i)
      csv.row({h.theta_deg[i], h.depth[i], s.peak_vr[i], s.peak_ar[i], s.peak_ur[i],
               s.rise_time[i], h.azimuth_deg[i], s.arrival_time[i]});
    csv.write(path);
  }

  namespace
  {
    void
    require_shape(const H5Reader &h5, const std::string &name, const Array &a,
                  const std::vector<std::size_t> &shape)
    {
      if (a.shape != shape)
        {
          std::string want, got;
          for (auto s : shape)
            want += (want.empty() ? "" : " x ") + std::to_string(s);
          for (auto s : a.shape)
            got += (got.empty() ? "" : " x ") + std::to_string(s);
          throw InputError("Dataset '" + name + "' in '" + h5.name() + "' has shape [" +
                           got + "]; expected [" + want + "].");
        }
    }
  } // namespace

  SurfaceHistory
  read_surface_history(const std::string &path)
  {
    H5Reader       h5(path);
    SurfaceHistory h;
    h.time            = h5.read("time", 1).data;
    h.theta_deg       = h5.read("receivers/theta_deg", 1).data;
    const std::size_t nt = h.time.size(), nr = h.theta_deg.size();
    if (nt == 0 || nr == 0)
      throw InputError("'" + path + "' holds no samples or no receivers ('time' has " +
                       std::to_string(nt) + " entries, 'receivers/theta_deg' " +
                       std::to_string(nr) + ").");
    for (std::size_t k = 1; k < nt; ++k)
      if (!(h.time[k] > h.time[k - 1]))
        throw InputError("Dataset 'time' in '" + path + "' does not increase at entry " +
                         std::to_string(k) + ".");
    auto get = [&](const std::string &name, const std::vector<std::size_t> &shape) {
      Array a = h5.read(name, static_cast<int>(shape.size()));
      require_shape(h5, name, a, shape);
      return std::move(a.data);
    };
    h.position            = get("receivers/position", {nr, 3});
    h.azimuth_deg         = get("receivers/azimuth_deg", {nr});
    h.depth               = get("receivers/depth", {nr});
    h.displacement        = get("displacement", {nt, nr, 3});
    h.velocity            = get("velocity", {nt, nr, 3});
    h.acceleration        = get("acceleration", {nt, nr, 3});
    h.radial_displacement = get("radial/displacement", {nt, nr});
    h.radial_velocity     = get("radial/velocity", {nt, nr});
    h.radial_acceleration = get("radial/acceleration", {nt, nr});
    return h;
  }

  CsvTable
  read_surface_summary(const std::string &path)
  {
    CsvTable t(path);
    t.require({"theta_deg", "depth_m", "peak_vr_m_s", "peak_ar_m_s2", "peak_ur_m",
               "rise_time_s"});
    if (t.rows() == 0)
      throw InputError("'" + path + "' has no receiver rows.");
    return t;
  }

  void
  write_cross_section(const std::string &path, const CrossSection &c,
                      const std::string &stage, const std::string &description)
  {
    AtomicFile file(path);
    H5Writer   h5(file.temp());
    h5.attribute("stage", stage);
    h5.attribute("description", description);
    h5.write("x", c.x, "m");
    h5.write("y", c.y, "m");
    h5.write("time", c.time, "s");
    h5.write("radial_velocity", c.radial_velocity, {c.time.size(), c.y.size(), c.x.size()},
             "m/s");
    h5.close();
    file.commit();
  }

  CrossSection
  read_cross_section(const std::string &path)
  {
    H5Reader     h5(path);
    CrossSection c;
    c.x    = h5.read("x", 1).data;
    c.y    = h5.read("y", 1).data;
    c.time = h5.read("time", 1).data;
    Array v = h5.read("radial_velocity", 3);
    require_shape(h5, "radial_velocity", v, {c.time.size(), c.y.size(), c.x.size()});
    c.radial_velocity = std::move(v.data);
    return c;
  }
} // namespace cocoa
