#include "coupling/floor_settings.h"

#include "coupling/aggregate_source.h"
#include "coupling/crater_zone.h"
#include "coupling/fixed_width_bins.h"

#include <cstdlib>

namespace cocoa::coupling
{
  namespace
  {
    const std::string &F = floor_section;
  }

  void
  declare_floor_settings(ParameterHandler &prm)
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

  FloorSettings
  parse_floor_settings(const Parameters &p)
  {
    FloorSettings s;
    s.history   = p.get(F + "Surface history");
    s.max_depth = p.non_negative(F + "Receiver depth");
    s.aggregate = p.get(F + "Source") == "aggregate";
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
    s.stride                     = static_cast<unsigned int>(p.get_integer(F + "Ring stride"));
    s.window.quiet_fraction      = p.in_open_interval(F + "Quiet fraction", 0, 1, "a fraction");
    s.window.quiet_duration      = p.positive(F + "Quiet duration");
    s.window.taper               = p.non_negative(F + "Taper");
    const std::string end        = p.get(F + "Truncated pulse end");
    s.window.taper_truncated_end = end == "taper";
    s.exclude_crater             = p.get_bool(F + "Exclude crater zone");
    s.crater_radius              = crater_radius(p);
    if (s.window.taper > s.window.quiet_duration)
      throw p.error(F + "Taper", "the taper must not be longer than 'Quiet duration' (" +
                                   p.get(F + "Quiet duration") +
                                   " s): it lies inside the quiet stretches.");
    s.interval          = p.positive(F + "Table interval");
    s.delay             = p.positive(F + "Delay");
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
} // namespace cocoa::coupling
