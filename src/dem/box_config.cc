#include "dem/box_config.h"

#include "common/hash.h"
#include "dem/cohesion_settings.h"
#include "dem/floor_table.h"

#include <omp.h>

#include <cmath>
#include <sstream>

namespace cocoa::dem
{
  ContactSettings
  read_grain_contact(const Parameters &p, const std::string &D)
  {
    ContactSettings k;
    k.law     = contact_law_from_name(p.get(D + "Contact/Law"));
    k.young   = p.positive(D + "Contact/Young modulus");
    k.poisson = p.get_double(D + "Contact/Poisson ratio");
    k.damping = p.non_negative(D + "Contact/Damping constant");
    k.normal_stiffness = p.positive(D + "Contact/Normal stiffness");
    k.restitution = p.in_open_interval(D + "Contact/Restitution coefficient", 0.14, 1,
                                       "the restitution coefficient of the linear law "
                                       "(with F_n >= 0 and zeta < 1)");
    k.stiffness_ratio    = p.positive(D + "Contact/Stiffness ratio");
    k.friction           = p.non_negative(D + "Contact/Friction coefficient");
    k.tangential_damping = p.non_negative(D + "Contact/Tangential damping ratio");
    k.rolling_friction   = p.non_negative(D + "Contact/Rolling friction coefficient");
    k.rotation           = p.get_bool(D + "Contact/Rotation");
    return k;
  }

