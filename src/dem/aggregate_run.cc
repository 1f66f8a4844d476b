#include "dem/aggregate_run.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/progress.h"
#include "common/receiver_metrics.h"
#include "dem/aggregate_checkpoint.h"
#include "dem/aggregate_packing.h"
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
#include <sstream>

namespace cocoa::dem
{
  namespace
  {
    Vec3
    momentum(const Particles &p)
    {
      Vec3 s;
      for (std::size_t i = 0; i < p.size(); ++i)
        s += p.mass[i] * p.v[i];
      return s;
    }

    /// One phase of the time-step schedule.
    struct Phase
    {
      const char *  name;
      double        dt;
      unsigned long steps;
      unsigned long gravity_every;
    };
  } // namespace

  void
  run_aggregate(const AggregateConfig &c, const System &system, OutputDirectory &out,
                bool verbose)
  {
    using clock      = std::chrono::steady_clock;
    const auto    wall0 = clock::now();
    std::ostream &log   = std::cout;

    // The packing: reuse or make.
    // A packing made by an earlier, interrupted run in this folder is reused
    // too (its hash is checked like any other).
    Packing           packing;
    const std::string own  = out.path("packing.h5");
    const std::string file = !c.packing.file.empty() ? c.packing.file :
                             std::filesystem::exists(own) ? own : "";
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
    if (c.packing.only)
      return;

    const double          rho     = packing.density;
    const ContactSettings contact = c.contacts_for(rho);
    const double          dt_i = c.impact_step(rho), dt_l = c.later_step(rho);
    const Projectile &    pj   = c.projectile;
    Vec3                  n, e1, e2;
    impact_frame(c.impact_direction, n, e1, e2);

    // The body and its receivers, then the projectile.
    Particles                 grains = packing.grains;
    grains.field.clear();
    const AggregateProperties body   = aggregate_properties(grains, c.radius);
    const std::uint32_t       pid    = static_cast<std::uint32_t>(grains.size());
    GrainReceivers receivers(grains, body.centre, n, c.radius, c.receiver_depth, pid);
    const double   s_contact = first_contact_distance(grains, body.centre, n, pj.radius);
    const Vec3     x_p       = body.centre + (s_contact + c.initial_gap) * n;
    grains.add(x_p, pj.radius, pj.mass / (4.0 / 3.0 * M_PI * std::pow(pj.radius, 3)));
    grains.v.back() = -pj.speed * n;
    const double m_p = grains.mass.back();

    if (verbose)
      {
        const ContactLawType law = contact.law;
        log << "dem: aggregate of " << body.n << " grains, mass " << body.mass
            << " kg, grain density " << rho << " kg/m^3, packing fraction "
            << body.packing_fraction << ", outer radius " << body.outer_radius << " m\n"
            << "dem: contacts: "
            << (law == ContactLawType::linear_spring_dashpot ?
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
            << "dem: impact phase " << c.impact_duration << " s: " << c.impact_limit(rho).describe()
            << ", step " << dt_i << " s; later phase: " << c.later_limit(rho).describe()
            << ", step " << dt_l << " s\n"
            << "dem: projectile " << m_p << " kg, radius " << pj.radius << " m, " << pj.speed
            << " m/s radially inward at latitude " << system.impact_latitude_deg
            << " deg; first contact at " << s_contact << " m from the centre, start "
            << c.initial_gap << " m before it\n"
            << "dem: " << receivers.size() << " receivers (grains within " << c.receiver_depth
            << " m of the surface); self-gravity by a tree (theta = " << c.theta
            << ", quadrupoles) every " << c.gravity_interval << " s; " << c.threads
            << " thread(s)" << std::endl;
      }

    SimulationSettings s;
    s.domain.open      = true;
    s.domain.centre    = body.centre;
    s.contact          = contact;
    s.gravity          = {0, 0, 0};
    s.dt               = dt_i;
    s.skin             = c.skin;
    s.threads          = c.threads;
    s.ballistic_height = c.ballistic_distance;

    const double hw = c.section_half_width > 0 ?
                        c.section_half_width :
                        std::max(c.radius / (c.section_points - 1), c.r_max);
    SectionSampler section(body.centre, n, c.radius, c.section_points, hw);
    std::vector<std::vector<double>> rows; // projectile.csv
    SnapshotWriter                   snapshots;
    std::vector<double>              sections = c.section_times;
    std::sort(sections.begin(), sections.end());

    // The schedule.
    const unsigned long n_i =
      dt_i > 0 ? std::min(std::llround(c.impact_duration / dt_i), std::llround(c.end_time / dt_i)) :
                 0;
    const double        t_i = n_i * dt_i;
    const unsigned long n_l = static_cast<unsigned long>(
      std::max(0LL, std::llround((c.end_time - t_i) / dt_l)));
    auto every = [&](double dt) {
      return std::max(1UL, static_cast<unsigned long>(std::llround(c.gravity_interval / dt)));
    };
    const Phase phases[2] = {{"impact", dt_i, n_i, every(dt_i)},
                             {"later", dt_l, n_l, every(dt_l)}};

    // State: fresh, or from a checkpoint of this run.
    const std::string checkpoint = out.file("checkpoint.h5");
    AggregateState    st;
    const bool        resumed = c.resume && std::filesystem::exists(checkpoint) &&
                         read_aggregate_checkpoint(checkpoint, out.parameter_hash(), st);
    Vec3           p0;
    unsigned long  done_steps = 0; // steps of the schedule completed
    double         next_sample = c.sample_interval, next_snapshot = c.snapshot_interval;
    std::size_t    next_section = 0;
    std::unique_ptr<Simulation> sim;
    SelfGravity                 gravity(c.G, c.theta, c.leaf_size);
    if (resumed)
      {
        done_steps    = st.done_steps;
        p0            = st.p0;
        next_sample   = st.next_sample;
        next_snapshot = st.next_snapshot;
        next_section  = st.next_section;
        receivers.times = st.receiver_times, receivers.u = st.u, receivers.v = st.v,
        receivers.a = st.a;
        section.times = st.section_times, section.values = st.section_values;
        rows          = st.rows;
        snapshots.written = st.snapshots;
        for (auto &w : snapshots.written)
          out.file(w.second);
        // The clock origin saved belongs to the step of the phase the
        // checkpoint was written in: the impact phase up to its last step.
        s.dt = n_i > 0 && done_steps <= n_i ? dt_i : dt_l;
        sim  = std::make_unique<Simulation>(std::move(st.grains), s, nullptr, st.clock_origin,
                                           st.step);
        sim->neighbours().set_pending_springs(st.spring_ids, st.springs);
        sim->mark_forces_current();
        if (verbose)
          log << "dem: resuming from " << checkpoint << " at t = " << st.time << " s (step "
              << done_steps << ")" << std::endl;
      }
    else
      {
        sim = std::make_unique<Simulation>(std::move(grains), s, nullptr);
        sim->neighbours().set_pending_springs(packing.spring_ids, packing.springs);
        sim->refresh();
        p0 = momentum(sim->grains());
      }
    if (sim->grains().field.size() != sim->grains().size())
      gravity.update(sim->grains());
    const double p_ref = m_p * pj.speed; // |P0|

    auto projectile_row = [&](const Simulation &sm) {
      const Particles &p  = sm.grains();
      std::size_t      ip = 0;
      while (p.id[ip] != pid)
        ++ip;
      const Vec3 pt = momentum(p), pa = pt - p.mass[ip] * p.v[ip];
      rows.push_back({sm.time(), p.xr[ip].x, p.xr[ip].y, p.xr[ip].z, dot(p.v[ip], n),
                      norm(p.v[ip]), -dot(pa, n), norm(pt - p0) / p_ref});
    };
    if (!resumed)
      {
        receivers.sample(sim->grains(), 0);
        projectile_row(*sim);
        snapshots.write(out, sim->grains(), 0);
      }

    const unsigned long total = n_i + n_l;
    Progress            progress("dem", total, verbose, c.progress_interval, done_steps);
    auto after_step = [&](Simulation &sm) {
      const double t  = sm.time();
      const double dt = sm.config().dt;
      if (t >= next_sample - 0.5 * dt)
        {
          receivers.sample(sm.grains(), t);
          projectile_row(sm);
          while (next_sample <= t + 0.5 * dt)
            next_sample += c.sample_interval;
        }
      while (next_section < sections.size() && t >= sections[next_section] - 0.5 * dt)
        {
          if (sections[next_section] <= c.end_time + 0.5 * dt)
            section.sample(sm.grains(), t, pid);
          ++next_section;
        }
      if (c.snapshot_interval > 0 && t >= next_snapshot - 0.5 * dt)
        {
          snapshots.write(out, sm.grains(), t);
          while (next_snapshot <= t + 0.5 * dt)
            next_snapshot += c.snapshot_interval;
        }
    };
    double next_checkpoint = c.checkpoint_interval > 0 ?
                               (std::floor(sim->time() / c.checkpoint_interval) + 1) *
                                 c.checkpoint_interval :
                               1e300;
    const std::clock_t cpu0  = std::clock();
    const unsigned long start = done_steps;
    for (int ph = 0; ph < 2; ++ph)
      {
        const Phase &         f     = phases[ph];
        const unsigned long   first = ph == 0 ? 0 : n_i;
        if (done_steps >= first + f.steps)
          continue;
        sim->set_step(f.dt);
        while (done_steps < first + f.steps)
          {
            const unsigned long m = std::min(f.gravity_every, first + f.steps - done_steps);
            const double        h = 0.5 * double(m) * f.dt;
            gravity.kick(sim->grains(), h);
            sim->advance(m, after_step);
            gravity.update(sim->grains());
            gravity.kick(sim->grains(), h);
            done_steps += m;
            std::ostringstream os;
            os << f.name << " phase, projectile v_n " << rows.back()[4]
               << " m/s, momentum error " << rows.back()[7] << ", list builds "
               << sim->neighbours().n_builds();
            progress.update(done_steps, sim->time(), os.str());
            if (sim->time() >= next_checkpoint - 0.5 * f.dt && done_steps < total)
              {
                AggregateState w;
                w.done_steps = done_steps, w.p0 = p0, w.next_sample = next_sample;
                w.next_snapshot = next_snapshot, w.next_section = next_section;
                w.receiver_times = receivers.times, w.u = receivers.u, w.v = receivers.v;
                w.a = receivers.a, w.section_times = section.times;
                w.section_values = section.values, w.rows = rows;
                w.snapshots      = snapshots.written;
                write_aggregate_checkpoint(checkpoint, out.parameter_hash(), *sim, w);
                sim->request_rebuild();
                while (next_checkpoint <= sim->time() + 0.5 * f.dt)
                  next_checkpoint += c.checkpoint_interval;
              }
          }
      }
    const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const double t_end = sim->time();
    if (receivers.times.back() < t_end - 0.5 * dt_l)
      {
        receivers.sample(sim->grains(), t_end);
        projectile_row(*sim);
      }
    for (const auto &v : sim->grains().v)
      if (!std::isfinite(v.x + v.y + v.z))
        throw RunError("A grain velocity became non-finite: the time step is too large "
                       "for these contacts (lower 'DEM/Time/Safety factor').");

    // Outputs.
    snapshots.write(out, sim->grains(), t_end);
    const SurfaceHistory history = receivers.history();
    write_surface_history(out.file("surface_history.h5"), history, "dem",
                          "Receiver histories of the cocoa DEM aggregate (grains within "
                          "the receiver depth of the surface); positions at t = 0 in "
                          "Dimorphos' body frame; displacement x(t) - x(0); acceleration "
                          "= contact force / mass + self-gravity; radial = along "
                          "(x(0) - c)/|x(0) - c|.");
    const ReceiverSummary metrics =
      summarize(history, ReceiverThresholds{c.rise_low, c.rise_high, c.arrival_fraction});
    write_surface_summary(out.file("surface_summary.csv"), history, metrics);
    write_cross_section(out.file("cross_section.h5"), section.section(), "dem",
                        "Radial velocity of the DEM aggregate on the plane through the "
                        "centre containing the impact point (x axis: towards the impact "
                        "point) and the spin axis (y axis): the mean of the grains whose "
                        "centres lie in each grid cell and within the half width of the "
                        "plane; NaN outside the body or where no grain lies.");
    {
      CsvWriter csv({"time_s", "x_m", "y_m", "z_m", "v_n_m_s", "speed_m_s",
                     "aggregate_momentum_n_kg_m_s", "momentum_error"});
      for (const auto &r : rows)
        csv.row(r);
      csv.write(out.file("projectile.csv"));
    }
    write_final_state(out.file("final_state.h5"), sim->grains(), t_end);

    // Summary numbers.
    double err_max = 0;
    for (const auto &r : rows)
      err_max = std::max(err_max, r[7]);
    const auto & last = rows.back();
    const double wall = std::chrono::duration<double>(clock::now() - wall0).count();
    const double rate = double(done_steps - start) * double(sim->grains().size()) /
                        std::max(1e-9, progress.elapsed());
    JsonObject j;
    j.add("n_grains", double(body.n))
      .add("grain_density_kg_m3", rho)
      .add("packing_fraction", body.packing_fraction)
      .add("outer_radius_m", body.outer_radius)
      .add("normal_stiffness_n_m", contact.normal_stiffness)
      .add("target_p_speed_m_s", c.target_p_speed)
      .add("p_speed_prefactor", c.p_speed_prefactor)
      .add("mean_grain_diameter_m", c.mean_diameter)
      .add("projectile_max_overlap_m", c.projectile_overlap(rho))
      .add("impact_phase_step_s", dt_i)
      .add("later_phase_step_s", dt_l)
      .add("projectile_mass_kg", m_p)
      .add("projectile_radius_m", pj.radius)
      .add("projectile_speed_m_s", pj.speed)
      .add("projectile_final_v_n_m_s", last[4])
      .add("momentum_transfer_ratio", last[6] / p_ref)
      .add("max_momentum_error", err_max)
      .add("momentum_error_is", std::string("|P_total(t) - P_total(0)| / (m0 v0), "
                                            "P_total over all grains and the projectile"))
      .add("n_receivers", double(receivers.size()))
      .add("n_samples", double(receivers.times.size()))
      .add("max_peak_vr_m_s", peak(metrics.peak_vr))
      .add("gravity_evaluations", double(gravity.evaluations()))
      .add("tree_interactions_per_grain", gravity.tree().interactions_per_particle())
      .add("wall_time_s", wall)
      .add("particle_steps_per_s", rate);
    write_file_atomically(out.file("summary.json"), j.str());
    if (verbose)
      log << "dem: done: " << done_steps << " steps to t = " << t_end << " s; projectile v_n "
          << last[4] << " m/s (arrived at " << -pj.speed << "); momentum into the aggregate "
          << last[6] / p_ref << " m0 v0; largest momentum error " << err_max
          << " m0 v0\ndem: wall time " << Progress::format_duration(wall) << ", "
          << rate / 1e6 << " million particle-steps/s; processor time of the stepping loop "
          << cpu << " s; " << gravity.evaluations() << " gravity evaluations ("
          << gravity.tree().interactions_per_particle() << " interactions per grain)"
          << std::endl;
  }
} // namespace cocoa::dem
