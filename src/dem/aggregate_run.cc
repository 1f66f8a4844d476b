#include "dem/aggregate_run.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/progress.h"
#include "common/receiver_metrics.h"
#include "common/time_loop.h"
#include "dem/aggregate_checkpoint.h"
#include "dem/aggregate_packing.h"
#include "dem/aggregate_recorders.h"
#include "dem/aggregate_stepper.h"
#include "dem/grain_receivers.h"
#include "dem/impactor.h"
#include "dem/packing.h"
#include "dem/section_sampler.h"
#include "dem/self_gravity.h"
#include "dem/snapshot_writer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

namespace cocoa::dem
{
  namespace
  {
    /// The aggregate's packing: the given file, or the output folder's own
    /// packing.h5 left by an earlier (interrupted) run if it was made with
    /// these entries (its hash is checked like any other); else made here
    /// and written to the output folder.
    Packing
    obtain_packing(const AggregateConfig &c, OutputDirectory &out, bool verbose)
    {
      std::ostream     &log = std::cout;
      Packing           packing;
      const std::string own  = out.path("packing.h5");
      const std::string file = !c.packing.file.empty()      ? c.packing.file :
                               std::filesystem::exists(own) ? own :
                                                              "";
      if (!file.empty() && std::filesystem::exists(file))
        {
          double rho = 0;
          {
            H5Reader h5(file);
            rho = h5.has_attribute("grain_density_kg_m3") ?
                    h5.number_attribute("grain_density_kg_m3") :
                    0;
          }
          if (!(rho > 0))
            throw InputError("The packing '" + file +
                             "' has no grain density: it is not an aggregate packing.");
          if (file == own)
            {
              try
                {
                  packing = read_packing(file, c.packing_hash, rho);
                  out.file("packing.h5");
                }
              catch (const InputError &)
                {
                  packing = Packing{}; // of other entries: made again below
                }
            }
          else
            packing = read_packing(file, c.packing_hash, rho);
          if (verbose && packing.grains.size() > 0)
            log << "dem: aggregate packing read from " << file << std::endl;
        }
      if (packing.grains.size() == 0)
        {
          if (verbose && !c.packing.file.empty())
            log << "dem: no packing at '" << c.packing.file
                << "' yet: making it here (written to the output directory)" << std::endl;
          packing = make_aggregate_packing(c, verbose);
          write_packing(out.file("packing.h5"), packing);
          if (verbose)
            log << "dem: packing written to " << out.path("packing.h5") << std::endl;
        }
      return packing;
    }

    /// What the parts of a run share.
    struct AggregateSetup
    {
      double              rho = 0;       ///< grain density [kg/m^3]
      ContactSettings     contact;       ///< the contact law at that density
      double              dt_i = 0;      ///< impact-phase step [s]
      double              dt_l = 0;      ///< later-phase step [s]
      Vec3                n;             ///< impact direction (outward, unit)
      AggregateProperties body;          ///< the aggregate without the projectile
      std::uint32_t       pid       = 0; ///< grain number of the projectile
      double              s_contact = 0; ///< first contact from the centre along n [m]
      double              m_p       = 0; ///< projectile mass [kg]
    };

    /// The body's grains (from the packing) and the projectile placed
    /// `Initial gap` before its first contact, moving inward; @p s filled.
    Particles
    place_projectile(const AggregateConfig &c, const Packing &packing, AggregateSetup &s)
    {
      const Projectile &pj = c.projectile;
      s.rho                = packing.density;
      s.contact            = c.contacts_for(s.rho);
      s.dt_i = c.impact_step(s.rho), s.dt_l = c.later_step(s.rho);
      Vec3 e1, e2;
      impact_frame(c.impact_direction, s.n, e1, e2);
      Particles grains = packing.grains;
      grains.field.clear();
      s.body         = aggregate_properties(grains, c.radius);
      s.pid          = static_cast<std::uint32_t>(grains.size());
      s.s_contact    = first_contact_distance(grains, s.body.centre, s.n, pj.radius);
      const Vec3 x_p = s.body.centre + (s.s_contact + c.initial_gap) * s.n;
      grains.add(x_p, pj.radius, pj.mass / (4.0 / 3.0 * M_PI * std::pow(pj.radius, 3)));
      grains.v.back() = -pj.speed * s.n;
      s.m_p           = grains.mass.back();
      return grains;
    }

