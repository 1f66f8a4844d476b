// Issue 19, item 2: the van der Waals cohesion of the DEM's contacts
// (dem/cohesion_law.h). The kernel alone (the force is the formula at
// contact and across a gap, zero from the cutoff on, continuous, the
// derivative of its potential, the pull-off force of two equal spheres F_c);
// two grains (an elastic head-on collision through the attraction keeps its
// energy and rebounds at its incident speed; the attraction starts at the
// cutoff gap although the pair entered the neighbour list's skin only then;
// two grains released at rest in contact stick at the overlap where Hertz
// balances F_c); a grain on a floor pulled away leaves when the floor's
// deceleration reaches g + F_c / m and stays below; the entries' defaults and
// checks.
#include "common/van_der_waals.h"
#include "dem/box_config.h"
#include "dem/cohesion_settings.h"
#include "dem_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace cocoa;
using namespace cocoa::dem;

namespace
{
  /// S = 1 (D0 = Omega = 1.5e-10 m), the default Hamaker constant and cutoff.
  CohesionSettings
  clean()
  {
    CohesionSettings c;
    c.enabled     = true;
    c.cleanliness = 1;
    return c;
  }
} // namespace

TEST(CohesionKernel, ForceIsTheFormula)
{
  const CohesionSettings    c = CohesionSettings{true, 4.3e-20, 0.1, 1.5e-10, 1e-7};
  const VanDerWaalsCohesion k = VanDerWaalsCohesion::from_settings(c);
  const double              s = 1e-3, R = s / 2; // two equal spheres of radius s
  // Scheeres et al. 2010 for equal spheres, written out independently
  const double F_c = 4.3e-20 * 0.1 * 0.1 * s / (48 * 1.5e-10 * 1.5e-10);
  EXPECT_NEAR(k.contact_force(R) / F_c, 1, 1e-14);
  EXPECT_NEAR(van_der_waals_cohesion(4.3e-20, 0.1, 1.5e-10, R) / F_c, 1, 1e-14);
  for (double delta : {0.0, 1e-9, 1e-6, 1e-4})
    EXPECT_EQ(k.force(delta, R), k.contact_force(R)) << "overlap " << delta;
  // across a gap: Hamaker's (D0 / (D0 + g))^2, shifted to 0 at the cutoff
  const double d0 = 1.5e-10 / 0.1, gc = 1e-7, qc = d0 / (d0 + gc);
  for (double g : {1e-12, 1e-9, 5e-9, 3e-8, 9.9e-8})
    {
      const double q = d0 / (d0 + g);
      EXPECT_NEAR(k.force(-g, R) / (F_c * (q * q - qc * qc) / (1 - qc * qc)), 1, 1e-13)
        << "gap " << g;
      EXPECT_GT(k.force(-g, R), 0);
    }
  // zero from the cutoff on; continuous at the cutoff and at contact
  for (double g : {1e-7, 1.0000001e-7, 1e-6, 1.0})
    EXPECT_EQ(k.force(-g, R), 0) << "gap " << g;
  EXPECT_LT(k.force(-(gc - 1e-15), R) / F_c, 1e-9);
  EXPECT_NEAR(k.force(-1e-16, R) / F_c, 1, 1e-6);
  // monotonic across the gap
  double last = k.force(0, R);
  for (int i = 1; i <= 1000; ++i)
    {
      const double f = k.force(-gc * i / 1000, R);
      EXPECT_LE(f, last);
      last = f;
    }
}

