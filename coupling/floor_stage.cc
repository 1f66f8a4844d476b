#include "coupling/floor_stage.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/aggregate_source.h"
#include "coupling/crater_zone.h"
#include "coupling/fixed_width_bins.h"
#include "coupling/floor_pulse.h"
#include "coupling/floor_settings.h"
#include "coupling/local_gravity.h"
#include "coupling/surface_history.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace cocoa::coupling
{
  namespace
  {
    const std::string &F = floor_section;

    std::string
    fmt(const char *f, double x)
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, f, x);
      return buf;
    }

    /// The aggregate source's checks before any work (coupling/aggregate_source.h),
    /// its bins included, as an error of 'Aggregate/Run'.
    void
    check_aggregate(const Parameters &p, const System &system, const FloorSettings &s)
    {
      try
        {
          const AggregateRun       run(s.aggregate_run);
          const AggregateReceivers r = check_aggregate_run(
            run, {system.dimorphos_radius, system.dimorphos_mass, system.projectile.momentum});
          fixed_width_bins(r.theta_deg, r.depth, s.max_depth, s.bin_width, system.dimorphos_radius,
                           run.history);
        }
      catch (const InputError &e)
        {
          throw p.error(F + "Aggregate/Run", e.what());
        }
    }

    /// The bins of either source.
    std::vector<ThetaBin>
    bins_of(const SurfaceHistory &h, const FloorSettings &s, double radius)
    {
      if (s.aggregate)
        return fixed_width_bins(h.theta_deg, h.depth, s.max_depth, s.bin_width, radius, h.path);
      return make_bins(h, s.max_depth, s.stride, radius);
    }

    /// The largest outward radial velocity of any receiver [m/s] (the
    /// aggregate's max_peak_vr_m_s, as the wave stage's wave_summary.json has it).
    double
    max_radial_velocity(const SurfaceHistory &h)
    {
      double m = -INFINITY;
      for (double v : h.radial_velocity)
        m = std::max(m, v);
      return m;
    }

    /// What the bins came to, for floor_summary.json and the last line of
    /// the log.
    struct FloorCounts
    {
      std::size_t n_run = 0, n_truncated = 0, n_crater = 0;
      std::string skipped, in_crater; ///< theta of the bins [deg], comma-separated
    };

    void
    append_theta(std::string &list, double theta_deg)
    {
      list += (list.empty() ? "" : ", ") + fmt("%g", theta_deg);
    }

    /// The header of floor_bins.csv (read_floor_bins reads it).
    CsvWriter
    floor_bins_table()
    {
      return CsvWriter({"theta_deg",
                        "theta_low_deg",
                        "theta_high_deg",
                        "area_m2",
                        "n_receivers",
                        "gravity_m_s2",
                        "gravity_min_m_s2",
                        "gravity_max_m_s2",
                        "window_start_s",
                        "window_end_s",
                        "delay_s",
                        "peak_time_s",
                        "peak_velocity_m_s",
                        "peak_outward_acceleration_m_s2",
                        "peak_inward_acceleration_m_s2",
                        "lowest_displacement_m",
                        "final_displacement_m",
                        "truncated",
                        "run_dem",
                        "crater_fraction",
                        "final_velocity_m_s"});
    }

    /// Where the floor stage writes, and what it has written so far.
    struct FloorOutput
    {
      OutputDirectory &out;
      CsvWriter        table  = floor_bins_table();
      FloorCounts      counts = {};
    };

    /// One bin's floor motion: its median radial velocity, its gravity.
    struct BinMotion
    {
      std::vector<double> v;            ///< pointwise median over the receivers [m/s]
      BandGravity         gravity;      ///< of its band
      double              g        = 0; ///< the box's gravity [m/s^2]
      double              f_crater = 0; ///< area fraction inside the crater
    };

    BinMotion
    bin_motion(const ThetaBin &b, const SurfaceHistory &h, const FloorSettings &s,
               const System &system)
    {
      BinMotion m;
      m.f_crater = s.exclude_crater ? crater_area_fraction(b.lo_deg, b.hi_deg, s.crater_radius,
                                                           system.dimorphos_radius) :
                                      0.0;
      std::vector<std::vector<double>> hist;
      for (std::size_t r : b.receivers)
        hist.push_back(h.velocity_history(r));
      m.v       = pointwise_median(hist);
      m.gravity = band_gravity(system, b.lo_deg, b.hi_deg);
      m.g       = s.local_gravity ? m.gravity.mean : s.gravity;
      return m;
    }

    /// A row of floor_bins.csv: the bin, and the columns the DEM step
    /// does not read.
    struct FloorBinRow
    {
      FloorBin bin;
      double   n_receivers = 0, gravity_min = 0, gravity_max = 0; ///< [-], [m/s^2]
      double   peak_time = 0;                                     ///< [s]
    };

    /// The columns of bin @p b that do not depend on its pulse.
    FloorBinRow
    bin_row(const ThetaBin &b, const BinMotion &m, double delay)
    {
      FloorBinRow r;
      r.bin.theta_deg       = b.theta_deg;
      r.bin.lo_deg          = b.lo_deg;
      r.bin.hi_deg          = b.hi_deg;
      r.bin.area_m2         = b.area_m2;
      r.bin.gravity         = m.g;
      r.bin.delay           = delay;
      r.bin.crater_fraction = m.f_crater;
      r.n_receivers         = double(b.receivers.size());
      r.gravity_min         = m.gravity.min;
      r.gravity_max         = m.gravity.max;
      return r;
    }

    void
    add_row(CsvWriter &table, const FloorBinRow &r)
    {
      const FloorBin &b = r.bin;
      table.row({b.theta_deg,
                 b.lo_deg,
                 b.hi_deg,
                 b.area_m2,
                 r.n_receivers,
                 b.gravity,
                 r.gravity_min,
                 r.gravity_max,
                 b.window_start,
                 b.window_end,
                 b.delay,
                 r.peak_time,
                 b.peak_velocity,
                 b.peak_outward_acceleration,
                 b.peak_inward_acceleration,
                 b.lowest_displacement,
                 b.final_displacement,
                 b.truncated ? 1.0 : 0.0,
                 b.run_dem ? 1.0 : 0.0,
                 b.crater_fraction,
                 b.final_velocity});
    }

    /// A bin the wave has not reached within the record: the floor rests
    /// (a table of rest; the DEM is skipped).
    void
    write_bin_at_rest(const ThetaBin &b, const BinMotion &m, const FloorSettings &s,
                      double record_end, FloorOutput &o)
    {
      FloorBinRow r    = bin_row(b, m, s.delay);
      r.bin.window_end = record_end;
      r.bin.truncated  = true;
      FloorTableRows rest;
      rest.time         = {0, s.delay};
      rest.displacement = rest.velocity = rest.acceleration = {0, 0};
      write_file_atomically(o.out.file(r.bin.name() + ".csv"), rest.csv());
      add_row(o.table, r);
      append_theta(o.counts.skipped, b.theta_deg);
      ++o.counts.n_truncated;
      std::cout << "floor: theta " << b.theta_deg
                << " deg: at rest during the whole record (the wave has not arrived), DEM "
                   "skipped\n";
    }

    /// The log line of a shaken bin.
    void
    log_shaken_bin(const ThetaBin &b, const BinMotion &m, const PulseWindow &w,
                   const FloorTableRows &rows, bool excavated, bool lofts)
    {
      char buf[400];
      std::snprintf(
        buf, sizeof buf,
        "floor: theta %5.1f deg: %zu receivers, window %.3f-%.3f s%s, peak "
        "outward v %.3g m/s, accel. +%.3g / -%.3g m/s^2, dip %.3g m, "
        "g %.4g m/s^2%s%s\n",
        b.theta_deg, b.receivers.size(), w.t_start, w.t_end,
        w.truncated ? " (cut by the record's end)" : "", rows.peak_velocity(),
        rows.peak_outward_acceleration(), rows.peak_inward_acceleration(),
        -rows.lowest_displacement(), m.g,
        excavated ? ": inside the crater (excavated), DEM skipped" :
        lofts     ? "" :
                    ": too weak to loft anything (|a| < g), DEM skipped",
        m.f_crater > 0 && !excavated ?
          fmt(" (%.0f %% of its area inside the crater, not lofted)", 100 * m.f_crater).c_str() :
          "");
      std::cout << buf;
    }

    /// A bin the wave shakes: its main pulse as the DEM's floor table, and
    /// whether its box runs.
    void
    write_shaken_bin(const ThetaBin &b, const BinMotion &m, const std::vector<double> &time,
                     const FloorSettings &s, FloorOutput &o)
    {
      const PulseWindow    w    = find_main_pulse(time, m.v, s.window);
      const FloorTableRows rows = make_floor_table(time, m.v, w, s.window, s.interval, s.delay);
      // A grain at rest on the floor leaves it only when the floor
      // accelerates downwards faster than g (doc/dem.md, test 3); the
      // wave stage's shaking criterion is the outward acceleration. A bin
      // is skipped only when neither reaches g.
      const bool lofts =
        std::max(rows.peak_inward_acceleration(), rows.peak_outward_acceleration()) >= m.g;
      // A bin wholly inside the crater is excavated, not shaken.
      const bool  excavated        = m.f_crater >= 1 - 1e-12;
      const bool  run_dem          = lofts && !excavated;
      FloorBinRow r                = bin_row(b, m, s.delay);
      FloorBin   &fb               = r.bin;
      fb.window_start              = w.t_start;
      fb.window_end                = w.t_end;
      r.peak_time                  = w.t_peak;
      fb.peak_velocity             = rows.peak_velocity();
      fb.peak_outward_acceleration = rows.peak_outward_acceleration();
      fb.peak_inward_acceleration  = rows.peak_inward_acceleration();
      fb.lowest_displacement       = rows.lowest_displacement();
      fb.final_displacement        = rows.final_displacement();
      fb.truncated                 = w.truncated;
      fb.run_dem                   = run_dem;
      fb.final_velocity            = rows.velocity.back();
      write_file_atomically(o.out.file(fb.name() + ".csv"), rows.csv());
      add_row(o.table, r);
      o.counts.n_run += run_dem;
      o.counts.n_truncated += w.truncated;
      if (excavated)
        {
          append_theta(o.counts.in_crater, b.theta_deg);
          ++o.counts.n_crater;
        }
      else if (!lofts)
        append_theta(o.counts.skipped, b.theta_deg);
      log_shaken_bin(b, m, w, rows, excavated, lofts);
    }

    /// floor_summary.json.
    std::string
    floor_summary(const FloorSettings &s, const SurfaceHistory &h, std::size_t n_bins,
                  const FloorCounts &c)
    {
      JsonObject j;
      j.add("source", s.aggregate ? "aggregate" : "wave");
      if (s.aggregate)
        j.add("aggregate_run", s.aggregate_run)
          .add("bin_width_deg", s.bin_width)
          .add("max_peak_vr_m_s", max_radial_velocity(h));
      j.add("surface_history", s.history)
        .add("n_bins", double(n_bins))
        .add("n_bins_run", double(c.n_run))
        .add("n_bins_skipped", double(n_bins - c.n_run))
        .add("skipped_theta_deg", c.skipped)
        .add("n_bins_in_crater", double(c.n_crater))
        .add("crater_theta_deg", c.in_crater)
        .add("crater_radius_m", s.exclude_crater ? s.crater_radius : 0.0)
        .add("truncated_pulse_end", s.window.taper_truncated_end ? "taper" : "hold")
        .add("n_bins_truncated", double(c.n_truncated))
        .add("record_end_s", h.time.back())
        .add("median_over",
             s.aggregate ? "the radial velocity of the aggregate's grains whose theta falls in the "
                           "bin's band and whose centre is at most " +
                             fmt("%g", s.max_depth) + " m deep, pointwise in time" :
                           "the radial velocity of the receivers of the bin's ring at most " +
                             fmt("%g", s.max_depth) + " m deep (all azimuths), pointwise in time");
      return j.str();
    }

    /// The log's first line: the record and its bins.
    void
    log_record(const FloorSettings &s, const SurfaceHistory &h, std::size_t n_bins)
    {
      std::cout << "floor: " << h.nr << " receivers, " << h.nt
                << " samples to t = " << h.time.back() << " s from " << s.history << "; " << n_bins
                << " theta bins (median over the receivers at most " << s.max_depth
                << (s.aggregate ? " m deep in each " + fmt("%g", s.bin_width) +
                                    " deg band: the aggregate's grains)\n" :
                                  " m deep on each ring)\n");
    }

    /// The log's last line: which bins run the DEM, which do not and why.
    void
    log_totals(const FloorSettings &s, std::size_t n_bins, const FloorCounts &c)
    {
      std::cout << "floor: " << c.n_run << " of " << n_bins << " bins shaken enough to run the DEM"
                << (c.skipped.empty() ? "" : "; skipped (|a| < g): theta = " + c.skipped + " deg")
                << (c.in_crater.empty() ? "" :
                                          "; inside the crater: theta = " + c.in_crater + " deg")
                << (c.n_truncated ?
                      "; " + std::to_string(c.n_truncated) +
                        " bins' pulses are cut by the end of the wave record (" +
                        (s.window.taper_truncated_end ? "tapered to rest" :
                                                        "held at their last velocity") +
                        "; raise Wave/Time stepping/End time)" :
                      "")
                << std::endl;
    }

    void
    run(RunContext &ctx)
    {
      const FloorSettings s = parse_floor_settings(ctx.parameters);
      if (!ctx.verbose)
        return; // serial and quick: rank 0 does it
      const SurfaceHistory h    = SurfaceHistory::read(s.history);
      const auto           bins = bins_of(h, s, ctx.system.dimorphos_radius);
      log_record(s, h, bins.size());
      FloorOutput o{ctx.output};
      for (const ThetaBin &b : bins)
        {
          const BinMotion m    = bin_motion(b, h, s, ctx.system);
          double          vmax = 0;
          for (double x : m.v)
            vmax = std::max(vmax, std::abs(x));
          if (!(vmax > 0))
            write_bin_at_rest(b, m, s, h.time.back(), o);
          else
            write_shaken_bin(b, m, h.time, s, o);
        }
      o.table.write(ctx.output.file("floor_bins.csv"));
      write_file_atomically(ctx.output.file("floor_summary.json"),
                            floor_summary(s, h, bins.size(), o.counts));
      log_totals(s, bins.size(), o.counts);
    }
  } // namespace

  std::string
  FloorBin::name() const
  {
    return fmt("theta_%05.1f", theta_deg);
  }

  std::vector<FloorBin>
  read_floor_bins(const std::string &path)
  {
    const CsvTable t(path);
    t.require({"theta_deg", "theta_low_deg", "theta_high_deg", "area_m2", "gravity_m_s2",
               "window_start_s", "window_end_s", "delay_s", "peak_velocity_m_s",
               "peak_outward_acceleration_m_s2", "peak_inward_acceleration_m_s2",
               "lowest_displacement_m", "final_displacement_m", "truncated", "run_dem",
               "crater_fraction", "final_velocity_m_s"});
    if (t.rows() == 0)
      throw InputError("'" + path + "' lists no bins.");
    std::vector<FloorBin> out(t.rows());
    for (std::size_t k = 0; k < t.rows(); ++k)
      {
        FloorBin &b = out[k];
        auto      c = [&](const char *name) {
          return t.column(name)[k];
        };
        b.theta_deg = c("theta_deg"), b.lo_deg = c("theta_low_deg"), b.hi_deg = c("theta_high_deg");
        b.area_m2 = c("area_m2"), b.gravity = c("gravity_m_s2");
        b.window_start = c("window_start_s"), b.window_end = c("window_end_s");
        b.delay = c("delay_s"), b.peak_velocity = c("peak_velocity_m_s");
        b.peak_outward_acceleration = c("peak_outward_acceleration_m_s2");
        b.peak_inward_acceleration  = c("peak_inward_acceleration_m_s2");
        b.lowest_displacement       = c("lowest_displacement_m");
        b.final_displacement        = c("final_displacement_m");
        b.truncated = c("truncated") != 0, b.run_dem = c("run_dem") != 0;
        b.crater_fraction = c("crater_fraction");
        b.final_velocity  = c("final_velocity_m_s");
        auto row          = [&](const std::string &why) {
          return InputError("'" + path + "', data row " + std::to_string(k + 1) + ": " + why);
        };
        if (!(b.theta_deg >= b.lo_deg && b.theta_deg <= b.hi_deg && b.lo_deg >= 0 &&
              b.hi_deg <= 180))
          throw row("theta_deg must lie in [theta_low_deg, theta_high_deg] within 0..180.");
        if (!(b.area_m2 > 0) || !(b.gravity > 0))
          throw row("area_m2 and gravity_m_s2 must be positive.");
        if (!(b.crater_fraction >= 0 && b.crater_fraction <= 1))
          throw row("crater_fraction must lie in [0, 1].");
        if (!(b.window_end > b.window_start) || !(b.delay > 0))
          throw row("the window must have window_end_s > window_start_s and a positive delay_s.");
        if (k > 0 && !(b.theta_deg > out[k - 1].theta_deg))
          throw row("bins must be sorted by increasing theta_deg.");
      }
    return out;
  }

  Stage
  make_floor_stage()
  {
    Stage s;
    s.name        = "floor";
    s.purpose     = "coupling wave -> dem: each theta bin's floor-motion table and local gravity";
    s.parallelism = "serial (rank 0; a second).";
    s.declare     = declare_floor_settings;
    // The aggregate source is no earlier stage's output: it is checked in
    // full before any work.
    s.check_parameters = [](const Parameters &p, const System &system) {
      const FloorSettings s = parse_floor_settings(p);
      if (s.aggregate)
        check_aggregate(p, system, s);
    };
    s.check = [](const Parameters &p, const System &system) {
      const FloorSettings s = parse_floor_settings(p);
      if (s.aggregate)
        return check_aggregate(p, system, s);
      try
        {
          const H5Reader probe(s.history);
        }
      catch (const InputError &e)
        {
          throw p.error(F + "Surface history", e.what());
        }
    };
    s.run = run;
    return s;
  }
} // namespace cocoa::coupling
