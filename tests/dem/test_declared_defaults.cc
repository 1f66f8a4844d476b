// Issue 15, item 3: every field of the DEM's configuration structs that one
// entry sets has, as its default, the entry's declared default. A .prm that
// sets nothing is read (read_box, read_aggregate) and compared field by field
// with a default-constructed struct, so a struct default that disagrees with
// the declaration (box_config.h had deposition gravity 10 / drag 20 / maximum
// time 1 against the declared 100 / 50 / 2) fails here.
//
// Not compared, because no single entry sets them: the resolved thread count
// ('Threads' = 0 means all cores), the time step and its limits, the
// collision speed (derived from the floor and 'Maximum impact speed'), the
// packing hash, the aggregate's mean grain diameter and impact direction, and
// its wall law (set equal to the grain law) and its projectile (a copy of
// System's, derived from the System entries). The engine's own structs
// (Domain, SimulationSettings, inside BoxConfig::sim) keep the defaults the
// unit tests build small systems with: a box of size 0 with walls, no
// ballistic cut-off; read_box sets the box's footprint, boundaries, lid and
// ballistic height from their entries. Their gravity, skin and contact law
// are compared.
#include "common/parameters.h"
#include "common/system.h"
#include "dem/aggregate_config.h"
#include "dem/box_config.h"

#include <gtest/gtest.h>

using namespace cocoa;
using namespace cocoa::dem;

namespace
{
  struct Declared
  {
    ParameterHandler prm;
    ParameterSource  source;
    Declared()
    {
      System::declare(prm);
      declare_box(prm);
      declare_aggregate(prm);
      source.read(prm, "", {});
    }
    Parameters
    parameters() const
    {
      return Parameters(prm, source);
    }
  };
} // namespace

// Field F of the struct read from the declared defaults equals the struct's
// own default.
#define SAME(F) EXPECT_EQ(declared.F, plain.F) << #F " differs from its declared default"

void
expect_same_contact(const ContactSettings &declared, const ContactSettings &plain, bool walls)
{
  SAME(law);
  SAME(young);
  SAME(poisson);
  SAME(damping);
  SAME(normal_stiffness);
  SAME(restitution);
  SAME(stiffness_ratio);
  SAME(friction);
  SAME(tangential_damping);
  SAME(rolling_friction);
  SAME(rotation);
  if (walls)
    {
      SAME(wall_young);
      SAME(wall_poisson);
      SAME(wall_damping);
      SAME(wall_friction);
    }
}

TEST(DeclaredDefaults, Box)
{
  const Declared  d;
  const BoxConfig declared = read_box(d.parameters());
  const BoxConfig plain{};

  SAME(grains.count);
  SAME(grains.r_min);
  SAME(grains.r_max);
  SAME(grains.power_law);
  SAME(grains.power_index);
  SAME(grains.density);

  SAME(sim.gravity.x);
  SAME(sim.gravity.y);
  SAME(sim.gravity.z);
  SAME(sim.skin);
  expect_same_contact(declared.sim.contact, plain.sim.contact, true);

  SAME(floor.table);
  SAME(floor.amplitude);
  SAME(floor.half_duration);
  SAME(floor.delay);
  SAME(floor.return_to_rest);
  SAME(floor.table_file);
  SAME(floor.glued_height);

  SAME(packing.seed);
  SAME(packing.file);
  SAME(packing.only);
  SAME(packing.gravity);
  SAME(packing.stiffness_factor);
  SAME(packing.damping);
  SAME(packing.drag);
  SAME(packing.threshold);
  SAME(packing.relax_drag);
  SAME(packing.relax_threshold);
  SAME(packing.max_time);

  SAME(output.quantile_interval);
  SAME(output.snapshot_interval);
  SAME(output.hist_min);
  SAME(output.hist_max);
  SAME(output.bins);
  SAME(output.launch_height);
  SAME(output.progress_interval);

  SAME(removal.enabled);
  SAME(removal.check_interval);
  SAME(removal.energy_fraction);

  SAME(end_time);
  SAME(checkpoint_interval);
  SAME(resume);
  SAME(checkpoint_at_signal);
  SAME(packing_v_max);
  SAME(safety);
  SAME(steps_per_collision);
}

TEST(DeclaredDefaults, Aggregate)
{
  const Declared        d;
  const Parameters      p        = d.parameters();
  const System          system   = System::from_parameters(p);
  const AggregateConfig declared = read_aggregate(p, system);
  const AggregateConfig plain{};

  SAME(r_min);
  SAME(r_max);
  SAME(power_law);
  SAME(power_index);
  SAME(radius);
  SAME(mass);
  SAME(G);
  expect_same_contact(declared.contact, plain.contact, false);
  SAME(max_overlap);
  SAME(target_p_speed);
  SAME(p_speed_prefactor);
  SAME(skin);
  SAME(safety);
  SAME(steps_per_collision);
  SAME(later_steps_per_collision);

  SAME(theta);
  SAME(leaf_size);
  SAME(gravity_interval);
  SAME(initial_gap);

  SAME(end_time);
  SAME(impact_duration);
  SAME(impact_dt);
  SAME(later_dt);
  SAME(later_v_max);
  SAME(ballistic_distance);

  SAME(receiver_depth);
  SAME(sample_interval);
  SAME(rise_low);
  SAME(rise_high);
  SAME(arrival_fraction);
  SAME(section_times);
  SAME(section_points);
  SAME(section_half_width);
  SAME(snapshot_interval);
  SAME(progress_interval);
  SAME(checkpoint_interval);
  SAME(resume);

  SAME(packing.seed);
  SAME(packing.file);
  SAME(packing.only);
  SAME(packing.expected_fraction);
  SAME(packing.cloud_fraction);
  SAME(packing.gravity_overlap);
  SAME(packing.drag);
  SAME(packing.relaxation_drag);
  SAME(packing.stiffening);
  SAME(packing.threshold);
  SAME(packing.final_threshold);
  SAME(packing.max_time);
  SAME(packing.final_time);
  SAME(packing.gravity_steps);
}