TEST(CohesionKernel, ForceHasAPotential)
{
  // U is zero beyond the cutoff, U(delta) = -(work of the attraction from
  // the cutoff to delta); integrated here by Simpson's rule on a fine grid
  // (the gap force varies on the scale D0, so the grid is geometric in the
  // gap), and the work around a closed approach-retreat path is zero.
  const VanDerWaalsCohesion k =
    VanDerWaalsCohesion::from_settings(CohesionSettings{true, 4.3e-20, 0.1, 1.5e-10, 1e-7});
  const double R = 2e-3;
  EXPECT_EQ(k.energy(-1e-7, R), 0);
  EXPECT_EQ(k.energy(-1e-3, R), 0);
  auto work = [&](double a, double b) { // integral of the attraction from a to b (overlaps)
    const int n   = 200000;             // even
    double    sum = 0;
    for (int i = 0; i <= n; ++i)
      {
        const double x = a + (b - a) * i / n;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * k.force(x, R);
      }
    return sum * (b - a) / (3 * n);
  };
  // piecewise: [-g_c, -1e-8], [-1e-8, -1e-9], [-1e-9, 0], [0, delta]
  const double edges[] = {-1e-7, -1e-8, -1e-9, -1e-10, 0};
  double       w       = 0;
  for (int j = 0; j + 1 < 5; ++j)
    {
      w += work(edges[j], edges[j + 1]);
      EXPECT_NEAR(k.energy(edges[j + 1], R) / -w, 1, 1e-9) << "overlap " << edges[j + 1];
    }
  for (double delta : {1e-9, 1e-7, 1e-5})
    EXPECT_NEAR(k.energy(delta, R) / -(w + k.contact_force(R) * delta), 1, 1e-12);
  // closed path: out beyond the cutoff and back (the forward and backward
  // Simpson sums of a path-independent force)
  const double there = work(-2e-7, 1e-8), back = work(1e-8, -2e-7);
  EXPECT_NEAR((there + back) / there, 0, 1e-12);
  // -dU/d(separation) = attraction, by central differences in the gap
  for (double g : {2e-9, 1e-8, 5e-8})
    {
      const double h  = 1e-12;
      const double dU = (k.energy(-g + h, R) - k.energy(-g - h, R)) / (2 * h);
      EXPECT_NEAR(-dU / k.force(-g, R), 1, 1e-4) << "gap " << g;
    }
}

TEST(CohesionKernel, PullOffOfTwoEqualSpheresIsFc)
{
  // Hertz repulsion (Y = 1e7 Pa, nu = 0.3) against the attraction: the
  // largest net attraction over every overlap and gap is F_c, at delta -> 0.
  const auto   law = HertzViscoelastic::from_materials(1e7, 0.3, 1e7, 0.3, 0);
  const auto   k   = VanDerWaalsCohesion::from_settings(clean());
  const double s = 1e-3, R = s / 2;
  double       best = -1, at = 1;
  for (int i = -10000; i <= 10000; ++i)
    {
      const double delta = 1e-7 * i / 10000.0;
      const double rep   = delta > 0 ? std::max(0.0, law.normal(delta, 0, R, 0).fn) : 0;
      const double net   = k.force(delta, R) - rep;
      if (net > best)
        best = net, at = delta;
    }
  EXPECT_NEAR(best / (4.3e-20 * s / (48 * 1.5e-10 * 1.5e-10)), 1, 1e-12);
  EXPECT_EQ(at, 0);
}

namespace
{
  /// Two equal grains of radius r on the x axis, surfaces @p gap apart,
  /// approaching at relative speed v; Hertz Y = 1e7 Pa, no friction.
  Simulation
  pair_system(double r, double gap, double v, double dt, double damping, const CohesionSettings &c,
              double skin = 1e-4)
  {
    auto s             = test_util::isolated(dt);
    s.skin             = skin;
    s.contact.young    = 1e7;
    s.contact.damping  = damping;
    s.contact.friction = 0;
    s.contact.rotation = false;
    s.contact.cohesion = c;
    Particles p;
    p.add({0.05 - r - 0.5 * gap, 0.05, 0.05}, r, 3000);
    p.add({0.05 + r + 0.5 * gap, 0.05, 0.05}, r, 3000);
    p.v[0] = {0.5 * v, 0, 0};
    p.v[1] = {-0.5 * v, 0, 0};
    return Simulation(p, s, test_util::floor_at_rest());
  }

  double
  gap_of(const Simulation &sim)
  {
    const auto &g = sim.grains();
    return std::abs(g.xr[1].x - g.xr[0].x) - g.xr[0].r - g.xr[1].r;
  }

  /// Relative speed, positive when they separate.
  double
  separation_speed(const Simulation &sim)
  {
    const auto  &g   = sim.grains();
    const double sgn = g.xr[1].x > g.xr[0].x ? 1 : -1;
    return sgn * (g.v[1].x - g.v[0].x);
  }
} // namespace

