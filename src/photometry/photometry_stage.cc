#include "photometry/photometry_stage.h"

#include "common/constants.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/progress.h"
#include "dispersion/heliocentric_orbit.h"
#include "photometry/dust_states.h"
#include "photometry/flyby.h"
#include "photometry/layer_optical_depth.h"
#include "photometry/nucleus.h"
#include "photometry/observer_geometry.h"
#include "photometry/optically_thick_cells.h"
#include "photometry/phase_function.h"
#include "photometry/sky_image.h"
#include "photometry/spacecraft_view.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace cocoa::photometry
{
  namespace
  {
    const std::string P = "Photometry/";
    const double      arcsec = constants::pi / (180 * 3600);

    struct Settings
    {
      std::string states_file, heights_file, height_column;
      DustLayer   layer;
      double      dust_albedo = 0.15, k_e = 1, mass_factor = 1;
      std::shared_ptr<PhaseFunction> dust_phase, nucleus_phase;
      CellSettings                   cells;
      double aperture_arcsec = 5, msun_H = -26.76, msun_out = -26.93;
      std::vector<double> apertures_arcsec; ///< of lightcurve_apertures.csv
      bool                particle_fluxes = false; ///< write particle_flux.h5
      std::string band;
      std::vector<Epoch> geometry_epochs;
      std::vector<double> sc_times;
      double      ca_distance = 51e3, ca_time = 167, sc_speed = 6600, sc_azimuth = 0;
      double      fov_deg = 2;
      std::size_t sc_pixels = 512;
      std::vector<double> sky_times;
      SkyImageSettings    sky;
      double              zero_point = 25;
    };

    std::string
    fmt(const char *f, double x)
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, f, x);
      return buf;
    }

    /// @p inputs: also check the input files (states.h5, heights.csv).
    Settings
    parse(const Parameters &p, const System &sys, bool inputs = true)
    {
      Settings s;
      s.states_file   = p.get(P + "Input/States file");
      s.heights_file  = p.get(P + "Input/Heights file");
      s.height_column = p.get(P + "Layer/Height") + "_height_m";
      auto &L         = s.layer;
      L.total_mass    = p.positive(P + "Layer/Total mass", "a mass must be positive.");
      L.exponent      = p.get_double(P + "Layer/Mass distribution exponent");
      L.radius_min    = p.positive(P + "Layer/Minimum radius");
      L.radius_max    = p.positive(P + "Layer/Maximum radius");
      if (!(L.radius_max > L.radius_min))
        throw p.error(P + "Layer/Maximum radius", "must exceed the minimum radius.");
      L.grain_density = p.positive(P + "Layer/Grain density");
      L.extinction    = p.positive(P + "Layer/Extinction efficiency");
      L.body_radius   = sys.dimorphos_radius;
      if (p.get(P + "Layer/Size distribution") == "size law")
        {
          L.use_size_law = true;
          L.size_law = dispersion::parse_size_law(p, P + "Layer", L.radius_min, L.radius_max)
                         .truncated_below(p.non_negative(P + "Layer/Smallest lofted radius"));
        }

      s.dust_albedo = p.in_open_interval(P + "Dust/Geometric albedo", 0, 1, "an albedo.");
      s.k_e         = p.positive(P + "Dust/Extinction efficiency");
      s.mass_factor = p.positive(P + "Dust/Mass factor");
      auto phase = [&](const std::string &sec) {
        const double slope = p.get_double(P + sec + "/Linear slope");
        const double G     = p.get_double(P + sec + "/Slope parameter G");
        if (!(slope >= 0))
          throw p.error(P + sec + "/Linear slope", "a phase slope must not be negative.");
        return make_phase_function(p.get(P + sec + "/Phase function"), slope, G);
      };
      s.dust_phase    = phase("Dust");
      s.nucleus_phase = phase("Nucleus");
      s.cells.max_per_cell = p.get_integer(P + "Dust/Particles per cell");
      s.cells.min_size     = p.positive(P + "Dust/Minimum cell size");

      s.aperture_arcsec = p.positive(P + "Earth/Aperture radius", "an aperture radius must be positive.");
      s.apertures_arcsec = p.get_doubles(P + "Earth/Aperture radii");
      for (double r : s.apertures_arcsec)
        if (!(r > 0))
          throw p.error(P + "Earth/Aperture radii",
                        "every aperture radius must be positive (have " + fmt("%g", r) + ").");
      s.particle_fluxes = p.get_bool(P + "Earth/Particle fluxes");
      s.msun_H   = p.get_double(P + "Earth/Solar magnitude in the band of H");
      s.msun_out = p.get_double(P + "Earth/Solar magnitude in the output band");
      s.band     = p.get(P + "Earth/Output band");
      for (const std::string &item : p.get_list(P + "Earth/Geometry epochs"))
        try
          {
            s.geometry_epochs.push_back(Epoch::parse(item));
          }
        catch (const InputError &x)
          {
            throw p.error(P + "Earth/Geometry epochs", x.what());
          }
      s.sky_times         = p.get_doubles(P + "Sky image/Times");
      s.sky.pixels        = p.get_integer(P + "Sky image/Pixels");
      s.sky.pixel_scale   = p.positive(P + "Sky image/Pixel scale");
      s.sky.seeing_fwhm   = p.non_negative(P + "Sky image/Seeing");
      s.zero_point        = p.get_double(P + "Sky image/Zero point");

      s.sc_times    = p.get_doubles(P + "Spacecraft/Times");
      s.ca_distance = p.positive(P + "Spacecraft/Closest approach distance");
      s.ca_time     = p.get_double(P + "Spacecraft/Closest approach time");
      s.sc_speed    = p.positive(P + "Spacecraft/Speed");
      s.sc_azimuth  = p.get_double(P + "Spacecraft/Closest approach azimuth") * constants::deg;
      s.fov_deg     = p.in_open_interval(P + "Spacecraft/Field of view", 0, 90, "a field of view");
      s.sc_pixels   = p.get_integer(P + "Spacecraft/Pixels");
      if (s.ca_distance <= sys.dimorphos_radius)
        throw p.error(P + "Spacecraft/Closest approach distance",
                      "the spacecraft would hit Dimorphos.");

      // The inputs must hold what is asked for, before any work.
      if (!inputs)
        return s;
      if (!std::filesystem::exists(s.states_file))
        throw p.error(P + "Input/States file",
                      "no such file; run cocoa-dispersion first (its states.h5).");
      const DustStates st = DustStates::read(s.states_file);
      for (double t : s.sc_times)
        if (!st.find(st.early, t))
          throw p.error(P + "Spacecraft/Times",
                        "no early snapshot at " + fmt("%g", t) + " s in '" + s.states_file +
                          "' (it has " + list_times(st.early) +
                          "; see Dispersion/Early phase/Snapshot times).");
      for (double t : s.sky_times)
        if (!st.find(st.late, t))
          throw p.error(P + "Sky image/Times",
                        "no late snapshot at " + fmt("%g", t) + " s in '" + s.states_file +
                          "' (it has " + list_times(st.late) +
                          "; see Dispersion/Late phase/Output times).");
      if (!s.heights_file.empty())
        {
          CsvTable h(s.heights_file);
          if (!h.has(s.height_column))
            throw p.error(P + "Layer/Height", "'" + s.heights_file + "' has no column " +
                                                s.height_column + ".");
        }
      return s;
    }

    /// Observer geometry for a target state at emission time, the observer
    /// (Earth) taken a light time later.
    struct EarthView
    {
      Geometry g;
      Vec3     earth;
      Epoch    observed;
    };
    EarthView
    earth_view(const Epoch &impact, double t, const Vec3 &B, const Vec3 &VB)
    {
      EarthView ev;
      double    lt = 0;
      for (int it = 0; it < 3; ++it)
        {
          ev.observed = impact.plus_seconds(t + lt);
          Vec3 ve;
          earth_heliocentric(terrestrial_time(ev.observed), ev.earth, ve);
          // Geometry of B itself (no further light-time shift of the target).
          ev.g = observe(B, Vec3{}, ev.earth);
          lt   = ev.g.light_time_s;
        }
      ev.g.pa_minus_v_deg = position_angle(ev.g, -VB);
      return ev;
    }

    /// The macro-particles of a late snapshot projected on Earth's sky.
    std::vector<SkyParticle>
    project(const DustStates &st, const Snapshot &s, const EarthView &ev,
            const Settings &set, bool angles, double &sigma_total,
            std::vector<std::size_t> *index = nullptr)
    {
      std::vector<SkyParticle> out;
      sigma_total = 0;
      const Vec3 rho = s.barycentre - ev.earth;
      const Vec3 los = ev.g.line_of_sight;
      // The bodies' umbrae: a grain in one scatters no sunlight (it still
      // dims what lies behind it). Cylinders along the anti-solar direction,
      // cut at the umbra's length R / (angular radius of the Sun).
      const Vec3   to_sun  = -unit(s.barycentre);
      const double sun_ang = 6.957e8 / norm(s.barycentre);
      auto in_umbra = [&](const Vec3 &x) {
        const std::pair<Vec3, double> bodies[2] = {{s.x_dimorphos, st.dimorphos_radius},
                                                   {s.x_didymos, st.didymos_radius}};
        for (const auto &[c, R] : bodies)
          {
            const Vec3   q     = x - c;
            const double along = dot(q, to_sun);
            if (along < 0 && along > -R / sun_ang && norm(q - along * to_sun) < R)
              return true;
          }
        return false;
      };
      for (std::size_t i = 0; i < s.r.size(); ++i)
        {
          if (s.status[i] != 1 && s.status[i] != 4)
            continue;
          const Vec3   h = s.barycentre + s.r[i];
          const Vec3   d = h - ev.earth;
          const double z = dot(d, los);
          if (z <= 0)
            continue;
          SkyParticle q;
          const double ex = dot(d, ev.g.east) / z, ny = dot(d, ev.g.north) / z; // rad
          q.x     = angles ? ex : ex * ev.g.delta_m;
          q.y     = angles ? ny : ny * ev.g.delta_m;
          q.depth = z - dot(rho, los);
          const double sig   = set.mass_factor * st.cross_section(i);
          const double alpha = dispersion::angle_between(-h, ev.earth - h) / constants::deg;
          q.sigma_ext = set.k_e * sig;
          q.flux      = in_umbra(s.r[i]) ?
                          0.0 :
                          set.dust_albedo * sig * set.dust_phase->value(alpha) /
                            (constants::pi * std::pow(norm(h) / constants::au, 2) * dot(d, d));
          sigma_total += sig;
          out.push_back(q);
          if (index)
            index->push_back(i);
        }
      return out;
    }

    void
    write_optical_depth(const Settings &s, RunContext &ctx, std::ostream &log)
    {
      CsvWriter csv({"time_s", "height_m", "tau", "transmission"});
      const DustLayer &L = s.layer;
      log << "Layer optical depth (PHYSICS.md section 6): M_ej = " << L.total_mass << " kg, "
          << (L.use_size_law ? L.size_law.describe() :
                               "f(m) ~ m^" + fmt("%g", L.exponent) + ", radii " +
                                 fmt("%g", L.radius_min) + "-" + fmt("%g", L.radius_max) + " m")
          << ", rho = " << L.grain_density << " kg/m^3, k_e = "
          << L.extinction << ": cross-section " << L.cross_section() << " m^2, tau(h -> 0) = "
          << L.extinction * L.cross_section() / (2 * constants::pi * L.body_radius * L.body_radius)
          << "\n";
      if (s.heights_file.empty())
        return;
      const CsvTable h(s.heights_file);
      const auto &   t  = h.column("time_s");
      const auto &   hh = h.column(s.height_column);
      std::size_t    n  = 0;
      for (std::size_t k = 0; k < h.rows(); ++k)
        {
          if (!(hh[k] > 0))
            continue; // no layer yet (t = 0) or nothing in flight
          const double tau = L.optical_depth(hh[k]);
          csv.row({t[k], hh[k], tau, std::exp(-tau)});
          ++n;
        }
      csv.write(ctx.output.file("optical_depth.csv"));
      log << "  " << n << " rows from " << s.heights_file << " (layer height = "
          << s.height_column << ")\n";
    }

    void
    spacecraft_views(const Settings &s, const DustStates &st, const System &sys,
                     RunContext &ctx, std::ostream &log)
    {
      if (s.sc_times.empty())
        return;
      const Vec3  n   = Vec3(sys.impact_direction());
      const Vec3  sun = st.sun_direction_body;
      const Flyby fb  = Flyby::along_impact(n, sun, s.ca_distance, s.ca_time, s.sc_speed,
                                           s.sc_azimuth);
      const double GMs = constants::G * (sys.didymos_mass + sys.dimorphos_mass);
      const double a   = sys.mutual_semi_major_axis;
      const double nm  = std::sqrt(GMs / (a * a * a));
      CsvWriter csv({"time_s", "distance_m", "phase_deg", "mean_tau_disk", "mean_transmission_disk",
                     "mean_tau_impacted", "mean_transmission_impacted", "max_tau", "disk_pixels",
                     "impacted_pixels", "pixel_scale_m", "sampling_error_tau_disk",
                     "sampling_error_tau_impacted"});
      for (double t : s.sc_times)
        {
          const Snapshot *snap = st.find(st.early, t);
          Grains          g;
          for (std::size_t i = 0; i < snap->r.size(); ++i)
            if (snap->status[i] == 1)
              {
                g.r.push_back(snap->r[i]);
                g.sigma.push_back(s.mass_factor * st.cross_section(i));
                g.sigma_ext.push_back(s.k_e * s.mass_factor * st.cross_section(i));
              }
          std::vector<Body> bodies = {
            {Vec3{}, sys.dimorphos_radius, sys.geometric_albedo},
            {a * Vec3{-std::sin(nm * t), std::cos(nm * t), 0}, sys.didymos_radius,
             sys.geometric_albedo}};
          Camera cam;
          cam.position      = fb.position(t);
          cam.field_of_view = s.fov_deg * constants::deg;
          cam.pixels        = s.sc_pixels;
          const View v = render_view(cam, sun, bodies, n, g, *s.dust_phase, s.dust_albedo);
          csv.row({t, v.distance, v.phase_deg, v.mean_tau_disk, v.mean_transmission_disk,
                   v.mean_tau_impacted, v.mean_transmission_impacted, v.max_tau,
                   double(v.disk_pixels), double(v.impacted_pixels), v.pixel_scale_m,
                   v.sampling_error_tau_disk, v.sampling_error_tau_impacted});
          char buf[300];
          std::snprintf(buf, sizeof buf,
                        "  spacecraft at +%g s: %.1f km, phase %.1f deg, %zu grains; over "
                        "Dimorphos' disk <tau> = %.3g (<exp(-tau)> = %.3g), impacted "
                        "hemisphere %.3g (%.3g) +- %.2g (macro-particle sampling)\n",
                        t, v.distance / 1e3, v.phase_deg, g.r.size(), v.mean_tau_disk,
                        v.mean_transmission_disk, v.mean_tau_impacted, v.mean_transmission_impacted,
                        v.sampling_error_tau_impacted);
          log << buf;
          for (const FitsImage *img : {&v.image, &v.tau})
            {
              FitsImage out   = *img;
              const bool is_tau = img == &v.tau;
              out.key("OBJECT", "Dimorphos", "seen through its ejecta");
              out.key("TELESCOP", "cocoa synthetic", "LICIACube-like flyby");
              out.key("BUNIT", is_tau ? "tau" : "I/F", is_tau ? "optical depth in front of the surface"
                                                               : "radiance factor pi I / F_sun");
              out.key("T_IMPACT", t, "[s] time after the impact");
              out.key("DIST_KM", v.distance / 1e3, "[km] spacecraft to Dimorphos");
              out.key("PHANG", v.phase_deg, "[deg] Sun-Dimorphos-spacecraft angle");
              out.key("FOV", s.fov_deg, "[deg] full field of view");
              out.key("PIXSCALE", s.fov_deg / s.sc_pixels * 3600, "[arcsec/pixel]");
              out.key("PIXSC_M", v.pixel_scale_m, "[m/pixel] at Dimorphos");
              out.key("MEANTAU", v.mean_tau_disk, "mean tau over Dimorphos' disk");
              out.key("MEANTRN", v.mean_transmission_disk, "mean exp(-tau) over the disk");
              out.key("SUN_X", v.sun_right, "Sun direction projected: along columns");
              out.key("SUN_Y", v.sun_up, "Sun direction projected: along rows");
              out.comment("Up: Dimorphos' spin axis projected; Lambert surfaces (A = 1.5 p), "
                          "single-scattering dust, surface dimmed by exp(-tau).");
              const std::string name = "spacecraft_" + fmt("%g", t) + "s" + (is_tau ? "_tau" : "") + ".fits";
              out.write(ctx.output.file(name));
            }
        }
      csv.write(ctx.output.file("line_of_sight.csv"));
    }

    /// The dust and the nucleus in one circular aperture of radius @p R_ap [m]
    /// on the sky, the nucleus (flux @p F_nuc) dimmed by the dust in front.
    struct ApertureView
    {
      ApertureFlux flux;
      double       radius_m = 0, sigma_in = 0, n_in = 0, F_total = 0;
    };
    ApertureView
    aperture_view(const std::vector<SkyParticle> &p, double R_ap, const Settings &s, double F_nuc)
    {
      ApertureView v;
      v.radius_m = R_ap;
      v.flux     = aperture_flux(p, R_ap, s.cells);
      for (const auto &q : p)
        if (q.x * q.x + q.y * q.y <= R_ap * R_ap)
          {
            v.sigma_in += q.sigma_ext / s.k_e;
            ++v.n_in;
          }
      v.F_total = F_nuc * std::exp(-v.flux.tau_centre) + v.flux.thick;
      return v;
    }

    void
    lightcurve_and_images(const Settings &s, const DustStates &st, const System &sys,
                          RunContext &ctx, std::ostream &log)
    {
      if (st.late.empty())
        {
          log << "  states.h5 has no late snapshots: no light curve (Dispersion/Late "
                 "phase/Enabled)\n";
          return;
        }
      CsvWriter csv({"epoch_utc", "days_after_impact", "mag_total", "mag_nucleus", "delta_mag",
                     "mag_dust", "mag_dust_thin", "tau_nucleus", "r_au", "delta_au",
                     "phase_deg", "aperture_km", "particles_in_aperture",
                     "cross_section_m2"});
      CsvWriter multi({"aperture_arcsec", "epoch_utc", "days_after_impact", "mag_total",
                       "mag_nucleus", "delta_mag", "mag_dust", "mag_dust_thin", "tau_nucleus",
                       "aperture_km", "particles_in_aperture", "cross_section_m2",
                       "delta_mag_lofted_only", "delta_mag_crater_only"});
      const Epoch  impact = sys.impact_epoch;
      const double colour = s.msun_out - s.msun_H; // band of H -> output band
      std::vector<std::vector<std::vector<std::string>>> per_aperture(s.apertures_arcsec.size());
      // particle_flux.h5: each macro-particle's thin flux in each aperture and epoch.
      std::vector<double> fluxes(s.particle_fluxes ?
                                   s.apertures_arcsec.size() * st.late.size() * st.mass.size() :
                                   0, 0.0);
      std::vector<double> nucleus_flux, days;
      for (const auto &snap : st.late)
        {
          const EarthView ev = earth_view(impact, snap.time, snap.barycentre, snap.barycentre_v);
          const double m_nuc = nucleus_magnitude(sys.absolute_magnitude, ev.g.r_au,
                                                 ev.g.delta_au, ev.g.phase_deg,
                                                 *s.nucleus_phase) + colour;
          double              sig_all = 0;
          std::vector<std::size_t> index;
          const auto               p = project(st, snap, ev, s, false, sig_all, &index);
          // The same sky with one population only (0 lofted dust, 1 crater ejecta).
          std::vector<SkyParticle> only[2];
          for (std::size_t i = 0; i < p.size(); ++i)
            only[st.population[index[i]] == 1 ? 1 : 0].push_back(p[i]);
          const double F_nuc   = std::pow(10.0, -0.4 * (m_nuc - s.msun_out));
          const ApertureView main = aperture_view(p, s.aperture_arcsec * arcsec * ev.g.delta_m, s, F_nuc);
          const ApertureFlux &af  = main.flux;
          const double R_ap = main.radius_m, sig_in = main.sigma_in, n_in = main.n_in;
          const double m_total = s.msun_out - 2.5 * std::log10(main.F_total);
          auto mag = [&](double F) { return F > 0 ? s.msun_out - 2.5 * std::log10(F) : NAN; };
          csv.row_text({ev.observed.iso(), format_number(snap.time / constants::day),
                        format_number(m_total), format_number(m_nuc),
                        format_number(m_total - m_nuc), format_number(mag(af.thick)),
                        format_number(mag(af.thin)), format_number(af.tau_centre),
                        format_number(ev.g.r_au), format_number(ev.g.delta_au),
                        format_number(ev.g.phase_deg), format_number(R_ap / 1e3),
                        format_number(n_in), format_number(sig_in)});
          char buf[300];
          std::snprintf(buf, sizeof buf,
                        "  +%8.4f d  %s  r %.4f au  Delta %.4f au  phase %5.1f  nucleus %.3f  "
                        "total %.3f  (%+.3f mag, tau_nucleus %.3g)\n",
                        snap.time / constants::day, ev.observed.iso().c_str(), ev.g.r_au,
                        ev.g.delta_au, ev.g.phase_deg, m_nuc, m_total, m_total - m_nuc,
                        af.tau_centre);
          log << buf;
          nucleus_flux.push_back(F_nuc);
          days.push_back(snap.time / constants::day);
          for (std::size_t a = 0; a < s.apertures_arcsec.size(); ++a)
            {
              const double       R = s.apertures_arcsec[a] * arcsec * ev.g.delta_m;
              const ApertureView v = aperture_view(p, R, s, F_nuc);
              if (s.particle_fluxes)
                {
                  const std::size_t n = st.mass.size(), k = &snap - st.late.data();
                  auto *row = &fluxes[(a * st.late.size() + k) * n];
                  for (std::size_t i = 0; i < p.size(); ++i)
                    if (p[i].x * p[i].x + p[i].y * p[i].y <= R * R)
                      row[index[i]] = p[i].flux;
                }
              double             dm_only[2];
              for (int k = 0; k < 2; ++k)
                dm_only[k] = only[k].empty() ? 0.0 :
                                               mag(aperture_view(only[k], R, s, F_nuc).F_total) - m_nuc;
              per_aperture[a].push_back(
                {format_number(s.apertures_arcsec[a]), ev.observed.iso(),
                 format_number(snap.time / constants::day), format_number(mag(v.F_total)),
                 format_number(m_nuc), format_number(mag(v.F_total) - m_nuc),
                 format_number(mag(v.flux.thick)), format_number(mag(v.flux.thin)),
                 format_number(v.flux.tau_centre), format_number(v.radius_m / 1e3),
                 format_number(v.n_in), format_number(v.sigma_in), format_number(dm_only[0]),
                 format_number(dm_only[1])});
            }
        }
      csv.write(ctx.output.file("lightcurve.csv"));
      for (const auto &rows : per_aperture)
        for (const auto &r : rows)
          multi.row_text(r);
      multi.write(ctx.output.file("lightcurve_apertures.csv"));
      if (s.particle_fluxes)
        {
          AtomicFile f(ctx.output.file("particle_flux.h5"));
          {
            H5Writer h5(f.temp());
            h5.write("flux", fluxes, {s.apertures_arcsec.size(), st.late.size(), st.mass.size()},
                     "flux relative to the Sun's at 1 au");
            h5.write("nucleus_flux", nucleus_flux, "flux relative to the Sun's at 1 au");
            h5.write("days_after_impact", days, "d");
            h5.write("aperture_arcsec", s.apertures_arcsec, "arcsec");
            std::vector<double> m(st.mass);
            for (auto &x : m)
              x *= s.mass_factor;
            h5.write("mass_kg", m, "kg");
            h5.write("radius_m", st.radius, "m");
            h5.write("population", st.population, "-");
            h5.attribute("solar_magnitude", s.msun_out);
            h5.attribute("band", s.band);
            h5.attribute("note", "optically thin flux of each macro-particle inside each aperture "
                                 "(0 outside or in a shadow), the nucleus undimmed");
            h5.close();
          }
          f.commit();
        }

      for (double t : s.sky_times)
        {
          const Snapshot &snap = *st.find(st.late, t);
          const EarthView ev   = earth_view(impact, t, snap.barycentre, snap.barycentre_v);
          const double m_nuc = nucleus_magnitude(sys.absolute_magnitude, ev.g.r_au,
                                                 ev.g.delta_au, ev.g.phase_deg,
                                                 *s.nucleus_phase) + colour;
          double     sig_all = 0;
          const auto p       = project(st, snap, ev, s, true, sig_all);
          FitsImage  img = render_sky(p, std::pow(10.0, -0.4 * (m_nuc - s.msun_out)),
                                     ev.g.delta_m, s.sky);
          const double k = std::pow(10.0, 0.4 * (s.zero_point - s.msun_out));
          for (auto &x : img.data)
            x = float(x * k);
          const double scale = s.sky.pixel_scale / 3600; // deg
          const double c     = double(s.sky.pixels / 2) + 1;  // 1-based pixel of the nucleus
          img.key("OBJECT", "65803 Didymos", "with the DART ejecta (synthetic)");
          img.key("TELESCOP", "cocoa synthetic", "geocentric observer, no noise");
          img.key("FILTER", s.band, "band of the solar magnitude used");
          img.key("DATE-OBS", ev.observed.iso(), "UTC at the observer (light time included)");
          img.key("TIMESYS", "UTC", "");
          img.key("MJD-OBS", ev.observed.julian_date() - 2400000.5, "UTC modified Julian date");
          img.key("T_IMPACT", t, "[s] after the impact, at the asteroid");
          img.key("RADESYS", "ICRS", "");
          img.key("EQUINOX", 2000.0, "");
          img.key("CTYPE1", "RA---TAN", "gnomonic projection");
          img.key("CTYPE2", "DEC--TAN", "");
          img.key("CUNIT1", "deg", "");
          img.key("CUNIT2", "deg", "");
          img.key("CRVAL1", ev.g.ra_deg, "[deg] RA of the barycentre (geometric, geocentric)");
          img.key("CRVAL2", ev.g.dec_deg, "[deg] Dec of the barycentre");
          img.key("CRPIX1", c, "pixel of the nucleus");
          img.key("CRPIX2", c, "");
          img.key("CDELT1", -scale, "[deg/pixel] east to the left");
          img.key("CDELT2", scale, "[deg/pixel] north up");
          img.key("PIXSCALE", s.sky.pixel_scale, "[arcsec/pixel]");
          img.key("PIXSC_KM", s.sky.pixel_scale * arcsec * ev.g.delta_m / 1e3, "[km/pixel] at Didymos");
          img.key("SEEING", s.sky.seeing_fwhm, "[arcsec] FWHM of the Gaussian PSF");
          img.key("BUNIT", "counts", "m = MAGZP - 2.5 log10(sum of counts)");
          img.key("MAGZP", s.zero_point, "magnitude zero point");
          img.key("R_HELIO", ev.g.r_au, "[au] heliocentric distance");
          img.key("DELTA", ev.g.delta_au, "[au] geocentric distance");
          img.key("PHANG", ev.g.phase_deg, "[deg] solar phase angle");
          img.key("PA_SUN", ev.g.pa_sun_deg, "[deg] position angle of the Sun direction");
          img.key("PSANG", ev.g.pa_antisun_deg, "[deg] PA of the anti-solar direction");
          img.key("PSAMV", ev.g.pa_minus_v_deg, "[deg] PA of the negative velocity");
          img.key("MAG_NUC", m_nuc, "bare-system magnitude in FILTER");
          img.comment("Dust: geometric cross-section x albedo x phase function, per-pixel "
                      "slab factor (1-exp(-tau))/tau; nucleus dimmed by exp(-tau_front).");
          img.write(ctx.output.file("sky_" + fmt("%g", t) + "s.fits"));
          log << "  sky image at +" << t / constants::day << " d: " << s.sky.pixels << "^2 pixels of "
              << s.sky.pixel_scale << "\" (" << s.sky.pixel_scale * arcsec * ev.g.delta_m / 1e3
              << " km), PA of the Sun " << ev.g.pa_sun_deg << " deg\n";
        }
    }

    /// The bare system seen from Earth at the listed UTC epochs, from the
    /// System's heliocentric elements.
    void
    write_geometry(const Settings &s, const System &sys, RunContext &ctx, std::ostream &log)
    {
      if (s.geometry_epochs.empty())
        return;
      const dispersion::HeliocentricOrbit orbit(sys.heliocentric, sys.impact_epoch,
                                                constants::GM_sun);
      CsvWriter csv({"epoch_utc", "tt_minus_utc_s", "r_au", "delta_au", "phase_deg", "ra_deg",
                     "dec_deg", "pa_sun_deg", "pa_antisun_deg", "pa_minus_v_deg",
                     "light_time_s", "mag_nucleus"});
      for (const Epoch &e : s.geometry_epochs)
        {
          const TerrestrialTime tt = terrestrial_time(e);
          Vec3                  re, ve;
          earth_heliocentric(tt, re, ve);
          const auto     st = orbit.state(e.seconds_since(sys.impact_epoch));
          const Geometry g  = observe(st.r, st.v, re);
          const double   m  = nucleus_magnitude(sys.absolute_magnitude, g.r_au, g.delta_au,
                                             g.phase_deg, *s.nucleus_phase) +
                           (s.msun_out - s.msun_H);
          csv.row_text({e.iso(), format_number(tt.tt_minus_utc), format_number(g.r_au),
                        format_number(g.delta_au), format_number(g.phase_deg),
                        format_number(g.ra_deg), format_number(g.dec_deg),
                        format_number(g.pa_sun_deg), format_number(g.pa_antisun_deg),
                        format_number(g.pa_minus_v_deg), format_number(g.light_time_s),
                        format_number(m)});
          char buf[260];
          std::snprintf(buf, sizeof buf,
                        "  %s: r %.4f au, Delta %.4f au, phase %.2f deg, RA %.3f, Dec %.3f, "
                        "PA(Sun) %.1f deg, %s %.3f\n",
                        e.iso().c_str(), g.r_au, g.delta_au, g.phase_deg, g.ra_deg, g.dec_deg,
                        g.pa_sun_deg, s.band.c_str(), m);
          log << buf;
        }
      csv.write(ctx.output.file("geometry.csv"));
    }

    void
    run(RunContext &ctx)
    {
      const Settings s = parse(ctx.parameters, ctx.system);
      if (!ctx.verbose)
        return; // serial stage: rank 0 does the work
      std::ostream &   log = std::cout;
      Progress         clock("photometry", 0, false);
      const DustStates st  = DustStates::read(s.states_file);
      log << "Dust: " << st.mass.size() << " macro-particles from " << s.states_file
          << " (mass x " << s.mass_factor << ")"
          << "; albedo " << s.dust_albedo << ", " << s.dust_phase->describe()
          << "; nucleus: H = " << ctx.system.absolute_magnitude << ", "
          << s.nucleus_phase->describe() << "\n";
      log << "Observer geometry (ERFA; geocentric, geometric positions, light time "
             "included) of the bare system:\n";
      write_geometry(s, ctx.system, ctx, log);
      write_optical_depth(s, ctx, log);
      spacecraft_views(s, st, ctx.system, ctx, log);
      log << "Light curve in a " << s.aperture_arcsec << "\" aperture (" << s.band
          << "; optically thick cells: at most " << s.cells.max_per_cell
          << " macro-particles, down to " << s.cells.min_size << " m)\n";
      lightcurve_and_images(s, st, ctx.system, ctx, log);
      log << "done in " << Progress::format_duration(clock.elapsed()) << "; wrote "
          << ctx.output.directory() << "/{optical_depth.csv, line_of_sight.csv, "
          << "lightcurve.csv, *.fits}\n";
    }
  } // namespace

  void
  declare_parameters(ParameterHandler &prm)
  {
    using namespace Patterns;
    cocoa::declare(prm, P + "Input/States file", "results/dispersion/states.h5", Anything(),
                   "path", "states.h5 written by cocoa-dispersion.");
    cocoa::declare(prm, P + "Input/Heights file", "results/dispersion/heights.csv",
                   Anything(), "path",
                   "heights.csv of cocoa-dispersion: the layer heights h(t) of "
                   "optical_depth.csv (empty: no optical_depth.csv).");
    cocoa::declare(prm, P + "Layer/Height", "median", Selection("median|mean|max"), "-",
                   "Which height of heights.csv is the layer height h.");
    cocoa::declare(prm, P + "Layer/Total mass", "3e6", Double(), "kg",
                   "M_ej of the analytic layer model (PHYSICS.md section 6).");
    cocoa::declare(prm, P + "Layer/Mass distribution exponent", "-3.2", Double(), "-",
                   "beta of the grain mass distribution f(m) = C m^beta.");
    cocoa::declare(prm, P + "Layer/Size distribution", "mass exponent",
                   Selection("mass exponent|size law"), "-",
                   "'mass exponent': f(m) = C m^beta of PHYSICS.md section 6; 'size law': "
                   "dN/ds of the Layer's Size law entries (a power law or a broken one) on "
                   "the same radii.");
    dispersion::declare_size_law(prm, P + "Layer", -3.5);
    cocoa::declare(prm, P + "Layer/Smallest lofted radius", "0", Double(0), "m",
                   "With Size distribution = size law: grains below this radius are left "
                   "out (cohesion held them; the pipeline sets it from the ejecta stage).");
    cocoa::declare(prm, P + "Layer/Minimum radius", "1e-3", Double(), "m",
                   "Smallest grain radius a of the layer model.");
    cocoa::declare(prm, P + "Layer/Maximum radius", "1e-2", Double(), "m",
                   "Largest grain radius b.");
    cocoa::declare(prm, P + "Layer/Grain density", "2170", Double(), "kg/m^3",
                   "Grain density of the layer model.");
    cocoa::declare(prm, P + "Layer/Extinction efficiency", "1", Double(), "-",
                   "k_e (1 by default; 2 in the geometric-optics limit, diffraction "
                   "included).");
    cocoa::declare(prm, P + "Dust/Geometric albedo", "0.15", Double(), "-",
                   "Geometric albedo of the grains (the bodies' by default).");
    cocoa::declare(prm, P + "Dust/Extinction efficiency", "1", Double(), "-",
                   "k_e of the simulated grains, for tau along lines of sight and the "
                   "optically thick correction.");
    cocoa::declare(prm, P + "Dust/Mass factor", "1", Double(), "-",
                   "Multiplies the mass of every macro-particle of states.h5 (and so "
                   "its cross-section): scales the ejected mass without rerunning "
                   "the dispersion.");
    cocoa::declare(prm, P + "Dust/Phase function", "Schleicher-Marcus",
                   Selection("Schleicher-Marcus|linear|HG|isotropic"), "-",
                   "Phase function of the grains.");
    cocoa::declare(prm, P + "Dust/Linear slope", "0.035", Double(), "mag/deg",
                   "Slope of the linear phase law (Phase function = linear).");
    cocoa::declare(prm, P + "Dust/Slope parameter G", "0.15", Double(), "-",
                   "G of the H,G law (Phase function = HG).");
    cocoa::declare(prm, P + "Dust/Particles per cell", "16", Integer(1), "-",
                   "Sky-plane cells for the optically thick correction hold at most "
                   "this many macro-particles.");
    cocoa::declare(prm, P + "Dust/Minimum cell size", "1", Double(), "m",
                   "Cells are not split below this side.");
    cocoa::declare(prm, P + "Nucleus/Phase function", "HG",
                   Selection("Schleicher-Marcus|linear|HG|isotropic"), "-",
                   "Phase law of the bare Didymos system.");
    cocoa::declare(prm, P + "Nucleus/Linear slope", "0.04", Double(), "mag/deg",
                   "Slope of the linear law (Phase function = linear).");
    cocoa::declare(prm, P + "Nucleus/Slope parameter G", "0.20", Double(), "-",
                   "G of the H,G law; 0.20 goes with H = 18.16 (Pravec et al. 2022).");
    cocoa::declare(prm, P + "Earth/Aperture radius", "5", Double(), "arcsec",
                   "Radius of the photometric aperture centred on the system.");
    cocoa::declare(prm, P + "Earth/Aperture radii", "2, 5, 13.6", List(Double()), "arcsec",
                   "Radii of the apertures of lightcurve_apertures.csv (one light curve "
                   "each; empty: none): 2 and 5 arcsec as the Danish 1.54 m photometry, "
                   "13.6 arcsec as the eVscopes' (data/observations/dart_2022.csv).");
    cocoa::declare(prm, P + "Earth/Particle fluxes", "false", Bool(), "-",
                   "Write particle_flux.h5: the optically thin flux of every macro-particle "
                   "in every aperture of Aperture radii at every epoch (the inversion "
                   "reweights them, tools/cocoa_invert.py).");
    cocoa::declare(prm, P + "Earth/Solar magnitude in the band of H", "-26.76", Double(),
                   "mag", "The Sun's apparent magnitude at 1 au in the band of H (V).");
    cocoa::declare(prm, P + "Earth/Solar magnitude in the output band", "-26.93", Double(),
                   "mag", "The Sun's apparent magnitude at 1 au in the band of the results "
                          "(SDSS r, Willmer 2018); dust and nucleus are taken solar-coloured.");
    cocoa::declare(prm, P + "Earth/Output band", "r (SDSS)", Anything(), "-",
                   "Name of that band, for the outputs.");
    cocoa::declare(prm, P + "Earth/Geometry epochs",
                   "2022-09-26 23:14:00, 2022-09-27 23:14:00, 2022-10-04 00:00:00",
                   Anything(), "UTC",
                   "Comma-separated UTC epochs at which geometry.csv gives the bare "
                   "system's distances, phase angle, RA/Dec, position angles and "
                   "magnitude (empty: none).");
    cocoa::declare(prm, P + "Sky image/Times", "86400", List(Double()), "s",
                   "Late snapshot times of the sky-plane images (sky_<t>s.fits).");
    cocoa::declare(prm, P + "Sky image/Pixels", "400", Integer(8, 8192), "-",
                   "Width and height of the sky image.");
    cocoa::declare(prm, P + "Sky image/Pixel scale", "1", Double(), "arcsec",
                   "Pixel size of the sky image.");
    cocoa::declare(prm, P + "Sky image/Seeing", "1.5", Double(), "arcsec",
                   "FWHM of the Gaussian PSF (0: none).");
    cocoa::declare(prm, P + "Sky image/Zero point", "25", Double(), "mag",
                   "m = zero point - 2.5 log10(counts).");
    cocoa::declare(prm, P + "Spacecraft/Times", "100, 167", List(Double()), "s",
                   "Early snapshot times of the spacecraft views (and of the optical "
                   "depth along its lines of sight).");
    cocoa::declare(prm, P + "Spacecraft/Closest approach distance", "51e3", Double(), "m",
                   "LICIACube's closest approach to Dimorphos.");
    cocoa::declare(prm, P + "Spacecraft/Closest approach time", "167", Double(), "s",
                   "Its time after the impact.");
    cocoa::declare(prm, P + "Spacecraft/Speed", "6600", Double(), "m/s",
                   "Speed relative to Dimorphos (LICIACube trailed DART, moving along "
                   "the impact direction).");
    cocoa::declare(prm, P + "Spacecraft/Closest approach azimuth", "60", Double(), "deg",
                   "Direction of the closest-approach point about the track, from the "
                   "Sun's side: sets the phase angle of the flyby.");
    cocoa::declare(prm, P + "Spacecraft/Field of view", "2.06", Double(), "deg",
                   "Full field of view (LICIACube's LEIA: 2.06 deg).");
    cocoa::declare(prm, P + "Spacecraft/Pixels", "512", Integer(8, 8192), "-",
                   "Width and height of the spacecraft images.");
  }

  Stage
  make_stage()
  {
    Stage s;
    s.name        = "photometry";
    s.purpose     = "optical depth of the dust, LICIACube's view through it, and the "
                    "light curve and images seen from Earth";
    s.parallelism = "serial: rank 0 does the work (other ranks wait); the cost is "
                    "a few seconds per snapshot.";
    s.declare     = declare_parameters;
    s.check       = [](const Parameters &p, const System &sys) { parse(p, sys); };
    s.check_parameters = [](const Parameters &p, const System &sys) { parse(p, sys, false); };
    s.run         = run;
    return s;
  }
} // namespace cocoa::photometry
