#include "dem/box_config.h"

#include "common/hash.h"
#include "dem/cohesion_settings.h"
#include "dem/floor_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cocoa::dem
{
  namespace
  {
    const std::string D = "DEM/";

    void
    bind_mode(ParameterBinding &b, DemMode &mode)
    {
      b.choice(D + "Mode", mode, {{"box", DemMode::box}, {"aggregate", DemMode::aggregate}}, "-",
               "box: the regolith box shaken from below (PHYSICS.md section 4); "
               "aggregate: the self-gravitating rubble pile of Dimorphos hit by "
               "the synthetic projectile (issue 8; doc/dem.md). Entries under "
               "Box, Floor, Walls, Gravity, Grains/Number and Density, Packing/ "
               "(except Seed, File, Stop after packing), Output/ (except Snapshot "
               "and Progress interval) and Time/ (except Safety factor and Steps "
               "per collision) are for the box; Aggregate/ for the aggregate.");
    }

    void
    bind_box_grains(ParameterBinding &b, BoxConfig &c)
    {
      b.integer(D + "Grains/Number", c.grains.count, Patterns::Integer(1), "-",
                "Number of grains in the box.");
      b.number(D + "Grains/Density", c.grains.density, positive(), "kg/m^3",
               "Grain material density.");
      BoxSettings &x = c.box;
      b.number(D + "Box/Length x", x.lx, positive(), "m", "Box footprint along x.");
      b.number(D + "Box/Length y", x.ly, positive(), "m", "Box footprint along y.");
      b.choice(D + "Box/Lateral boundaries", x.periodic, {{"periodic", true}, {"walls", false}},
               "-", "Periodic lateral boundaries, or four fixed walls.");
      b.flag(D + "Box/Lid", x.lid, "-",
             "Close the box with a wall at 'Lid height' (energy tests).");
      b.number(D + "Box/Lid height", x.lid_height, positive(), "m",
               "Height of the lid above the floor's rest position.");
      b.vector3(D + "Gravity", c.sim.gravity, "m/s^2",
                "Gravity vector (z is up; Dimorphos' own is about 5e-5).");
    }

    void
    bind_walls(ParameterBinding &b, ContactSettings &k)
    {
      b.number(D + "Walls/Young modulus", k.wall_young, positive(), "Pa",
               "Y of the floor, walls and lid (grain-wall contacts are Hertz with "
               "the combined modulus).");
      b.number(D + "Walls/Poisson ratio", k.wall_poisson, closed(-1, 0.5), "-", "nu of the walls.");
      b.number(D + "Walls/Damping constant", k.wall_damping, non_negative(), "s",
               "A of grain-wall contacts (0: elastic, PHYSICS.md section 4).");
      b.number(D + "Walls/Friction coefficient", k.wall_friction, non_negative(), "-",
               "Coulomb friction of grain-wall contacts.");
    }

    void
    bind_floor(ParameterBinding &b, FloorSettings &f)
    {
      b.choice(D + "Floor/Driver", f.table, {{"sin2 pulse", false}, {"table", true}}, "-",
               "Floor motion: h = A sin^2(pi (t - t0) / (2P)) or a table file.");
      b.number(D + "Floor/Amplitude", f.amplitude, non_negative(), "m", "A_f of the pulse.");
      b.number(D + "Floor/Half duration", f.half_duration, positive(), "s",
               "P: the floor rises by A_f over P, then holds.");
      b.number(D + "Floor/Delay", f.delay, non_negative(), "s", "t0: start of the pulse.");
      b.flag(D + "Floor/Return to rest", f.return_to_rest, "-",
             "After rising, return the floor to rest over a further P.");
      b.text(D + "Floor/Table file", f.table_file, "path",
             "CSV time_s,displacement_m,velocity_m_s (Driver = table).");
      b.number(D + "Floor/Glued layer height", f.glued_height, non_negative(), "m",
               "Grains whose centre lies below this height are glued to the floor "
               "(the lowest layer).");
    }

    void
    bind_box_time(ParameterBinding &b, BoxConfig &c)
    {
      b.number(D + "Time/End time", c.end_time, positive(), "s", "Simulated duration.");
      b.number(D + "Time/Time step", c.time_step, non_negative(), "s",
               "Step (0: the stability limit). A step above the limit is refused.");
      b.number(D + "Time/Maximum impact speed", c.packing_v_max, positive(), "m/s",
               "Fastest expected impact for the collision-duration limit (the "
               "floor's peak speed is used if larger).");
    }

    void
    bind_box_packing(ParameterBinding &b, PackingSettings &k)
    {
      const std::string K = D + "Packing/";
      b.number(K + "Deposition gravity", k.gravity, positive(), "m/s^2",
               "Gravity while the grains settle from a loose lattice.");
      b.number(K + "Deposition stiffness factor", k.stiffness_factor, closed(0, 1), "-",
               "Young moduli are scaled by this while depositing (larger steps).");
      b.number(K + "Deposition damping constant", k.damping, non_negative(), "s",
               "A while depositing.");
      b.number(K + "Deposition drag", k.drag, non_negative(), "1/s",
               "Global drag -gamma v while depositing.");
      b.number(K + "Deposition threshold", k.threshold, positive(), "-",
               "Deposition ends when the mean kinetic energy per grain is below "
               "this times m g r (mean mass and radius, deposition gravity).");
      b.number(K + "Relaxation drag", k.relax_drag, non_negative(), "1/s",
               "Global drag while relaxing with the real moduli and gravity.");
      // "1e-2", as declared before the binding (the parameter texts are
      // hashed into run identities).
      b.number(K + "Relaxation threshold", k.relax_threshold, positive(), "-",
               "Relaxation ends when the mean kinetic energy per grain is below "
               "this times m g r with the run's gravity.",
               "1e-2");
      b.number(K + "Maximum time", k.max_time, positive(), "s",
               "Longest simulated time of each packing phase (else the run fails).");
    }

    void
    bind_box_output(ParameterBinding &b, OutputSettings &o)
    {
      const std::string O = D + "Output/";
      b.number(O + "Quantile interval", o.quantile_interval, positive(), "s",
               "Cadence of quantiles.csv rows.");
      b.number(O + "Histogram minimum speed", o.hist_min, positive(), "m/s",
               "Lowest edge of the log-spaced launch-speed histogram.");
      b.number(O + "Histogram maximum speed", o.hist_max, positive(), "m/s",
               "Highest edge of the launch-speed histogram.");
      b.integer(O + "Histogram bins", o.bins, Patterns::Integer(1), "-",
                "Bins of the launch-speed histogram.");
      b.number(O + "Launch height", o.launch_height, positive(), "m",
               "A grain has left the bed when it is out of contact and its centre "
               "is this far above the bed surface (99th percentile of z + r at "
               "t = 0, moved with the floor). Its launch state is where it lost "
               "its last contact.");
      b.number(O + "Ballistic height", o.ballistic_height, positive(), "m",
               "Grains this far above the bed surface fly ballistically (no "
               "collisions in flight).");
    }

    // Launch removal (issue 19; doc/dem.md, "Launches recorded without flying")
    void
    bind_removal(ParameterBinding &b, LaunchRemovalSettings &r)
    {
      const std::string R = D + "Launch removal/";
      b.flag(R + "Enabled", r.enabled, "-",
             "Record a grain or a contact-connected cluster that has left the bed "
             "(touching neither the floor, a wall nor a glued grain; its lowest centre "
             "above the launch height; rising faster than every grain below its top "
             "and than the floor will still rise) and take it "
             "out of the contact computation (it flies ballistically); end the run "
             "once the floor's table or pulse is over and the bed's kinetic energy in "
             "the floor's frame has fallen below 'End energy fraction' of its peak "
             "('Time/End time' is then the latest end). false: every grain flies "
             "until 'Time/End time'.");
      b.number(R + "Check interval", r.check_interval, positive(), "s",
               "Simulated time between two searches for clusters that left the bed "
               "(and two tests of the end criterion).");
      b.number(R + "End energy fraction", r.energy_fraction, positive_at_most(1), "-",
               "The run ends at the first check after the floor's table or pulse "
               "ended at which the kinetic energy (translation and rotation) of the "
               "grains neither glued nor removed, in the floor's frame (velocities "
               "relative to the floor's vertical velocity then; a held table's floor "
               "moves on uniformly), is at most this fraction of its peak: the "
               "largest floor-frame energy at the checks before.");
    }

    /// The checks that involve more than one entry.
    void
    check_box(const Parameters &p, const BoxConfig &c)
    {
      if (c.grains.r_max < c.grains.r_min)
        throw p.error(D + "Grains/Maximum radius", "must not be smaller than 'Minimum radius' (" +
                                                     p.get(D + "Grains/Minimum radius") + ").");
      const double cell = 2 * c.grains.r_max + c.sim.skin;
      if (c.box.periodic && (c.box.lx < 3 * cell || c.box.ly < 3 * cell))
        throw p.error(D + "Box/Length x",
                      "a periodic box needs sides of at least 3 (2 r_max + skin) = " +
                        std::to_string(3 * cell) + " m.");
      if (!(c.sim.gravity.z < 0))
        throw p.error(D + "Gravity", "the vertical component must be negative "
                                     "(z is up; grains settle on the floor).");
      if (c.floor.table && c.floor.table_file.empty())
        throw p.error(D + "Floor/Table file", "Driver = table needs a floor-motion table file.");
      if (c.output.hist_max <= c.output.hist_min)
        throw p.error(D + "Output/Histogram maximum speed",
                      "must exceed 'Histogram minimum speed'.");
      if (c.output.ballistic_height <= c.output.launch_height)
        throw p.error(D + "Output/Ballistic height",
                      "must exceed 'Launch height' (grains are recorded as "
                      "launched before they fly ballistically).");
      if (c.removal.enabled && std::abs(c.sim.gravity.x) + std::abs(c.sim.gravity.y) > 0)
        throw p.error(D + "Gravity", "launch removal needs a vertical gravity (x and y "
                                     "components zero).");
    }

    /// The floor's fastest speed: the pulse's, or the table's.
    double
    peak_floor_speed(const Parameters &p, const FloorSettings &f)
    {
      if (!f.table)
        return f.amplitude * M_PI / (2 * f.half_duration);
      try
        {
          return FloorTable(f.table_file).peak_speed();
        }
      catch (const InputError &e)
        {
          throw p.error(D + "Floor/Table file", e.what());
        }
    }

    /// The step limit, and the step in use (refused above the limit).
    void
    set_time_step(const Parameters &p, BoxConfig &c)
    {
      c.v_max = std::max(c.packing_v_max, peak_floor_speed(p, c.floor));
      c.limit = time_step_limit(c.sim.contact, c.grains.r_min, c.grains.density, c.v_max, c.safety,
                                c.steps_per_collision);
      if (c.time_step > c.limit.limit)
        {
          std::ostringstream os;
          os << "the step exceeds the stability limit " << c.limit.limit << " s (Rayleigh time "
             << c.limit.rayleigh << " s x safety factor " << c.safety << ", shortest collision "
             << c.limit.collision << " s / " << c.steps_per_collision << " steps, at impact speed "
             << c.v_max << " m/s).";
          throw p.error(D + "Time/Time step", os.str());
        }
      c.sim.dt = c.time_step > 0 ? c.time_step : c.limit.limit;
    }

    /// The packing depends on these entries only. The damping constants of
    /// the run are not among them: damping does not change which
    /// configurations are static, so a packing serves runs of any damping
    /// (the deposition uses its own damping entry).
    std::string
    packing_hash(const Parameters &p)
    {
      std::string key;
      for (const char *e : {"Grains/Number",
                            "Grains/Minimum radius",
                            "Grains/Maximum radius",
                            "Grains/Radius distribution",
                            "Grains/Power-law index",
                            "Grains/Density",
                            "Box/Length x",
                            "Box/Length y",
                            "Box/Lateral boundaries",
                            "Box/Lid",
                            "Box/Lid height",
                            "Gravity",
                            "Contact/Law",
                            "Contact/Young modulus",
                            "Contact/Poisson ratio",
                            "Contact/Normal stiffness",
                            "Contact/Restitution coefficient",
                            "Contact/Stiffness ratio",
                            "Contact/Friction coefficient",
                            "Contact/Tangential damping ratio",
                            "Contact/Rolling friction coefficient",
                            "Contact/Rotation",
                            "Walls/Young modulus",
                            "Walls/Poisson ratio",
                            "Walls/Friction coefficient",
                            "Neighbour search/Skin",
                            "Time/Maximum impact speed",
                            "Time/Safety factor",
                            "Time/Steps per collision",
                            "Packing/Seed",
                            "Packing/Deposition gravity",
                            "Packing/Deposition stiffness factor",
                            "Packing/Deposition damping constant",
                            "Packing/Deposition drag",
                            "Packing/Deposition threshold",
                            "Packing/Relaxation drag",
                            "Packing/Relaxation threshold",
                            "Packing/Maximum time"})
        key += std::string(e) + "=" + p.get(D + e) + "\n";
      return hash_string(key);
    }
  } // namespace

  void
  bind_box(ParameterBinding &b, BoxConfig &c)
  {
    bind_mode(b, c.mode);
    bind_shared(b, {c.requested_threads, c.grains.r_min, c.grains.r_max, c.grains.power_law,
                    c.grains.power_index, c.sim.contact, c.sim.skin, c.safety,
                    c.steps_per_collision, c.packing.seed, c.packing.file, c.packing.only,
                    c.output.snapshot_interval, c.output.progress_interval, c.checkpoint_interval,
                    c.resume, c.checkpoint_at_signal});
    bind_box_grains(b, c);
    bind_walls(b, c.sim.contact);
    bind_cohesion(b, D, c.sim.contact.cohesion);
    bind_floor(b, c.floor);
    bind_box_time(b, c);
    bind_box_packing(b, c.packing);
    bind_box_output(b, c.output);
    bind_removal(b, c.removal);
  }

  void
  declare_box(ParameterHandler &prm)
  {
    ParameterBinding b(prm);
    BoxConfig        defaults;
    bind_box(b, defaults);
  }

  BoxConfig
  read_box(const Parameters &p)
  {
    BoxConfig        c;
    ParameterBinding b(p);
    bind_box(b, c);
    check_box(p, c);
    c.sim.threads           = resolved_threads(c.requested_threads);
    c.sim.domain.lx         = c.box.lx;
    c.sim.domain.ly         = c.box.ly;
    c.sim.domain.periodic   = c.box.periodic;
    c.sim.domain.lid        = c.box.lid;
    c.sim.domain.lid_height = c.box.lid_height;
    c.sim.ballistic_height  = c.output.ballistic_height;
    set_time_step(p, c);
    check_cohesion(p, D, c.sim.contact.cohesion, c.sim.skin);
    c.packing_hash = packing_hash(p);
    return c;
  }

  DemMode
  read_mode(const Parameters &p)
  {
    DemMode          mode = DemMode::box;
    ParameterBinding b(p);
    bind_mode(b, mode);
    return mode;
  }
} // namespace cocoa::dem