TEST(CohesionPair, ElasticCollisionThroughTheAttractionKeepsItsEnergy)
{
  // A = 0: the attraction is conservative, so kinetic + elastic + cohesive
  // energy is constant and the pair rebounds at its incident speed. The
  // incident kinetic energy is twice the depth of the cohesive well at the
  // Hertz equilibrium, so the attraction is not negligible; dt resolves D0.
  const double r = 3e-4, R = r / 2, m = 4.0 / 3.0 * M_PI * r * r * r * 3000, m_eff = m / 2;
  const CohesionSettings c   = clean();
  const auto             k   = VanDerWaalsCohesion::from_settings(c);
  const auto             law = HertzViscoelastic::from_materials(1e7, 0.3, 1e7, 0.3, 0);
  const double delta_eq      = std::pow(k.contact_force(R) / (law.k_hertz * std::sqrt(R)), 2.0 / 3);
  const double depth =
    -(k.energy(delta_eq, R) + 0.4 * law.k_hertz * std::sqrt(R) * std::pow(delta_eq, 2.5));
  const double v   = std::sqrt(2 * 2 * depth / m_eff);
  Simulation   sim = pair_system(r, 2e-7, v, 2e-9, 0, c);
  sim.refresh();
  auto energy = [&] {
    return sim.grains().kinetic_energy() + sim.contact_energy();
  };
  const double e0 = energy(), ke0 = sim.grains().kinetic_energy();
  ASSERT_NEAR(e0 / ke0, 1, 1e-15); // starts outside the cutoff
  double worst = 0, lowest_cohesive = 0;
  bool   touched = false;
  for (int step = 0; step < 2000000 && !(touched && gap_of(sim) > 2e-7); ++step)
    {
      sim.advance(1);
      worst           = std::max(worst, std::abs(energy() - e0));
      lowest_cohesive = std::min(lowest_cohesive, k.energy(-gap_of(sim), R));
      touched |= gap_of(sim) < 0;
    }
  ASSERT_TRUE(touched);
  ASSERT_GT(gap_of(sim), 2e-7) << "the pair did not separate again";
  EXPECT_LT(worst / ke0, 1e-5);
  EXPECT_NEAR(separation_speed(sim) / v, 1, 1e-5);
  // the attraction mattered: its potential reached a sizeable share of KE
  EXPECT_LT(lowest_cohesive / ke0, -0.3);
}

TEST(CohesionPair, AttractionStartsAtTheCutoffAfterEnteringTheSkin)
{
  // The pair starts farther apart than the skin (not in the neighbour list)
  // and approaches: the first velocity change must come when the gap falls
  // below the cutoff, which the list's reach guarantees (with the plain
  // skin/2 rule the list would be rebuilt only at a gap of g_c / 2).
  CohesionSettings c = clean();
  c.cutoff_gap       = 2e-7;
  const double skin = 1e-6, v = 1e-2, dt = 1e-7;
  Simulation   sim = pair_system(3e-4, skin + 0.5 * c.cutoff_gap, v, dt, 0, c, skin);
  sim.refresh();
  double first = -1;
  for (int step = 0; step < 20000 && first < 0; ++step)
    {
      sim.advance(1);
      if (separation_speed(sim) != -v)
        first = gap_of(sim);
    }
  ASSERT_GT(first, 0) << "no attraction before contact";
  EXPECT_LT(first, c.cutoff_gap);
  EXPECT_GT(first, c.cutoff_gap - 2 * v * dt);
}

TEST(CohesionPair, GrainsReleasedInContactStick)
{
  // At rest, touching (delta = 0), no gravity, damped Hertz: with cohesion
  // they end at rest at the overlap where Hertz balances F_c,
  // (4/3) E* sqrt(R) delta^1.5 = F_c; without, they stay just touching.
  const double r = 3e-4, R = r / 2;
  for (bool on : {true, false})
    {
      CohesionSettings c = clean();
      c.enabled          = on;
      Simulation sim     = pair_system(r, 0, 0, 2e-7, 1e-4, c);
      sim.advance(50000); // 10 ms: about 30 periods of the bond
      const auto   k   = VanDerWaalsCohesion::from_settings(c);
      const auto   law = HertzViscoelastic::from_materials(1e7, 0.3, 1e7, 0.3, 0);
      const double delta_eq =
        on ? std::pow(k.contact_force(R) / (law.k_hertz * std::sqrt(R)), 2.0 / 3) : 0;
      if (on)
        EXPECT_NEAR(-gap_of(sim) / delta_eq, 1, 1e-6);
      else
        EXPECT_LT(std::abs(gap_of(sim)), 1e-15); // (the start's round-off)
      // at rest: below 1e-6 of the bond's first swing, about 5e-3 m/s
      EXPECT_LT(std::abs(separation_speed(sim)), 5e-9);
    }
}