  void
  declare_box(ParameterHandler &prm)
  {
    using P = Patterns::Double;
    const std::string D = "DEM/";
    declare(prm, D + "Mode", "box", Patterns::Selection("box|aggregate"), "-",
            "box: the regolith box shaken from below (PHYSICS.md section 4); "
            "aggregate: the self-gravitating rubble pile of Dimorphos hit by "
            "the synthetic projectile (issue 8; doc/dem.md). Entries under "
            "Box, Floor, Walls, Gravity, Grains/Number and Density, Packing/ "
            "(except Seed, File, Stop after packing), Output/ (except Snapshot "
            "and Progress interval) and Time/ (except Safety factor and Steps "
            "per collision) are for the box; Aggregate/ for the aggregate.");
    declare(prm, D + "Threads", "0", Patterns::Integer(0), "-",
            "OpenMP threads of the DEM (0: all cores). Results do not depend "
            "on it.");
    // Grains
    declare(prm, D + "Grains/Number", "3000", Patterns::Integer(1), "-",
            "Number of grains in the box.");
    declare(prm, D + "Grains/Minimum radius", "2e-4", P(0), "m",
            "Smallest grain radius.");
    declare(prm, D + "Grains/Maximum radius", "5e-4", P(0), "m",
            "Largest grain radius.");
    declare(prm, D + "Grains/Radius distribution", "uniform",
            Patterns::Selection("uniform|power law"), "-",
            "Radii uniform between the limits, or a power law n(r) ~ r^index.");
    declare(prm, D + "Grains/Power-law index", "-3.5", P(), "-",
            "Index of the power-law radius distribution (number per radius).");
    declare(prm, D + "Grains/Density", "3000", P(0), "kg/m^3",
            "Grain material density.");
    // Box
    declare(prm, D + "Box/Length x", "0.01", P(0), "m", "Box footprint along x.");
    declare(prm, D + "Box/Length y", "0.01", P(0), "m", "Box footprint along y.");
    declare(prm, D + "Box/Lateral boundaries", "periodic",
            Patterns::Selection("periodic|walls"), "-",
            "Periodic lateral boundaries, or four fixed walls.");
    declare(prm, D + "Box/Lid", "false", Patterns::Bool(), "-",
            "Close the box with a wall at 'Lid height' (energy tests).");
    declare(prm, D + "Box/Lid height", "0.02", P(0), "m",
            "Height of the lid above the floor's rest position.");
    declare(prm, D + "Gravity", "0, 0, -1e-3", Patterns::List(P(), 3, 3, ","),
            "m/s^2", "Gravity vector (z is up; Dimorphos' own is about 5e-5).");
    // Contacts
    declare(prm, D + "Contact/Law", "hertz viscoelastic",
            Patterns::Selection("hertz viscoelastic|linear spring dashpot"), "-",
            "Normal contact law: viscoelastic Hertz (PHYSICS.md section 4) or "
            "linear spring-dashpot (constant restitution).");
    declare(prm, D + "Contact/Young modulus", "1e10", P(0), "Pa",
            "Y of the grain material (Hertz).");
    declare(prm, D + "Contact/Poisson ratio", "0.3", P(-1, 0.5), "-",
            "nu of the grain material.");
    declare(prm, D + "Contact/Damping constant", "2e-7", P(0), "s",
            "A of the viscoelastic Hertz law, F_n ~ xi^1.5 + A sqrt(xi) dxi/dt.");
    declare(prm, D + "Contact/Normal stiffness", "1e4", P(0), "N/m",
            "k_n of the linear spring-dashpot law.");
    declare(prm, D + "Contact/Restitution coefficient", "0.3", P(0.14, 1), "-",
            "Normal restitution of the linear spring-dashpot law (of the law "
            "with F_n >= 0; at least 0.14).");
    declare(prm, D + "Contact/Stiffness ratio", "0.2857142857", P(0), "-",
            "k_t / k_n of the linear spring-dashpot law.");
    declare(prm, D + "Contact/Friction coefficient", "0.6", P(0), "-",
            "Coulomb friction mu of grain-grain contacts, |F_t| <= mu F_n.");
    declare(prm, D + "Contact/Tangential damping ratio", "0", P(0), "-",
            "Tangential damping coefficient as a fraction of the normal one "
            "(LAMMPS's x_gamma,t).");
    declare(prm, D + "Contact/Rolling friction coefficient", "0", P(0), "-",
            "mu_r of a constant rolling-resistance torque mu_r R_eff F_n "
            "opposing the relative spin (0: off).");
    declare(prm, D + "Contact/Rotation", "true", Patterns::Bool(), "-",
            "Integrate grain rotation (false: grains only translate, as codes "
            "without rotation).");
    declare_cohesion(prm, D);
    declare(prm, D + "Walls/Young modulus", "5e9", P(0), "Pa",
            "Y of the floor, walls and lid (grain-wall contacts are Hertz with "
            "the combined modulus).");
    declare(prm, D + "Walls/Poisson ratio", "0.3", P(-1, 0.5), "-",
            "nu of the walls.");
    declare(prm, D + "Walls/Damping constant", "0", P(0), "s",
            "A of grain-wall contacts (0: elastic, PHYSICS.md section 4).");
    declare(prm, D + "Walls/Friction coefficient", "0.6", P(0), "-",
            "Coulomb friction of grain-wall contacts.");
    // Floor
    declare(prm, D + "Floor/Driver", "sin2 pulse",
            Patterns::Selection("sin2 pulse|table"), "-",
            "Floor motion: h = A sin^2(pi (t - t0) / (2P)) or a table file.");
    declare(prm, D + "Floor/Amplitude", "1e-3", P(0), "m", "A_f of the pulse.");
    declare(prm, D + "Floor/Half duration", "1e-3", P(0), "s",
            "P: the floor rises by A_f over P, then holds.");
    declare(prm, D + "Floor/Delay", "1e-4", P(0), "s", "t0: start of the pulse.");
    declare(prm, D + "Floor/Return to rest", "false", Patterns::Bool(), "-",
            "After rising, return the floor to rest over a further P.");
    declare(prm, D + "Floor/Table file", "", Patterns::Anything(), "path",
            "CSV time_s,displacement_m,velocity_m_s (Driver = table).");
    declare(prm, D + "Floor/Glued layer height", "5e-4", P(0), "m",
            "Grains whose centre lies below this height are glued to the floor "
            "(the lowest layer).");
    // Time
    declare(prm, D + "Time/End time", "3e-3", P(0), "s", "Simulated duration.");
    declare(prm, D + "Time/Time step", "0", P(0), "s",
            "Step (0: the stability limit). A step above the limit is refused.");
    declare(prm, D + "Time/Safety factor", "0.2", P(0, 1), "-",
            "S: the step may not exceed S times the Rayleigh time of the "
            "smallest grain.");
    declare(prm, D + "Time/Steps per collision", "20", P(1), "-",
            "N: the step may not exceed the shortest collision duration / N.");
    declare(prm, D + "Time/Maximum impact speed", "2", P(0), "m/s",
            "Fastest expected impact for the collision-duration limit (the "
            "floor's peak speed is used if larger).");
    declare(prm, D + "Neighbour search/Skin", "1e-4", P(0), "m",
            "Verlet skin; the list is rebuilt when a grain moved skin/2.");
    // Packing
    declare(prm, D + "Packing/Seed", "1", Patterns::Integer(0), "-",
            "Seed of the random radii and initial positions.");
    declare(prm, D + "Packing/File", "", Patterns::Anything(), "path",
            "A packing.h5 of an earlier run to start from (it must have been "
            "made with the same grain, box, contact and packing entries). If "
            "empty or missing, the packing is made and written to the output "
            "directory.");
    declare(prm, D + "Packing/Stop after packing", "false", Patterns::Bool(), "-",
            "Only make (and write) the packing.");
    declare(prm, D + "Packing/Deposition gravity", "100", P(0), "m/s^2",
            "Gravity while the grains settle from a loose lattice.");
    declare(prm, D + "Packing/Deposition stiffness factor", "0.01", P(0, 1), "-",
            "Young moduli are scaled by this while depositing (larger steps).");
    declare(prm, D + "Packing/Deposition damping constant", "2e-6", P(0), "s",
            "A while depositing.");
    declare(prm, D + "Packing/Deposition drag", "50", P(0), "1/s",
            "Global drag -gamma v while depositing.");
    declare(prm, D + "Packing/Deposition threshold", "1e-4", P(0), "-",
            "Deposition ends when the mean kinetic energy per grain is below "
            "this times m g r (mean mass and radius, deposition gravity).");
    declare(prm, D + "Packing/Relaxation drag", "200", P(0), "1/s",
            "Global drag while relaxing with the real moduli and gravity.");
    declare(prm, D + "Packing/Relaxation threshold", "1e-2", P(0), "-",
            "Relaxation ends when the mean kinetic energy per grain is below "
            "this times m g r with the run's gravity.");
    declare(prm, D + "Packing/Maximum time", "2", P(0), "s",
            "Longest simulated time of each packing phase (else the run fails).");
    // Output
    declare(prm, D + "Output/Quantile interval", "1e-5", P(0), "s",
            "Cadence of quantiles.csv rows.");
    declare(prm, D + "Output/Snapshot interval", "0", P(0), "s",
            "Cadence of ParaView snapshots (0: first and last only).");
    declare(prm, D + "Output/Histogram minimum speed", "1e-4", P(0), "m/s",
            "Lowest edge of the log-spaced launch-speed histogram.");
    declare(prm, D + "Output/Histogram maximum speed", "10", P(0), "m/s",
            "Highest edge of the launch-speed histogram.");
    declare(prm, D + "Output/Histogram bins", "50", Patterns::Integer(1), "-",
            "Bins of the launch-speed histogram.");
    declare(prm, D + "Output/Launch height", "1e-3", P(0), "m",
            "A grain has left the bed when it is out of contact and its centre "
            "is this far above the bed surface (99th percentile of z + r at "
            "t = 0, moved with the floor). Its launch state is where it lost "
            "its last contact.");
    declare(prm, D + "Output/Ballistic height", "0.01", P(0), "m",
            "Grains this far above the bed surface fly ballistically (no "
            "collisions in flight).");
    declare(prm, D + "Output/Progress interval", "10", P(0), "s",
            "Wall time between progress lines.");
    // Launch removal (issue 19; doc/dem.md, "Launches recorded without flying")
    declare(prm, D + "Launch removal/Enabled", "false", Patterns::Bool(), "-",
            "Record a grain or a contact-connected cluster that has left the bed "
            "(touching neither the floor, a wall nor a glued grain; its lowest centre "
            "above the launch height; rising faster than every grain below its top "
            "and than the floor will still rise) and take it "
            "out of the contact computation (it flies ballistically); end the run "
            "once the floor has stopped and the bed's kinetic energy has fallen "
            "below 'End energy fraction' of its peak ('Time/End time' is then the "
            "latest end). false: every grain flies until 'Time/End time'.");
    declare(prm, D + "Launch removal/Check interval", "1e-3", P(0), "s",
            "Simulated time between two searches for clusters that left the bed "
            "(and two tests of the end criterion).");
    declare(prm, D + "Launch removal/End energy fraction", "1e-3", P(0, 1), "-",
            "The run ends at the first check after the floor's motion ended at "
            "which the kinetic energy (translation and rotation) of the grains "
            "neither glued nor removed is at most this fraction of its largest "
            "value at the checks before.");
    declare(prm, D + "Checkpoint/Interval", "0", P(0), "s",
            "Simulated time between checkpoints (0: none).");
    declare(prm, D + "Checkpoint/Resume", "true", Patterns::Bool(), "-",
            "If the output directory holds a checkpoint of this same run, "
            "continue from it (rerun the same command after a crash).");
    declare(prm, D + "Checkpoint/At signal", "true", Patterns::Bool(), "-",
            "At SIGTERM or SIGINT (a batch system's warning before it kills the "
            "job, Ctrl-C), write a checkpoint after the current step and stop "
            "(exit code 128 + signal): no work is lost, but the resumed run "
            "rebuilds its neighbour list at another step than an uninterrupted "
            "run, so its grains differ from that run's at round-off (which the "
            "grain dynamics amplifies). false: stop without one; the resumed "
            "run continues from the last periodic checkpoint (Interval) bit for "
            "bit like an uninterrupted run.");
  }

