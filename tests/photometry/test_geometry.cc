// Time scales and the Earth from ERFA; the Didymos geometry of 2022.
#include "common/constants.h"
#include "common/system.h"
#include "dispersion/heliocentric_orbit.h"
#include "photometry/fits_image.h"
#include "photometry/observer_geometry.h"

#include <fitsio.h>
#include <gtest/gtest.h>

#include "../common/default_system.h"

#include <cmath>
#include <cstdio>

using namespace cocoa;
using namespace cocoa::photometry;

TEST(Time, TTMinusUTCIn2022)
{
  // 37 leap seconds since 2017 plus TT - TAI = 32.184 s.
  EXPECT_NEAR(terrestrial_time(Epoch::parse("2022-09-26 23:14:00")).tt_minus_utc, 69.184, 1e-6);
  EXPECT_NEAR(terrestrial_time(Epoch::parse("2016-06-01 00:00:00")).tt_minus_utc, 68.184, 1e-6);
}

TEST(Earth, PerihelionAndAphelionOf2022)
{
  // 2022 January 4 06:55 UTC at 0.983336 au, July 4 07:11 UTC at 1.016714 au.
  Vec3 r, v;
  earth_heliocentric(terrestrial_time(Epoch::parse("2022-01-04 06:55")), r, v);
  EXPECT_NEAR(norm(r) / constants::au, 0.983336, 2e-5);
  // In the ecliptic to the Moon's wobble and the ecliptic's motion since J2000.
  EXPECT_NEAR(std::fabs(r.z) / norm(r), 0.0, 1e-4);
  earth_heliocentric(terrestrial_time(Epoch::parse("2022-07-04 07:11")), r, v);
  EXPECT_NEAR(norm(r) / constants::au, 1.016714, 2e-5);
  EXPECT_NEAR(norm(v), 29290, 30); // orbital speed at aphelion [m/s]
}

TEST(Geometry, SimpleConfigurationAndPositionAngles)
{
  // Target 1 au from the Sun on +x, observer 0.1 au further out on +y of
  // it: phase angle 90 deg.
  const Vec3     t{constants::au, 0, 0};
  const Vec3     o{constants::au, 0.1 * constants::au, 0};
  const Geometry g = observe(t, Vec3{}, o);
  EXPECT_NEAR(g.phase_deg, 90, 1e-9);
  EXPECT_NEAR(g.delta_au, 0.1, 1e-12);
  EXPECT_NEAR(g.r_au, 1.0, 1e-12);
  EXPECT_NEAR(std::fmod(g.pa_antisun_deg - g.pa_sun_deg + 360, 360), 180, 1e-9);
  EXPECT_NEAR(dot(g.east, g.north), 0, 1e-15);
  EXPECT_NEAR(dot(g.east, g.line_of_sight), 0, 1e-15);
}

TEST(Geometry, DidymosIn2022WithTheDefaultElements)
{
  // The System defaults reproduce the observed circumstances: at the
  // impact r = 1.046 au, Delta = 0.074-0.076 au, phase 53 deg; closest
  // approach to Earth on 2022-10-04 at 0.0711 au.
  const System s = cocoa::testing::default_system();
  const dispersion::HeliocentricOrbit h(s.heliocentric, s.impact_epoch, constants::GM_sun);
  auto geo = [&](double days) {
    const Epoch e = s.impact_epoch.plus_seconds(days * constants::day);
    Vec3        re, ve;
    earth_heliocentric(terrestrial_time(e), re, ve);
    const auto st = h.state(days * constants::day);
    return observe(st.r, st.v, re);
  };
  const Geometry g0 = geo(0);
  EXPECT_NEAR(g0.r_au, 1.046, 0.003);
  EXPECT_NEAR(g0.delta_au, 0.075, 0.0015);
  EXPECT_NEAR(g0.phase_deg, 53.5, 1.5);
  double best = 1, when = 0;
  for (double d = 0; d < 20; d += 0.01)
    if (geo(d).delta_au < best)
      {
        best = geo(d).delta_au;
        when = d;
      }
  EXPECT_NEAR(best, 0.0711, 0.0005);
  EXPECT_NEAR(when, 7.03, 0.5); // 2022-10-04 00:00 is +7.03 d
}

TEST(Fits, HeaderAndPixelsReadBack)
{
  FitsImage img(4, 3);
  img.at(2, 1) = 7.5f;
  img.key("CRVAL1", 31.25, "[deg]");
  img.key("CTYPE1", "RA---TAN", "");
  img.write("test_image.fits");
  fitsfile *f  = nullptr;
  int       st = 0;
  fits_open_file(&f, "test_image.fits", READONLY, &st);
  ASSERT_EQ(st, 0);
  double v = 0;
  char   s[FLEN_VALUE];
  fits_read_key(f, TDOUBLE, "CRVAL1", &v, nullptr, &st);
  fits_read_key(f, TSTRING, "CTYPE1", s, nullptr, &st);
  float pix[12];
  int   anynul = 0;
  fits_read_img(f, TFLOAT, 1, 12, nullptr, pix, &anynul, &st);
  fits_close_file(f, &st);
  EXPECT_EQ(st, 0);
  EXPECT_EQ(v, 31.25);
  EXPECT_STREQ(s, "RA---TAN");
  EXPECT_EQ(pix[1 * 4 + 2], 7.5f);
  std::remove("test_image.fits");
}