using test_util::lift_off;

TEST(CohesionFloor, LeavesWhenTheFloorDeceleratesFasterThanGravityPlusCohesion)
{
  // g = 1 m/s^2 and F_c / m = 1 m/s^2 (the Hamaker constant chosen for it):
  // the grain leaves when the floor's deceleration reaches g + F_c / m = 2
  // m/s^2, with the floor's speed; at a peak deceleration of 1.5 g it stays
  // (and, the control, leaves without cohesion).
  const double     r = 3e-4, m = 4.0 / 3.0 * M_PI * r * r * r * 3000, g = 1, A = 1e-3, t0 = 5e-3;
  CohesionSettings c = clean();
  c.hamaker          = m * 1.0 * 24 * c.interatomic_distance * c.interatomic_distance / r;
  ASSERT_NEAR(VanDerWaalsCohesion::from_settings(c).contact_force(r) / m, 1.0, 1e-12);
  const double a_hold = g + 1.0;
  for (double ratio : {2.0, 4.0}) // peak deceleration / (g + F_c / m)
    {
      const double    P = std::sqrt(A * M_PI * M_PI / (2 * ratio * a_hold));
      const double    s = P / M_PI * std::acos(-1 / ratio); // -h'' = g + F_c / m here
      const Sin2Pulse pulse(A, P, t0, false);
      const auto [t, v] = lift_off(A, P, g, t0, c);
      ASSERT_GT(t, 0) << "the grain never left the floor";
      EXPECT_NEAR((t - t0) / P, s / P, 2e-3) << "ratio " << ratio;
      EXPECT_NEAR(v / pulse.velocity(t0 + s), 1.0, 2e-3) << "ratio " << ratio;
    }
  const double P = std::sqrt(A * M_PI * M_PI / (2 * 1.5 * g)); // peak 1.5 g
  EXPECT_LT(lift_off(A, P, g, t0, c).time, 0) << "cohesion did not hold the grain";
  EXPECT_GT(lift_off(A, P, g, t0, CohesionSettings{}).time, 0);
}

namespace
{
  struct Declared
  {
    ParameterHandler prm;
    ParameterSource  source;
    explicit Declared(const std::vector<std::string> &sets)
    {
      declare_box(prm);
      source.read(prm, "", sets);
    }
    Parameters
    parameters() const
    {
      return Parameters(prm, source);
    }
  };
} // namespace

TEST(CohesionSettings, DeclaredDefaultsAreTheStructDefaults)
{
  const Declared         d({});
  const CohesionSettings read = read_cohesion(d.parameters(), "DEM/", 1e-4), plain;
  EXPECT_EQ(read.enabled, plain.enabled);
  EXPECT_EQ(read.hamaker, plain.hamaker);
  EXPECT_EQ(read.cleanliness, plain.cleanliness);
  EXPECT_EQ(read.interatomic_distance, plain.interatomic_distance);
  EXPECT_EQ(read.cutoff_gap, plain.cutoff_gap);
  EXPECT_FALSE(read_box(d.parameters()).sim.contact.cohesion.enabled);
}

TEST(CohesionSettings, CutoffBeyondHalfTheSkinIsRefused)
{
  const Declared d(
    {"DEM/Contact/Cohesion/Model=van der Waals", "DEM/Contact/Cohesion/Cutoff gap=6e-5"});
  try
    {
      (void)read_box(d.parameters());
      FAIL() << "accepted";
    }
  catch (const InputError &e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("DEM/Contact/Cohesion/Cutoff gap"), std::string::npos) << m;
      EXPECT_NE(m.find("DEM/Neighbour search/Skin"), std::string::npos) << m;
    }
  // the same cutoff without cohesion is not checked; half the skin is accepted
  EXPECT_NO_THROW(read_box(Declared({"DEM/Contact/Cohesion/Cutoff gap=6e-5"}).parameters()));
  EXPECT_NO_THROW(read_box(
    Declared({"DEM/Contact/Cohesion/Model=van der Waals", "DEM/Contact/Cohesion/Cutoff gap=5e-5"})
      .parameters()));
}