    /// The setup's lines of the log.
    void
    report_setup(const AggregateConfig &c, const System &system, const AggregateSetup &s,
                 std::size_t n_receivers)
    {
      const Projectile      &pj      = c.projectile;
      const ContactSettings &contact = s.contact;
      const double           rho     = s.rho;
      std::cout << "dem: aggregate of " << s.body.n << " grains, mass " << s.body.mass
                << " kg, grain density " << rho << " kg/m^3, packing fraction "
                << s.body.packing_fraction << ", outer radius " << s.body.outer_radius << " m\n"
                << "dem: contacts: "
                << (contact.law == ContactLawType::linear_spring_dashpot ?
                      "linear spring-dashpot, k_n = " + std::to_string(contact.normal_stiffness) +
                        " N/m (" +
                        (c.target_p_speed > 0 ?
                           "target P speed " + std::to_string(c.target_p_speed) +
                             " m/s, prefactor " + std::to_string(c.p_speed_prefactor) +
                             ", mean diameter " + std::to_string(c.mean_diameter) + " m" :
                         c.max_overlap > 0 ? "maximum overlap " + std::to_string(c.max_overlap) +
                                               " r_min at " + std::to_string(pj.speed) + " m/s" :
                                             std::string("as given")) +
                        "; projectile on the largest grain overlaps " +
                        std::to_string(c.projectile_overlap(rho)) + " m at " +
                        std::to_string(pj.speed) + " m/s), restitution " +
                        std::to_string(contact.restitution) :
                      "viscoelastic Hertz, Y = " + std::to_string(contact.young) + " Pa")
                << ", friction " << contact.friction << "\n"
                << "dem: impact phase " << c.impact_duration
                << " s: " << c.impact_limit(rho).describe() << ", step " << s.dt_i
                << " s; later phase: " << c.later_limit(rho).describe() << ", step " << s.dt_l
                << " s\n"
                << "dem: projectile " << s.m_p << " kg, radius " << pj.radius << " m, " << pj.speed
                << " m/s radially inward at latitude " << system.impact_latitude_deg
                << " deg; first contact at " << s.s_contact << " m from the centre, start "
                << c.initial_gap << " m before it\n"
                << "dem: " << n_receivers << " receivers (grains within " << c.receiver_depth
                << " m of the surface); self-gravity by a tree (theta = " << c.theta
                << ", quadrupoles) every " << c.gravity_interval << " s; " << c.threads
                << " thread(s)" << std::endl;
    }

    /// The recorders of a run: the receivers (grains within the receiver
    /// depth), the cross-section, the projectile's path.
    AggregateRecorders
    make_recorders(const AggregateConfig &c, const Particles &grains, const AggregateSetup &s)
    {
      GrainReceivers receivers(grains, s.body.centre, s.n, c.radius, c.receiver_depth, s.pid);
      const double   hw = c.section_half_width > 0 ?
                            c.section_half_width :
                            std::max(c.radius / (c.section_points - 1), c.r_max);
      return AggregateRecorders(c, std::move(receivers),
                                SectionSampler(s.body.centre, s.n, c.radius, c.section_points, hw),
                                ProjectilePath(s.pid, s.n, s.m_p * c.projectile.speed));
    }

