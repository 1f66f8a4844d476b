#include "coupling/floor_stage.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/aggregate_source.h"
#include "coupling/crater_zone.h"
#include "coupling/fixed_width_bins.h"
#include "coupling/floor_pulse.h"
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
    const std::string F = "Coupling/Floor/";

    struct FloorSettings
    {
      std::string         history;
      /// Coupling/Floor/Source = aggregate: the aggregate run's folder, the
      /// width of its bins [deg]; max_depth is then the aggregate's entry.
      bool                aggregate = false;
      std::string         aggregate_run;
      double              bin_width = 10;
      double              max_depth = 1;
      unsigned int        stride    = 1;
      PulseWindowSettings window;
      double              interval = 1e-4, delay = 1e-3;
      bool                local_gravity = true;
      double              gravity       = 0;
      bool                exclude_crater = true;
      double              crater_radius  = 15; ///< [m]
    };

    FloorSettings
    parse(const Parameters &p)
    {
      FloorSettings s;
      s.history               = p.get(F + "Surface history");
      s.max_depth             = p.non_negative(F + "Receiver depth");
      s.aggregate             = p.get(F + "Source") == "aggregate";
      if (s.aggregate)
        {
          s.aggregate_run = p.get(F + "Aggregate/Run");
          if (s.aggregate_run.empty())
            throw p.error(F + "Aggregate/Run",
                          "'Coupling/Floor/Source = aggregate' needs the folder of a cocoa-dem "
                          "aggregate run.");
          s.history   = AggregateRun(s.aggregate_run).history;
          s.max_depth = p.non_negative(F + "Aggregate/Receiver depth");
          s.bin_width = p.positive(F + "Aggregate/Bin width");
          if (!divides_half_circle(s.bin_width))
            throw p.error(F + "Aggregate/Bin width",
                          "must divide 180 deg into a whole number of bins (e.g. 5, 10, 15, 30).");
        }
      s.stride                = static_cast<unsigned int>(p.get_integer(F + "Ring stride"));
      s.window.quiet_fraction = p.in_open_interval(F + "Quiet fraction", 0, 1, "a fraction");
      s.window.quiet_duration = p.positive(F + "Quiet duration");
      s.window.taper          = p.non_negative(F + "Taper");
      const std::string end   = p.get(F + "Truncated pulse end");
      s.window.taper_truncated_end = end == "taper";
      s.exclude_crater        = p.get_bool(F + "Exclude crater zone");
      s.crater_radius         = crater_radius(p);
      if (s.window.taper > s.window.quiet_duration)
        throw p.error(F + "Taper", "the taper must not be longer than 'Quiet duration' (" +
                                     p.get(F + "Quiet duration") + " s): it lies inside the quiet stretches.");
      s.interval = p.positive(F + "Table interval");
      s.delay    = p.positive(F + "Delay");
      const std::string g = p.get(F + "Gravity");
      if (g == "local")
        s.local_gravity = true;
      else
        {
          s.local_gravity = false;
          char *end       = nullptr;
          s.gravity       = std::strtod(g.c_str(), &end);
          if (end == g.c_str() || *end != '\0' || !(s.gravity > 0))
            throw p.error(F + "Gravity", "expected 'local' or a positive number (m/s^2).");
        }
      return s;
    }

    void
    declare(ParameterHandler &prm)
    {
      using namespace Patterns;
      auto d = [&](const std::string &name, const std::string &def, const PatternBase &pat,
                   const std::string &unit, const std::string &doc) {
        cocoa::declare(prm, F + name, def, pat, unit, doc);
      };
      d("Source", "wave", Selection("wave|aggregate"), "-",
        "Where the floor motion comes from: 'wave', the continuum wave stage's "
        "receivers (rings of equal theta; 'Surface history'); 'aggregate', the "
        "near-surface grains of a cocoa-dem rubble-pile aggregate run "
        "('Aggregate/Run'), binned in theta by 'Aggregate/Bin width' (the pipeline "
        "then does not run its wave stage; doc/pipeline.md).");
      d("Surface history", "results/wave/surface_history.h5", Anything(), "path",
        "The wave stage's surface_history.h5 (the pipeline sets it to its wave "
        "stage's output). Not used with 'Source = aggregate'.");
      d("Aggregate/Run", "", Anything(), "path",
        "With 'Source = aggregate': the output folder of a cocoa-dem run with "
        "'DEM/Mode = aggregate' (its surface_history.h5 and system.json are read; "
        "its body must be this file's System/Dimorphos and its momentum System/"
        "Projectile's).");
      d("Aggregate/Bin width", "10", Double(0, 180), "deg",
        "With 'Source = aggregate': the surface is cut into bands of this width in "
        "theta (it must divide 180); a band's floor motion is the pointwise median "
        "of the radial velocity of the grains whose theta falls in it. A band "
        "without a grain stops the run before any work.");
      d("Aggregate/Receiver depth", "7", Double(0), "m",
        "With 'Source = aggregate': grains whose centre lies at most this deep "
        "below the aggregate's sphere enter a band's median (grain centres lie "
        "about a grain radius deep; the aggregate's own receivers are those within "
        "DEM/Aggregate/Receivers/Depth, 7 m by default).");
      d("Receiver depth", "1", Double(0), "m",
        "Receivers at most this deep below the surface enter a bin's median "
        "history (the regolith layer is centimetres thick: the nominal wave "
        "stage's levels are 0, 3.5 and 7 m, so only the surface ones).");
      d("Ring stride", "1", Integer(1), "-",
        "Use every n-th ring of receivers as a bin (1: every ring); each bin "
        "stands for the band between the midpoints to its neighbours.");
      d("Quiet fraction", "0.1", Double(0, 1), "-",
        "The main pulse is bounded by the nearest stretches where the median "
        "|v_r| stays below this fraction of its peak ...");
      d("Quiet duration", "0.1", Double(0), "s", "... for at least this long.");
      d("Taper", "0.05", Double(0), "s",
        "sin^2 taper at each end of the window, inside the quiet stretches, so "
        "that the table starts and ends at rest (it adds at most quiet fraction x "
        "peak |v| x pi / (2 taper) to the floor's acceleration there).");
      d("Truncated pulse end", "hold", Selection("hold|taper"), "-",
        "A pulse that the wave record cuts off (the floor still moving at the "
        "record's end): 'hold' ends its table at the floor's last velocity, which "
        "the DEM box keeps (no deceleration that the wave did not compute; "
        "launches after the record are missed); 'taper' brings it to rest within "
        "'Taper', decelerating the floor by about v_end pi / (2 taper), which "
        "launches grains the record does not (the two bound what a longer record "
        "would give; doc/pipeline.md).");
      d("Exclude crater zone", "true", Bool(), "-",
        "Bins inside Coupling/Crater/Radius run no DEM box and a bin straddling "
        "it lofts only its regolith outside (the crater's regolith is excavated: "
        "crater ejecta). false: every bin is shaken as the wave stage says.");
      d("Table interval", "1e-4", Double(0), "s",
        "Row spacing of the floor table (the wave's samples are interpolated by "
        "cubic Hermite segments; the DEM interpolates the table linearly).");
      d("Delay", "1e-3", Double(0), "s",
        "The table holds the floor at rest for this long before the window "
        "starts.");
      d("Gravity", "local", Anything(), "m/s^2",
        "Gravity of each bin's DEM box: 'local' (the mean over the bin's band of "
        "the normal component of Dimorphos' self-gravity, Didymos' tide and the "
        "centrifugal term of the synchronous rotation) or a number.");
      declare_crater_radius(prm);
    }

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

    void
    run(RunContext &ctx)
    {
      const FloorSettings s = parse(ctx.parameters);
      if (!ctx.verbose)
        return; // serial and quick: rank 0 does it
      std::ostream &       log = std::cout;
      const SurfaceHistory h   = SurfaceHistory::read(s.history);
      const auto           bins = bins_of(h, s, ctx.system.dimorphos_radius);
      log << "floor: " << h.nr << " receivers, " << h.nt << " samples to t = " << h.time.back()
          << " s from " << s.history << "; " << bins.size()
          << " theta bins (median over the receivers at most " << s.max_depth
          << (s.aggregate ? " m deep in each " + fmt("%g", s.bin_width) +
                              " deg band: the aggregate's grains)\n" :
                            " m deep on each ring)\n");
      CsvWriter table({"theta_deg", "theta_low_deg", "theta_high_deg", "area_m2",
                       "n_receivers", "gravity_m_s2", "gravity_min_m_s2", "gravity_max_m_s2",
                       "window_start_s", "window_end_s", "delay_s", "peak_time_s",
                       "peak_velocity_m_s", "peak_outward_acceleration_m_s2",
                       "peak_inward_acceleration_m_s2", "lowest_displacement_m",
                       "final_displacement_m", "truncated", "run_dem", "crater_fraction",
                       "final_velocity_m_s"});
      std::size_t n_run = 0, n_truncated = 0, n_crater = 0;
      std::string skipped, in_crater;
      for (const ThetaBin &b : bins)
        {
          const double f_crater =
            s.exclude_crater ? crater_area_fraction(b.lo_deg, b.hi_deg, s.crater_radius,
                                                    ctx.system.dimorphos_radius)
                             : 0.0;
          std::vector<std::vector<double>> hist;
          for (std::size_t r : b.receivers)
            hist.push_back(h.velocity_history(r));
          const std::vector<double> v = pointwise_median(hist);
          const BandGravity         bg = band_gravity(ctx.system, b.lo_deg, b.hi_deg);
          double                    vmax = 0;
          for (double x : v)
            vmax = std::max(vmax, std::abs(x));
          if (!(vmax > 0))
            {
              // The wave has not reached this ring within the record: the
              // floor rests (a table of rest; the DEM is skipped).
              FloorBin fb;
              fb.theta_deg = b.theta_deg;
              FloorTableRows rest;
              rest.time = {0, s.delay};
              rest.displacement = rest.velocity = rest.acceleration = {0, 0};
              write_file_atomically(ctx.output.file(fb.name() + ".csv"), rest.csv());
              const double g = s.local_gravity ? bg.mean : s.gravity;
              table.row({b.theta_deg, b.lo_deg, b.hi_deg, b.area_m2, double(b.receivers.size()), g,
                         bg.min, bg.max, 0, h.time.back(), s.delay, 0, 0, 0, 0, 0, 0, 1, 0,
                         f_crater, 0});
              skipped += (skipped.empty() ? "" : ", ") + fmt("%g", b.theta_deg);
              ++n_truncated;
              log << "floor: theta " << b.theta_deg
                  << " deg: at rest during the whole record (the wave has not arrived), DEM skipped\n";
              continue;
            }
          const PulseWindow    w    = find_main_pulse(h.time, v, s.window);
          const FloorTableRows rows = make_floor_table(h.time, v, w, s.window, s.interval, s.delay);
          const double         g    = s.local_gravity ? bg.mean : s.gravity;
          FloorBin fb;
          fb.theta_deg = b.theta_deg;
          const std::string name = fb.name();
          // A grain at rest on the floor leaves it only when the floor
          // accelerates downwards faster than g (doc/dem.md, test 3); the
          // wave stage's shaking criterion is the outward acceleration. A bin
          // is skipped only when neither reaches g.
          const bool lofts = std::max(rows.peak_inward_acceleration(),
                                      rows.peak_outward_acceleration()) >= g;
          // A bin wholly inside the crater is excavated, not shaken.
          const bool excavated = f_crater >= 1 - 1e-12;
          const bool run_dem   = lofts && !excavated;
          write_file_atomically(ctx.output.file(name + ".csv"), rows.csv());
          table.row({b.theta_deg, b.lo_deg, b.hi_deg, b.area_m2, double(b.receivers.size()), g,
                     bg.min, bg.max, w.t_start, w.t_end, s.delay, w.t_peak, rows.peak_velocity(),
                     rows.peak_outward_acceleration(), rows.peak_inward_acceleration(),
                     rows.lowest_displacement(), rows.final_displacement(),
                     w.truncated ? 1.0 : 0.0, run_dem ? 1.0 : 0.0, f_crater, rows.velocity.back()});
          n_run += run_dem;
          n_truncated += w.truncated;
          if (excavated)
            {
              in_crater += (in_crater.empty() ? "" : ", ") + fmt("%g", b.theta_deg);
              ++n_crater;
            }
          else if (!lofts)
            skipped += (skipped.empty() ? "" : ", ") + fmt("%g", b.theta_deg);
          char buf[400];
          std::snprintf(buf, sizeof buf,
                        "floor: theta %5.1f deg: %zu receivers, window %.3f-%.3f s%s, peak "
                        "outward v %.3g m/s, accel. +%.3g / -%.3g m/s^2, dip %.3g m, "
                        "g %.4g m/s^2%s%s\n",
                        b.theta_deg, b.receivers.size(), w.t_start, w.t_end,
                        w.truncated ? " (cut by the record's end)" : "", rows.peak_velocity(),
                        rows.peak_outward_acceleration(), rows.peak_inward_acceleration(),
                        -rows.lowest_displacement(), g,
                        excavated ? ": inside the crater (excavated), DEM skipped"
                        : lofts   ? ""
                                  : ": too weak to loft anything (|a| < g), DEM skipped",
                        f_crater > 0 && !excavated
                          ? fmt(" (%.0f %% of its area inside the crater, not lofted)", 100 * f_crater).c_str()
                          : "");
          log << buf;
        }
      table.write(ctx.output.file("floor_bins.csv"));
      JsonObject j;
      j.add("source", s.aggregate ? "aggregate" : "wave");
      if (s.aggregate)
        j.add("aggregate_run", s.aggregate_run)
          .add("bin_width_deg", s.bin_width)
          .add("max_peak_vr_m_s", max_radial_velocity(h));
      j.add("surface_history", s.history)
        .add("n_bins", double(bins.size()))
        .add("n_bins_run", double(n_run))
        .add("n_bins_skipped", double(bins.size() - n_run))
        .add("skipped_theta_deg", skipped)
        .add("n_bins_in_crater", double(n_crater))
        .add("crater_theta_deg", in_crater)
        .add("crater_radius_m", s.exclude_crater ? s.crater_radius : 0.0)
        .add("truncated_pulse_end", s.window.taper_truncated_end ? "taper" : "hold")
        .add("n_bins_truncated", double(n_truncated))
        .add("record_end_s", h.time.back())
        .add("median_over",
             s.aggregate ? "the radial velocity of the aggregate's grains whose theta falls in the "
                           "bin's band and whose centre is at most " +
                             fmt("%g", s.max_depth) + " m deep, pointwise in time" :
                           "the radial velocity of the receivers of the bin's ring at most " +
                             fmt("%g", s.max_depth) + " m deep (all azimuths), pointwise in time");
      write_file_atomically(ctx.output.file("floor_summary.json"), j.str());
      log << "floor: " << n_run << " of " << bins.size() << " bins shaken enough to run the DEM"
          << (skipped.empty() ? "" : "; skipped (|a| < g): theta = " + skipped + " deg")
          << (in_crater.empty() ? "" : "; inside the crater: theta = " + in_crater + " deg")
          << (n_truncated ? "; " + std::to_string(n_truncated) +
                              " bins' pulses are cut by the end of the wave record (" +
                              (s.window.taper_truncated_end ? "tapered to rest"
                                                            : "held at their last velocity") +
                              "; raise Wave/Time stepping/End time)"
                          : "")
          << std::endl;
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
        auto      c = [&](const char *name) { return t.column(name)[k]; };
        b.theta_deg = c("theta_deg"), b.lo_deg = c("theta_low_deg"), b.hi_deg = c("theta_high_deg");
        b.area_m2 = c("area_m2"), b.gravity = c("gravity_m_s2");
        b.window_start = c("window_start_s"), b.window_end = c("window_end_s");
        b.delay = c("delay_s"), b.peak_velocity = c("peak_velocity_m_s");
        b.peak_outward_acceleration = c("peak_outward_acceleration_m_s2");
        b.peak_inward_acceleration  = c("peak_inward_acceleration_m_s2");
        b.lowest_displacement = c("lowest_displacement_m");
        b.final_displacement  = c("final_displacement_m");
        b.truncated = c("truncated") != 0, b.run_dem = c("run_dem") != 0;
        b.crater_fraction = c("crater_fraction");
        b.final_velocity  = c("final_velocity_m_s");
        auto row = [&](const std::string &why) {
          return InputError("'" + path + "', data row " + std::to_string(k + 1) + ": " + why);
        };
        if (!(b.theta_deg >= b.lo_deg && b.theta_deg <= b.hi_deg && b.lo_deg >= 0 && b.hi_deg <= 180))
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
    s.declare     = declare;
    // The aggregate source is no earlier stage's output: it is checked in
    // full before any work.
    s.check_parameters = [](const Parameters &p, const System &system) {
      const FloorSettings s = parse(p);
      if (s.aggregate)
        check_aggregate(p, system, s);
    };
    s.check = [](const Parameters &p, const System &system) {
      const FloorSettings s = parse(p);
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
