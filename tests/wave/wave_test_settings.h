// Settings for verification runs of the wave solver, in nondimensional units.
#pragma once

#include "wave/settings.h"

#include <cmath>

inline cocoa::wave::WaveSettings
verification_settings()
{
  cocoa::wave::WaveSettings s;
  s.mesh.type                  = "built-in ball";
  s.mesh.radius                = 1.0;
  s.body_radius                = 1.0;
  s.material.density           = 1.0;
  s.material.p_speed           = std::sqrt(3.0);
  s.material.s_speed           = 1.0;
  s.output.snapshot_interval   = 0;
  s.receivers.section_times    = {};
  s.progress_interval          = 1e9;
  return s;
}

/// The small mesh of tests/wave/prm/small.prm (gmsh ball of 84 m, 30 m
/// elements of degree 2, one refinement level within 25 m of the impact
/// point at latitude -20 deg), the nominal material's speeds, elastic, with
/// the synthetic projectile's patch: the setting of the source tests.
inline cocoa::wave::WaveSettings
small_ball_settings()
{
  cocoa::wave::WaveSettings s     = verification_settings();
  s.mesh.type                     = "gmsh ball";
  s.mesh.radius = s.body_radius   = 84;
  s.mesh.element_size             = 30;
  s.mesh.impact_refinements       = 1;
  s.mesh.impact_refinement_radius = 25;
  s.material.density              = 1945.45;
  s.material.p_speed              = 100;
  s.material.s_speed              = 60;
  s.degree                        = 2;
  s.impact_direction = {{std::cos(-20 * M_PI / 180), 0, std::sin(-20 * M_PI / 180)}};
  s.source.patch_radius      = 1.4045;
  s.source.projectile_mass   = 118461.5;
  s.source.projectile_speed  = 23.571;
  s.source.projectile_radius = 1.4045;
  return s;
}