    SimulationSettings
    settings_of(const AggregateConfig &c, const AggregateSetup &s)
    {
      SimulationSettings ss;
      ss.domain.open      = true;
      ss.domain.centre    = s.body.centre;
      ss.contact          = s.contact;
      ss.gravity          = {0, 0, 0};
      ss.dt               = s.dt_i;
      ss.skin             = c.skin;
      ss.threads          = c.threads;
      ss.ballistic_height = c.ballistic_distance;
      return ss;
    }

    /// The simulation at its first step: resumed from @p checkpoint if it
    /// belongs to this run (@p rec then holds its records), else fresh
    /// from @p grains with the packing's springs (and @p rec's records at
    /// t = 0); the gravity field evaluated.
    std::unique_ptr<Simulation>
    start_simulation(const AggregateConfig &c, const AggregateSetup &s, Particles grains,
                     const Packing &packing, const std::string &checkpoint, OutputDirectory &out,
                     SelfGravity &gravity, AggregateRecorders &rec, bool verbose)
    {
      AggregateState st;
      const bool     resumed = c.resume && std::filesystem::exists(checkpoint) &&
                           read_aggregate_checkpoint(checkpoint, out.parameter_hash(), st);
      SimulationSettings          ss = settings_of(c, s);
      std::unique_ptr<Simulation> sim;
      if (resumed)
        {
          rec.restore(st, out);
          // The clock origin saved belongs to the step of the phase the
          // checkpoint was written in: the impact phase up to its last step.
          const unsigned long n_i = aggregate_phases(c, s.dt_i, s.dt_l)[0].steps;
          ss.dt                   = n_i > 0 && st.done_steps <= n_i ? s.dt_i : s.dt_l;
          sim = std::make_unique<Simulation>(std::move(st.grains), ss, nullptr, st.clock_origin,
                                             st.step);
          sim->neighbours().set_pending_springs(st.spring_ids, st.springs);
          sim->mark_forces_current();
          if (verbose)
            std::cout << "dem: resuming from " << checkpoint << " at t = " << st.time << " s (step "
                      << st.done_steps << ")" << std::endl;
        }
      else
        {
          sim = std::make_unique<Simulation>(std::move(grains), ss, nullptr);
          sim->neighbours().set_pending_springs(packing.spring_ids, packing.springs);
          sim->refresh();
        }
      if (sim->grains().field.size() != sim->grains().size())
        gravity.update(sim->grains());
      if (!resumed)
        rec.start(out, *sim);
      return sim;
    }

    /// Processor time of the stepping (all threads) and its wall time [s].
    struct SteppingTimes
    {
      double cpu, wall;
    };

    /// The aggregate's time loop from the simulation's step to the end:
    /// AggregateStepper with the recorders as observers, the checkpoint
    /// writer at the checkpoint times and at a signal, the signal stop (both
    /// at the end of a gravity interval, the only steps a checkpoint can
    /// hold) and the progress.
    SteppingTimes
    step_aggregate(const AggregateConfig &c, const AggregateSetup &s, OutputDirectory &out,
                   const std::string &checkpoint, Simulation &sim, SelfGravity &gravity,
                   AggregateRecorders &rec, bool verbose)
    {
      const auto          phases = aggregate_phases(c, s.dt_i, s.dt_l);
      const unsigned long total = phases[0].steps + phases[1].steps, start = sim.step();
      AggregateStepper    stepper(sim, gravity, phases);
      // (The loop's step is unused: a batch stepper's clock is its own.)
      TimeLoop<Simulation> loop(total, s.dt_i);
      rec.observe(loop, out);
      const double ci = c.checkpoint_interval;
      TimeTable    checkpoints(ci > 0 ? (std::floor(sim.time() / ci) + 1) * ci : 0, ci);
      const auto   interval_end = [&](unsigned long k) {
        return stepper.interval_ends_at(k);
      };
      loop.checkpoint(Schedule::when([&](unsigned long k) {
                        return interval_end(k) && checkpoints.due(sim.time(), sim.config().dt);
                      }),
                      c.checkpoint_at_signal && c.resume,
                      [&](const LoopClock &, const Simulation &sm) {
                        AggregateState w;
                        rec.save(w);
                        w.done_steps = sm.step();
                        write_aggregate_checkpoint(checkpoint, out.parameter_hash(), sm, w);
                        checkpoints.passed(sm.time(), sm.config().dt);
                      });
      // A signal only sets a flag during the stepping (the packing and the
      // results end at once); it is polled at the ends of the intervals.
      const InterruptPolling polling;
      loop.interrupt([&] { return interval_end(sim.step()) ? interrupt_signal() : 0; },
                     [&](int, const LoopClock &) {
                       stop_at_signal(sim, "the DEM aggregate", checkpoint,
                                      c.checkpoint_at_signal && c.resume);
                     });
      Progress progress("dem", total, verbose, c.progress_interval, start);
      loop.progress(
        progress,
        [&](const Simulation &sm) {
          const std::vector<double> &last = rec.path.rows.back();
          std::ostringstream         os;
          os << stepper.phase().name << " phase, projectile v_n " << last[4]
             << " m/s, momentum error " << last[7] << ", list builds "
             << sm.neighbours().n_builds();
          return os.str();
        },
        Schedule::when(interval_end));
      const std::clock_t cpu0 = std::clock();
      loop.run(stepper, start);
      return {double(std::clock() - cpu0) / CLOCKS_PER_SEC, progress.elapsed()};
    }

