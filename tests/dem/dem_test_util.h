// Small helpers for the DEM tests: systems of a few grains.
#pragma once

#include "dem/simulation.h"
#include "dem/sin2_pulse.h"

#include <memory>

namespace cocoa::dem::test_util
{
  /// A box far larger than the grains, walls on every side, no gravity.
  inline SimulationSettings
  isolated(double dt)
  {
    SimulationSettings s;
    s.domain.lx = s.domain.ly = 0.1;
    s.domain.periodic         = false;
    s.gravity                 = {0, 0, 0};
    s.dt                      = dt;
    s.skin                    = 1e-4;
    s.threads                 = 1;
    return s;
  }

  inline std::shared_ptr<const FloorMotion>
  floor_at_rest()
  {
    return std::make_shared<Sin2Pulse>(0.0, 1.0, 0.0, false);
  }

  /// When a grain left the floor (-1: never) and its vertical speed then.
  struct LiftOff
  {
    double time = -1, speed = 0;
  };

  /// A grain of radius 3e-4 m resting on the floor under gravity @p g (and
  /// with cohesion @p c), the floor rising by the pulse h = A sin^2(pi (t -
  /// t0) / (2P)) from t0, whose deceleration peaks at A pi^2 / (2 P^2) at
  /// its end: its first lift-off after touching the floor.
  inline LiftOff
  lift_off(double A, double P, double g, double t0, const CohesionSettings &c = {})
  {
    auto s                 = isolated(2e-7);
    s.gravity              = {0, 0, -g};
    s.contact.wall_damping = 1e-6; // settle quickly on the floor
    s.contact.cohesion     = c;
    const double r         = 3e-4;
    Particles    p;
    p.add({0.05, 0.05, r}, r, 3000);
    auto       floor = std::make_shared<Sin2Pulse>(A, P, t0, false);
    Simulation sim(p, s, floor);
    LiftOff    out;
    bool       touched = false;
    sim.advance(static_cast<unsigned long>((t0 + P) / s.dt), [&](Simulation &sim) {
      const auto &gr = sim.grains();
      if (gr.contacts[0] > 0)
        touched = true;
      if (touched && out.time < 0 && gr.contacts[0] == 0 && sim.time() > t0)
        out = {sim.time(), gr.v[0].z};
    });
    return out;
  }
} // namespace cocoa::dem::test_util
