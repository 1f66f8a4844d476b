#include "dem/shared_config.h"

#include <omp.h>

namespace cocoa::dem
{
  namespace
  {
    const std::string D = "DEM/";

    void
    bind_radii(ParameterBinding &b, const SharedFields &f)
    {
      b.number(D + "Grains/Minimum radius", f.r_min, positive(), "m", "Smallest grain radius.");
      b.number(D + "Grains/Maximum radius", f.r_max, positive(), "m", "Largest grain radius.");
      b.choice(D + "Grains/Radius distribution", f.power_law,
               {{"uniform", false}, {"power law", true}}, "-",
               "Radii uniform between the limits, or a power law n(r) ~ r^index.");
      b.number(D + "Grains/Power-law index", f.power_index, any_number(), "-",
               "Index of the power-law radius distribution (number per radius).");
    }

    void
    bind_steps(ParameterBinding &b, const SharedFields &f)
    {
      b.integer(D + "Threads", f.threads, Patterns::Integer(0), "-",
                "OpenMP threads of the DEM (0: all cores). Results do not depend "
                "on it.");
      b.number(D + "Neighbour search/Skin", f.skin, positive(), "m",
               "Verlet skin; the list is rebuilt when a grain moved skin/2.");
      b.number(D + "Time/Safety factor", f.safety, closed(0, 1), "-",
               "S: the step may not exceed S times the Rayleigh time of the "
               "smallest grain.");
      b.number(D + "Time/Steps per collision", f.steps_per_collision, closed(1), "-",
               "N: the step may not exceed the shortest collision duration / N.");
    }

    void
    bind_packing_file(ParameterBinding &b, const SharedFields &f)
    {
      b.integer(D + "Packing/Seed", f.seed, Patterns::Integer(0), "-",
                "Seed of the random radii and initial positions.");
      b.text(D + "Packing/File", f.packing_file, "path",
             "A packing.h5 of an earlier run to start from (it must have been "
             "made with the same grain, box, contact and packing entries). If "
             "empty or missing, the packing is made and written to the output "
             "directory.");
      b.flag(D + "Packing/Stop after packing", f.packing_only, "-",
             "Only make (and write) the packing.");
    }

    void
    bind_outputs(ParameterBinding &b, const SharedFields &f)
    {
      b.number(D + "Output/Snapshot interval", f.snapshot_interval, non_negative(), "s",
               "Cadence of ParaView snapshots (0: first and last only).");
      b.number(D + "Output/Progress interval", f.progress_interval, positive(), "s",
               "Wall time between progress lines.");
      b.number(D + "Checkpoint/Interval", f.checkpoint_interval, non_negative(), "s",
               "Simulated time between checkpoints (0: none).");
      b.flag(D + "Checkpoint/Resume", f.resume, "-",
             "If the output directory holds a checkpoint of this same run, "
             "continue from it (rerun the same command after a crash).");
      b.flag(D + "Checkpoint/At signal", f.checkpoint_at_signal, "-",
             "At SIGTERM or SIGINT (a batch system's warning before it kills the "
             "job, Ctrl-C), write a checkpoint after the current step and stop "
             "(exit code 128 + signal): no work is lost, but the resumed run "
             "rebuilds its neighbour list at another step than an uninterrupted "
             "run, so its grains differ from that run's at round-off (which the "
             "grain dynamics amplifies). false: stop without one; the resumed "
             "run continues from the last periodic checkpoint (Interval) bit for "
             "bit like an uninterrupted run.");
    }
  } // namespace

  void
  bind_grain_contact(ParameterBinding &b, ContactSettings &k)
  {
    const std::string C = D + "Contact/";
    b.choice(C + "Law", k.law,
             {{"hertz viscoelastic", ContactLawType::hertz_viscoelastic},
              {"linear spring dashpot", ContactLawType::linear_spring_dashpot}},
             "-",
             "Normal contact law: viscoelastic Hertz (PHYSICS.md section 4) or "
             "linear spring-dashpot (constant restitution).");
    b.number(C + "Young modulus", k.young, positive(), "Pa", "Y of the grain material (Hertz).");
    b.number(C + "Poisson ratio", k.poisson, closed(-1, 0.5), "-", "nu of the grain material.");
    b.number(C + "Damping constant", k.damping, non_negative(), "s",
             "A of the viscoelastic Hertz law, F_n ~ xi^1.5 + A sqrt(xi) dxi/dt.");
    b.number(C + "Normal stiffness", k.normal_stiffness, positive(), "N/m",
             "k_n of the linear spring-dashpot law.");
    b.number(C + "Restitution coefficient", k.restitution,
             open(0.14, 1,
                  "the restitution coefficient of the linear law "
                  "(with F_n >= 0 and zeta < 1)"),
             "-",
             "Normal restitution of the linear spring-dashpot law (of the law "
             "with F_n >= 0; at least 0.14).");
    b.number(C + "Stiffness ratio", k.stiffness_ratio, positive(), "-",
             "k_t / k_n of the linear spring-dashpot law.");
    b.number(C + "Friction coefficient", k.friction, non_negative(), "-",
             "Coulomb friction mu of grain-grain contacts, |F_t| <= mu F_n.");
    b.number(C + "Tangential damping ratio", k.tangential_damping, non_negative(), "-",
             "Tangential damping coefficient as a fraction of the normal one "
             "(LAMMPS's x_gamma,t).");
    b.number(C + "Rolling friction coefficient", k.rolling_friction, non_negative(), "-",
             "mu_r of a constant rolling-resistance torque mu_r R_eff F_n "
             "opposing the relative spin (0: off).");
    b.flag(C + "Rotation", k.rotation, "-",
           "Integrate grain rotation (false: grains only translate, as codes "
           "without rotation).");
  }

  void
  bind_shared(ParameterBinding &b, const SharedFields &f)
  {
    bind_radii(b, f);
    bind_grain_contact(b, f.contact);
    bind_steps(b, f);
    bind_packing_file(b, f);
    bind_outputs(b, f);
  }

  int
  resolved_threads(int threads)
  {
    return threads == 0 ? omp_get_num_procs() : threads;
  }
} // namespace cocoa::dem