    /// The receivers' files, the cross-section, projectile.csv and
    /// final_state.h5; returns the receivers' summary.
    ReceiverSummary
    write_records(const AggregateConfig &c, OutputDirectory &out, const Simulation &sim,
                  const AggregateRecorders &rec)
    {
      const SurfaceHistory history = rec.receivers.history();
      write_surface_history(out.file("surface_history.h5"), history, "dem",
                            "Receiver histories of the cocoa DEM aggregate (grains within "
                            "the receiver depth of the surface); positions at t = 0 in "
                            "Dimorphos' body frame; displacement x(t) - x(0); acceleration "
                            "= contact force / mass + self-gravity; radial = along "
                            "(x(0) - c)/|x(0) - c|.");
      const ReceiverSummary metrics =
        summarize(history, ReceiverThresholds{c.rise_low, c.rise_high, c.arrival_fraction});
      write_surface_summary(out.file("surface_summary.csv"), history, metrics);
      write_cross_section(out.file("cross_section.h5"), rec.section.section(), "dem",
                          "Radial velocity of the DEM aggregate on the plane through the "
                          "centre containing the impact point (x axis: towards the impact "
                          "point) and the spin axis (y axis): the mean of the grains whose "
                          "centres lie in each grid cell and within the half width of the "
                          "plane; NaN outside the body or where no grain lies.");
      rec.path.write(out.file("projectile.csv"));
      write_final_state(out.file("final_state.h5"), sim.grains(), sim.time());
      return metrics;
    }