  BoxConfig
  read_box(const Parameters &p)
  {
    const std::string D = "DEM/";
    BoxConfig         c;
    long              threads = p.get_integer(D + "Threads");
    c.sim.threads = threads == 0 ? omp_get_num_procs() : static_cast<int>(threads);

    auto &g   = c.grains;
    g.count   = static_cast<unsigned long>(p.get_integer(D + "Grains/Number"));
    g.r_min   = p.positive(D + "Grains/Minimum radius");
    g.r_max   = p.positive(D + "Grains/Maximum radius");
    if (g.r_max < g.r_min)
      throw p.error(D + "Grains/Maximum radius",
                    "must not be smaller than 'Minimum radius' (" +
                      p.get(D + "Grains/Minimum radius") + ").");
    g.power_law   = p.get(D + "Grains/Radius distribution") == "power law";
    g.power_index = p.get_double(D + "Grains/Power-law index");
    g.density     = p.positive(D + "Grains/Density");

    auto &d    = c.sim.domain;
    d.lx       = p.positive(D + "Box/Length x");
    d.ly       = p.positive(D + "Box/Length y");
    d.periodic = p.get(D + "Box/Lateral boundaries") == "periodic";
    d.lid      = p.get_bool(D + "Box/Lid");
    d.lid_height = p.positive(D + "Box/Lid height");
    const double cell = 2 * g.r_max + p.positive(D + "Neighbour search/Skin");
    if (d.periodic && (d.lx < 3 * cell || d.ly < 3 * cell))
      throw p.error(D + "Box/Length x",
                    "a periodic box needs sides of at least 3 (2 r_max + skin) = " +
                      std::to_string(3 * cell) + " m.");
    const auto gv = p.get_doubles(D + "Gravity");
    c.sim.gravity = {gv[0], gv[1], gv[2]};
    if (!(gv[2] < 0))
      throw p.error(D + "Gravity", "the vertical component must be negative "
                                   "(z is up; grains settle on the floor).");

    auto &k = c.sim.contact;
    k       = read_grain_contact(p, D);
    k.wall_young         = p.positive(D + "Walls/Young modulus");
    k.wall_poisson       = p.get_double(D + "Walls/Poisson ratio");
    k.wall_damping       = p.non_negative(D + "Walls/Damping constant");
    k.wall_friction      = p.non_negative(D + "Walls/Friction coefficient");

    auto &f          = c.floor;
    f.table          = p.get(D + "Floor/Driver") == "table";
    f.amplitude      = p.non_negative(D + "Floor/Amplitude");
    f.half_duration  = p.positive(D + "Floor/Half duration");
    f.delay          = p.non_negative(D + "Floor/Delay");
    f.return_to_rest = p.get_bool(D + "Floor/Return to rest");
    f.table_file     = p.get(D + "Floor/Table file");
    f.glued_height   = p.non_negative(D + "Floor/Glued layer height");
    double peak_floor_speed = f.amplitude * M_PI / (2 * f.half_duration);
    if (f.table)
      {
        if (f.table_file.empty())
          throw p.error(D + "Floor/Table file",
                        "Driver = table needs a floor-motion table file.");
        try
          {
            peak_floor_speed = FloorTable(f.table_file).peak_speed();
          }
        catch (const InputError &e)
          {
            throw p.error(D + "Floor/Table file", e.what());
          }
      }

    c.end_time = p.positive(D + "Time/End time");
    c.safety   = p.get_double(D + "Time/Safety factor");
    c.steps_per_collision = p.get_double(D + "Time/Steps per collision");
    c.packing_v_max = p.positive(D + "Time/Maximum impact speed");
    c.v_max = std::max(c.packing_v_max, peak_floor_speed);
    c.limit = time_step_limit(k, g.r_min, g.density, c.v_max, c.safety,
                              c.steps_per_collision);
    const double dt = p.non_negative(D + "Time/Time step");
    if (dt > c.limit.limit)
      {
        std::ostringstream os;
        os << "the step exceeds the stability limit " << c.limit.limit
           << " s (Rayleigh time " << c.limit.rayleigh << " s x safety factor "
           << c.safety << ", shortest collision " << c.limit.collision
           << " s / " << c.steps_per_collision
           << " steps, at impact speed " << c.v_max << " m/s).";
        throw p.error(D + "Time/Time step", os.str());
      }
    c.sim.dt   = dt > 0 ? dt : c.limit.limit;
    c.sim.skin = p.positive(D + "Neighbour search/Skin");
    c.sim.contact.cohesion = read_cohesion(p, D, c.sim.skin);

    auto &k2           = c.packing;
    k2.seed            = static_cast<unsigned long>(p.get_integer(D + "Packing/Seed"));
    k2.file            = p.get(D + "Packing/File");
    k2.only            = p.get_bool(D + "Packing/Stop after packing");
    k2.gravity         = p.positive(D + "Packing/Deposition gravity");
    k2.stiffness_factor = p.get_double(D + "Packing/Deposition stiffness factor");
    k2.damping         = p.non_negative(D + "Packing/Deposition damping constant");
    k2.drag            = p.non_negative(D + "Packing/Deposition drag");
    k2.threshold       = p.positive(D + "Packing/Deposition threshold");
    k2.relax_drag      = p.non_negative(D + "Packing/Relaxation drag");
    k2.relax_threshold = p.positive(D + "Packing/Relaxation threshold");
    k2.max_time        = p.positive(D + "Packing/Maximum time");

    auto &o             = c.output;
    o.quantile_interval = p.positive(D + "Output/Quantile interval");
    o.snapshot_interval = p.non_negative(D + "Output/Snapshot interval");
    o.hist_min          = p.positive(D + "Output/Histogram minimum speed");
    o.hist_max          = p.positive(D + "Output/Histogram maximum speed");
    if (o.hist_max <= o.hist_min)
      throw p.error(D + "Output/Histogram maximum speed",
                    "must exceed 'Histogram minimum speed'.");
    o.bins              = static_cast<unsigned int>(p.get_integer(D + "Output/Histogram bins"));
    o.launch_height     = p.positive(D + "Output/Launch height");
    c.sim.ballistic_height = p.positive(D + "Output/Ballistic height");
    if (c.sim.ballistic_height <= o.launch_height)
      throw p.error(D + "Output/Ballistic height",
                    "must exceed 'Launch height' (grains are recorded as "
                    "launched before they fly ballistically).");
    o.progress_interval   = p.positive(D + "Output/Progress interval");
    c.removal.enabled         = p.get_bool(D + "Launch removal/Enabled");
    c.removal.check_interval  = p.positive(D + "Launch removal/Check interval");
    c.removal.energy_fraction = p.positive(D + "Launch removal/End energy fraction");
    if (c.removal.enabled && std::abs(c.sim.gravity.x) + std::abs(c.sim.gravity.y) > 0)
      throw p.error(D + "Gravity", "launch removal needs a vertical gravity (x and y "
                                   "components zero).");
    c.checkpoint_interval = p.non_negative(D + "Checkpoint/Interval");
    c.resume              = p.get_bool(D + "Checkpoint/Resume");
    c.checkpoint_at_signal = p.get_bool(D + "Checkpoint/At signal");

    // The packing depends on these entries only. The damping constants of
    // the run are not among them: damping does not change which
    // configurations are static, so a packing serves runs of any damping
    // (the deposition uses its own damping entry).
    std::string key;
    for (const char *e :
         {"Grains/Number", "Grains/Minimum radius", "Grains/Maximum radius",
          "Grains/Radius distribution", "Grains/Power-law index", "Grains/Density",
          "Box/Length x", "Box/Length y", "Box/Lateral boundaries", "Box/Lid",
          "Box/Lid height", "Gravity", "Contact/Law", "Contact/Young modulus",
          "Contact/Poisson ratio",
          "Contact/Normal stiffness", "Contact/Restitution coefficient",
          "Contact/Stiffness ratio", "Contact/Friction coefficient",
          "Contact/Tangential damping ratio", "Contact/Rolling friction coefficient",
          "Contact/Rotation", "Walls/Young modulus", "Walls/Poisson ratio",
          "Walls/Friction coefficient",
          "Neighbour search/Skin", "Time/Maximum impact speed", "Time/Safety factor",
          "Time/Steps per collision", "Packing/Seed", "Packing/Deposition gravity",
          "Packing/Deposition stiffness factor", "Packing/Deposition damping constant",
          "Packing/Deposition drag", "Packing/Deposition threshold",
          "Packing/Relaxation drag", "Packing/Relaxation threshold",
          "Packing/Maximum time"})
      key += std::string(e) + "=" + p.get(D + e) + "\n";
    c.packing_hash = hash_string(key);
    return c;
  }
} // namespace cocoa::dem
