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
#include "photometry/photometry_settings.h"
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
    const double arcsec = constants::pi / (180 * 3600);

    std::string
    fmt(const char *f, double x)
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, f, x);
      return buf;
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
    project(const DustStates &st, const Snapshot &s, const EarthView &ev, const Settings &set,
            bool angles, double &sigma_total, std::vector<std::size_t> *index = nullptr)
    {
      std::vector<SkyParticle> out;
      sigma_total    = 0;
      const Vec3 rho = s.barycentre - ev.earth;
      const Vec3 los = ev.g.line_of_sight;
      // The bodies' umbrae: a grain in one scatters no sunlight (it still
      // dims what lies behind it). Cylinders along the anti-solar direction,
      // cut at the umbra's length R / (angular radius of the Sun).
      const Vec3   to_sun   = -unit(s.barycentre);
      const double sun_ang  = 6.957e8 / norm(s.barycentre);
      auto         in_umbra = [&](const Vec3 &x) {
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
          SkyParticle  q;
          const double ex = dot(d, ev.g.east) / z, ny = dot(d, ev.g.north) / z; // rad
          q.x                = angles ? ex : ex * ev.g.delta_m;
          q.y                = angles ? ny : ny * ev.g.delta_m;
          q.depth            = z - dot(rho, los);
          const double sig   = set.mass_factor * st.cross_section(i);
          const double alpha = dispersion::angle_between(-h, ev.earth - h) / constants::deg;
          q.sigma_ext        = set.k_e * sig;
          q.flux             = in_umbra(s.r[i]) ?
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
      CsvWriter        csv({"time_s", "height_m", "tau", "transmission"});
      const DustLayer &L = s.layer;
      log << "Layer optical depth (PHYSICS.md section 6): M_ej = " << L.total_mass << " kg, "
          << (L.use_size_law ? L.size_law.describe() :
                               "f(m) ~ m^" + fmt("%g", L.exponent) + ", radii " +
                                 fmt("%g", L.radius_min) + "-" + fmt("%g", L.radius_max) + " m")
          << ", rho = " << L.grain_density << " kg/m^3, k_e = " << L.extinction
          << ": cross-section " << L.cross_section() << " m^2, tau(h -> 0) = "
          << L.extinction * L.cross_section() / (2 * constants::pi * L.body_radius * L.body_radius)
          << "\n";
      if (s.heights_file.empty())
        return;
      const CsvTable h(s.heights_file);
      const auto    &t  = h.column("time_s");
      const auto    &hh = h.column(s.height_column);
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
      log << "  " << n << " rows from " << s.heights_file << " (layer height = " << s.height_column
          << ")\n";
    }

    /// The flying grains of the early snapshot @p snap: positions and
    /// (extinction) cross-sections.
    Grains
    flying_grains(const Settings &s, const DustStates &st, const Snapshot &snap)
    {
      Grains g;
      for (std::size_t i = 0; i < snap.r.size(); ++i)
        if (snap.status[i] == 1)
          {
            g.r.push_back(snap.r[i]);
            g.sigma.push_back(s.mass_factor * st.cross_section(i));
            g.sigma_ext.push_back(s.k_e * s.mass_factor * st.cross_section(i));
          }
      return g;
    }

    /// spacecraft_<t>s.fits and spacecraft_<t>s_tau.fits of the view @p v.
    void
    write_spacecraft_images(const Settings &s, const View &v, double t, RunContext &ctx)
    {
      for (const FitsImage *img : {&v.image, &v.tau})
        {
          FitsImage  out    = *img;
          const bool is_tau = img == &v.tau;
          out.key("OBJECT", "Dimorphos", "seen through its ejecta");
          out.key("TELESCOP", "cocoa synthetic", "LICIACube-like flyby");
          out.key("BUNIT", is_tau ? "tau" : "I/F",
                  is_tau ? "optical depth in front of the surface" :
                           "radiance factor pi I / F_sun");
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
          const std::string name =
            "spacecraft_" + fmt("%g", t) + "s" + (is_tau ? "_tau" : "") + ".fits";
          out.write(ctx.output.file(name));
        }
    }

    void
    spacecraft_views(const Settings &s, const DustStates &st, const System &sys, RunContext &ctx,
                     std::ostream &log)
    {
      if (s.sc_times.empty())
        return;
      const Vec3  n   = Vec3(sys.impact_direction());
      const Vec3  sun = st.sun_direction_body;
      const Flyby fb =
        Flyby::along_impact(n, sun, s.ca_distance, s.ca_time, s.sc_speed, s.sc_azimuth);
      const double GMs = constants::G * (sys.didymos_mass + sys.dimorphos_mass);
      const double a   = sys.mutual_semi_major_axis;
      const double nm  = std::sqrt(GMs / (a * a * a));
      CsvWriter csv({"time_s", "distance_m", "phase_deg", "mean_tau_disk", "mean_transmission_disk",
                     "mean_tau_impacted", "mean_transmission_impacted", "max_tau", "disk_pixels",
                     "impacted_pixels", "pixel_scale_m", "sampling_error_tau_disk",
                     "sampling_error_tau_impacted"});
      for (double t : s.sc_times)
        {
          const Grains      g      = flying_grains(s, st, *st.find(st.early, t));
          std::vector<Body> bodies = {{Vec3{}, sys.dimorphos_radius, sys.geometric_albedo},
                                      {a * Vec3{-std::sin(nm * t), std::cos(nm * t), 0},
                                       sys.didymos_radius, sys.geometric_albedo}};
          Camera            cam;
          cam.position      = fb.position(t);
          cam.field_of_view = s.fov_deg * constants::deg;
          cam.pixels        = s.sc_pixels;
          const View v      = render_view(cam, sun, bodies, n, g, *s.dust_phase, s.dust_albedo);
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
          write_spacecraft_images(s, v, t, ctx);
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

    /// Magnitude of the flux @p F in the output band (NaN for no flux).
    double
    magnitude(const Settings &s, double F)
    {
      return F > 0 ? s.msun_out - 2.5 * std::log10(F) : NAN;
    }

    /// A late snapshot seen from Earth @p t after the impact (the
    /// snapshot's time, or the time asked for that found it): the geometry,
    /// the bare nucleus (magnitude in the output band and flux) and the
    /// macro-particles on the sky (@p index: their particle numbers, if not
    /// null).
    struct EarthSky
    {
      EarthView                ev;
      double                   m_nuc = 0, F_nuc = 0;
      std::vector<SkyParticle> p;
    };
    EarthSky
    earth_sky(const Settings &s, const DustStates &st, const System &sys, const Snapshot &snap,
              double t, bool angles, std::vector<std::size_t> *index = nullptr)
    {
      EarthSky     e;
      const double colour = s.msun_out - s.msun_H; // band of H -> output band
      e.ev                = earth_view(sys.impact_epoch, t, snap.barycentre, snap.barycentre_v);
      e.m_nuc             = nucleus_magnitude(sys.absolute_magnitude, e.ev.g.r_au, e.ev.g.delta_au,
                                              e.ev.g.phase_deg, *s.nucleus_phase) +
                colour;
      e.F_nuc        = std::pow(10.0, -0.4 * (e.m_nuc - s.msun_out));
      double sig_all = 0;
      e.p            = project(st, snap, e.ev, s, angles, sig_all, index);
      return e;
    }

    /// The light curves' tables, filled epoch by epoch.
    struct LightcurveTables
    {
      CsvWriter main{{"epoch_utc", "days_after_impact", "mag_total", "mag_nucleus", "delta_mag",
                      "mag_dust", "mag_dust_thin", "tau_nucleus", "r_au", "delta_au", "phase_deg",
                      "aperture_km", "particles_in_aperture", "cross_section_m2"}};
      /// lightcurve_apertures.csv's rows, aperture by aperture.
      std::vector<std::vector<std::vector<std::string>>> per_aperture;
      /// particle_flux.h5: each macro-particle's thin flux [aperture][epoch][particle].
      std::vector<double> fluxes, nucleus_flux, days;
    };

    /// lightcurve.csv's row of one epoch (the main aperture) and its log line.
    void
    main_aperture_row(const Settings &s, const Snapshot &snap, const EarthSky &e,
                      LightcurveTables &t, std::ostream &log)
    {
      const EarthView   &ev = e.ev;
      const ApertureView main =
        aperture_view(e.p, s.aperture_arcsec * arcsec * ev.g.delta_m, s, e.F_nuc);
      const ApertureFlux &af      = main.flux;
      const double        m_total = s.msun_out - 2.5 * std::log10(main.F_total);
      t.main.row_text({ev.observed.iso(), format_number(snap.time / constants::day),
                       format_number(m_total), format_number(e.m_nuc),
                       format_number(m_total - e.m_nuc), format_number(magnitude(s, af.thick)),
                       format_number(magnitude(s, af.thin)), format_number(af.tau_centre),
                       format_number(ev.g.r_au), format_number(ev.g.delta_au),
                       format_number(ev.g.phase_deg), format_number(main.radius_m / 1e3),
                       format_number(main.n_in), format_number(main.sigma_in)});
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "  +%8.4f d  %s  r %.4f au  Delta %.4f au  phase %5.1f  nucleus %.3f  "
                    "total %.3f  (%+.3f mag, tau_nucleus %.3g)\n",
                    snap.time / constants::day, ev.observed.iso().c_str(), ev.g.r_au, ev.g.delta_au,
                    ev.g.phase_deg, e.m_nuc, m_total, m_total - e.m_nuc, af.tau_centre);
      log << buf;
    }

    /// lightcurve_apertures.csv's rows of epoch @p k (and the particles'
    /// fluxes); @p index: the particle number of each of e.p.
    void
    aperture_rows(const Settings &s, const DustStates &st, std::size_t k, const EarthSky &e,
                  const std::vector<std::size_t> &index, LightcurveTables &t)
    {
      // The same sky with one population only (0 lofted dust, 1 crater ejecta).
      std::vector<SkyParticle> only[2];
      for (std::size_t i = 0; i < e.p.size(); ++i)
        only[st.population[index[i]] == 1 ? 1 : 0].push_back(e.p[i]);
      const Snapshot &snap = st.late[k];
      for (std::size_t a = 0; a < s.apertures_arcsec.size(); ++a)
        {
          const double       R = s.apertures_arcsec[a] * arcsec * e.ev.g.delta_m;
          const ApertureView v = aperture_view(e.p, R, s, e.F_nuc);
          if (s.particle_fluxes)
            {
              auto *row = &t.fluxes[(a * st.late.size() + k) * st.mass.size()];
              for (std::size_t i = 0; i < e.p.size(); ++i)
                if (e.p[i].x * e.p[i].x + e.p[i].y * e.p[i].y <= R * R)
                  row[index[i]] = e.p[i].flux;
            }
          double dm_only[2];
          for (int j = 0; j < 2; ++j)
            dm_only[j] = only[j].empty() ?
                           0.0 :
                           magnitude(s, aperture_view(only[j], R, s, e.F_nuc).F_total) - e.m_nuc;
          const double m = magnitude(s, v.F_total);
          t.per_aperture[a].push_back(
            {format_number(s.apertures_arcsec[a]), e.ev.observed.iso(),
             format_number(snap.time / constants::day), format_number(m), format_number(e.m_nuc),
             format_number(m - e.m_nuc), format_number(magnitude(s, v.flux.thick)),
             format_number(magnitude(s, v.flux.thin)), format_number(v.flux.tau_centre),
             format_number(v.radius_m / 1e3), format_number(v.n_in), format_number(v.sigma_in),
             format_number(dm_only[0]), format_number(dm_only[1])});
        }
    }

    void
    write_particle_fluxes(const Settings &s, const DustStates &st, const LightcurveTables &t,
                          const std::string &path)
    {
      AtomicFile f(path);
      {
        H5Writer h5(f.temp());
        h5.write("flux", t.fluxes, {s.apertures_arcsec.size(), st.late.size(), st.mass.size()},
                 "flux relative to the Sun's at 1 au");
        h5.write("nucleus_flux", t.nucleus_flux, "flux relative to the Sun's at 1 au");
        h5.write("days_after_impact", t.days, "d");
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

    /// lightcurve.csv, lightcurve_apertures.csv and (Particle fluxes)
    /// particle_flux.h5 at every late snapshot.
    void
    lightcurves(const Settings &s, const DustStates &st, const System &sys, RunContext &ctx,
                std::ostream &log)
    {
      LightcurveTables t;
      t.per_aperture.resize(s.apertures_arcsec.size());
      if (s.particle_fluxes)
        t.fluxes.assign(s.apertures_arcsec.size() * st.late.size() * st.mass.size(), 0.0);
      for (std::size_t k = 0; k < st.late.size(); ++k)
        {
          std::vector<std::size_t> index;
          const Snapshot          &snap = st.late[k];
          const EarthSky           e    = earth_sky(s, st, sys, snap, snap.time, false, &index);
          main_aperture_row(s, snap, e, t, log);
          t.nucleus_flux.push_back(e.F_nuc);
          t.days.push_back(snap.time / constants::day);
          aperture_rows(s, st, k, e, index, t);
        }
      t.main.write(ctx.output.file("lightcurve.csv"));
      CsvWriter multi({"aperture_arcsec", "epoch_utc", "days_after_impact", "mag_total",
                       "mag_nucleus", "delta_mag", "mag_dust", "mag_dust_thin", "tau_nucleus",
                       "aperture_km", "particles_in_aperture", "cross_section_m2",
                       "delta_mag_lofted_only", "delta_mag_crater_only"});
      for (const auto &rows : t.per_aperture)
        for (const auto &r : rows)
          multi.row_text(r);
      multi.write(ctx.output.file("lightcurve_apertures.csv"));
      if (s.particle_fluxes)
        write_particle_fluxes(s, st, t, ctx.output.file("particle_flux.h5"));
    }

    /// The FITS header of a sky image at @p t after the impact.
    void
    sky_image_keys(FitsImage &img, const Settings &s, const EarthSky &e, double t)
    {
      const EarthView &ev    = e.ev;
      const double     scale = s.sky.pixel_scale / 3600;     // deg
      const double     c     = double(s.sky.pixels / 2) + 1; // 1-based pixel of the nucleus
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
      img.key("MAG_NUC", e.m_nuc, "bare-system magnitude in FILTER");
      img.comment("Dust: geometric cross-section x albedo x phase function, per-pixel "
                  "slab factor (1-exp(-tau))/tau; nucleus dimmed by exp(-tau_front).");
    }

    /// sky_<t>s.fits at every Sky image/Times.
    void
    sky_images(const Settings &s, const DustStates &st, const System &sys, RunContext &ctx,
               std::ostream &log)
    {
      for (double t : s.sky_times)
        {
          const EarthSky e   = earth_sky(s, st, sys, *st.find(st.late, t), t, true);
          FitsImage      img = render_sky(e.p, e.F_nuc, e.ev.g.delta_m, s.sky);
          const double   k   = std::pow(10.0, 0.4 * (s.zero_point - s.msun_out));
          for (auto &x : img.data)
            x = float(x * k);
          sky_image_keys(img, s, e, t);
          img.write(ctx.output.file("sky_" + fmt("%g", t) + "s.fits"));
          log << "  sky image at +" << t / constants::day << " d: " << s.sky.pixels
              << "^2 pixels of " << s.sky.pixel_scale << "\" ("
              << s.sky.pixel_scale * arcsec * e.ev.g.delta_m / 1e3 << " km), PA of the Sun "
              << e.ev.g.pa_sun_deg << " deg\n";
        }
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
      lightcurves(s, st, sys, ctx, log);
      sky_images(s, st, sys, ctx, log);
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
                     "dec_deg", "pa_sun_deg", "pa_antisun_deg", "pa_minus_v_deg", "light_time_s",
                     "mag_nucleus"});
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
          csv.row_text(
            {e.iso(), format_number(tt.tt_minus_utc), format_number(g.r_au),
             format_number(g.delta_au), format_number(g.phase_deg), format_number(g.ra_deg),
             format_number(g.dec_deg), format_number(g.pa_sun_deg), format_number(g.pa_antisun_deg),
             format_number(g.pa_minus_v_deg), format_number(g.light_time_s), format_number(m)});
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
      const Settings s = read_settings(ctx.parameters, ctx.system);
      if (!ctx.verbose)
        return; // serial stage: rank 0 does the work
      std::ostream    &log = std::cout;
      Progress         clock("photometry", 0, false);
      const DustStates st = DustStates::read(s.states_file);
      log << "Dust: " << st.mass.size() << " macro-particles from " << s.states_file << " (mass x "
          << s.mass_factor << ")"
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
    declare_settings(prm);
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
    check_by(s, [](const Parameters &p, const System &sys, bool inputs) {
      read_settings(p, sys, inputs);
    });
    s.run = run;
    return s;
  }
} // namespace cocoa::photometry