    /// summary.json: the setup and the run's numbers.
    void
    write_summary(const AggregateConfig &c, const AggregateSetup &s, OutputDirectory &out,
                  const AggregateRecorders &rec, const ReceiverSummary &metrics,
                  const SelfGravity &gravity, double wall, double rate)
    {
      const Projectile          &pj    = c.projectile;
      const std::vector<double> &last  = rec.path.rows.back();
      const double               p_ref = s.m_p * pj.speed; // |P0|
      JsonObject                 j;
      j.add("n_grains", double(s.body.n))
        .add("grain_density_kg_m3", s.rho)
        .add("packing_fraction", s.body.packing_fraction)
        .add("outer_radius_m", s.body.outer_radius)
        .add("normal_stiffness_n_m", s.contact.normal_stiffness)
        .add("target_p_speed_m_s", c.target_p_speed)
        .add("p_speed_prefactor", c.p_speed_prefactor)
        .add("mean_grain_diameter_m", c.mean_diameter)
        .add("projectile_max_overlap_m", c.projectile_overlap(s.rho))
        .add("impact_phase_step_s", s.dt_i)
        .add("later_phase_step_s", s.dt_l)
        .add("projectile_mass_kg", s.m_p)
        .add("projectile_radius_m", pj.radius)
        .add("projectile_speed_m_s", pj.speed)
        .add("projectile_final_v_n_m_s", last[4])
        .add("momentum_transfer_ratio", last[6] / p_ref)
        .add("max_momentum_error", rec.path.largest_error())
        .add("momentum_error_is", std::string("|P_total(t) - P_total(0)| / (m0 v0), "
                                              "P_total over all grains and the projectile"))
        .add("n_receivers", double(rec.receivers.size()))
        .add("n_samples", double(rec.receivers.times.size()))
        .add("max_peak_vr_m_s", peak(metrics.peak_vr))
        .add("gravity_evaluations", double(gravity.evaluations()))
        .add("tree_interactions_per_grain", gravity.tree().interactions_per_particle())
        .add("wall_time_s", wall)
        .add("particle_steps_per_s", rate);
      write_file_atomically(out.file("summary.json"), j.str());
    }

    /// The last lines of the log.
    void
    report_done(const AggregateConfig &c, const AggregateSetup &s, const Simulation &sim,
                const AggregateRecorders &rec, const SelfGravity &gravity, double wall, double rate,
                double cpu)
    {
      const std::vector<double> &last  = rec.path.rows.back();
      const double               p_ref = s.m_p * c.projectile.speed;
      std::cout << "dem: done: " << sim.step() << " steps to t = " << sim.time()
                << " s; projectile v_n " << last[4] << " m/s (arrived at " << -c.projectile.speed
                << "); momentum into the aggregate " << last[6] / p_ref
                << " m0 v0; largest momentum error " << rec.path.largest_error()
                << " m0 v0\ndem: wall time " << Progress::format_duration(wall) << ", "
                << rate / 1e6 << " million particle-steps/s; processor time of the stepping loop "
                << cpu << " s; " << gravity.evaluations() << " gravity evaluations ("
                << gravity.tree().interactions_per_particle() << " interactions per grain)"
                << std::endl;
    }
  } // namespace

  void
  run_aggregate(const AggregateConfig &c, const System &system, OutputDirectory &out, bool verbose)
  {
    using clock           = std::chrono::steady_clock;
    const auto    wall0   = clock::now();
    const Packing packing = obtain_packing(c, out, verbose);
    if (c.packing.only)
      return;

    AggregateSetup     s;
    Particles          grains = place_projectile(c, packing, s);
    AggregateRecorders rec    = make_recorders(c, packing.grains, s);
    if (verbose)
      report_setup(c, system, s, rec.receivers.size());

    const std::string           checkpoint = out.file("checkpoint.h5");
    SelfGravity                 gravity(c.G, c.theta, c.leaf_size);
    std::unique_ptr<Simulation> sim =
      start_simulation(c, s, std::move(grains), packing, checkpoint, out, gravity, rec, verbose);
    const unsigned long start = sim->step();
    const SteppingTimes times = step_aggregate(c, s, out, checkpoint, *sim, gravity, rec, verbose);

    rec.finish(*sim, s.dt_l);
    require_finite_velocities(*sim);
    rec.snapshots.write(out, sim->grains(), sim->time());
    const ReceiverSummary metrics = write_records(c, out, *sim, rec);
    const double          wall    = std::chrono::duration<double>(clock::now() - wall0).count();
    const double          rate =
      double(sim->step() - start) * double(sim->grains().size()) / std::max(1e-9, times.wall);
    write_summary(c, s, out, rec, metrics, gravity, wall, rate);
    if (verbose)
      report_done(c, s, *sim, rec, gravity, wall, rate, times.cpu);
  }
} // namespace cocoa::dem
