// Launches recorded without flying (issue 19): a grain, or a cluster of
// grains connected by contacts, that has left the bed is recorded and taken
// out of the contact computation, and a box ends once its floor has stopped
// and the bed has come nearly to rest.
//
// A contact-connected component C of the grains that are neither glued nor
// removed has left the bed when
//   - it touches neither the floor, a wall, nor a glued grain (it is out of
//     contact with the rest);
//   - it rises faster than anything below can follow: its centre-of-mass
//     vertical velocity v_C exceeds that of every grain of the other
//     components whose bottom lies below C's top, and the fastest upward
//     speed the floor still reaches (FloorMotion::fastest_rise_after).
//     Under one uniform gravity the relative motion of free bodies is
//     uniform, so nothing below that is slower catches up vertically
//     (sideways collisions within the same height are not excluded: a
//     stated approximation);
//   - its lowest grain centre lies above the launch cut (LaunchRecorder's:
//     bed surface + launch height above the moving floor).
// Its grains not yet recorded are recorded: a lone grain with its state at
// the loss of its last contact (as LaunchRecorder records it), the grains of
// a cluster with their state now. They then fly ballistically for good
// (GrainState::ballistic with launch_flag::removed), so the outputs keep
// their meaning (final_state.h5 has every grain; quantiles.csv counts them).
// (A criterion predicting the rise under gravity, z_min + v_C^2/(2g) > cut,
// recorded clusters before they stopped colliding: 4 % off the full
// flight's median launch speed on tests/dem/prm/removal_box.prm; one
// requiring C above every grain below it removed almost nothing.)
//
// The run ends at the first check after the floor's motion ended at which
// the kinetic energy of the grains neither glued nor removed, taken in the
// floor's frame (their velocities relative to the floor's vertical velocity
// at that check), is below `End energy fraction` of its peak: the largest
// value of that same floor-frame energy at the checks so far. After a table
// the floor moves on at its last velocity (a pulse cut by the end of the
// wave record, `Truncated pulse end = hold`); a uniformly moving floor is an
// inertial frame, in which the bed comes to rest as on a floor at rest,
// while in the box's frame its energy stays at 1/2 M u^2 and never falls.
// The peak measures how far the shaking stirred the bed against its floor
// (the grains' lag and flight relative to it), not how fast the floor
// carried it: a bed that rides its floor rigidly has a small peak.
#pragma once

#include "dem/floor_motion.h"
#include "dem/launch_recorder.h"
#include "dem/simulation.h"

#include <cstddef>

namespace cocoa::dem
{
  struct LaunchRemovalSettings
  {
    bool   enabled         = false;
    double check_interval  = 1e-3; ///< simulated time between checks [s]
    double energy_fraction = 1e-3; ///< end when bed KE < this x its peak [-]
  };

  class LaunchRemoval
  {
  public:
    /// @p gravity: magnitude of the (vertical) gravity [m/s^2].
    LaunchRemoval(const LaunchRemovalSettings &settings, double gravity)
      : settings(settings)
      , g(gravity)
    {}

    /// Record and remove the components that have left the bed (see
    /// above); returns the number of grains removed. Serial and in an
    /// order independent of the grains' order, so the result does not
    /// depend on the number of threads.
    std::size_t
    apply(Simulation &sim, LaunchRecorder &recorder, const FloorMotion &floor);

    /// Kinetic energy (translation and rotation) of the grains neither
    /// glued nor removed in the frame of a floor moving vertically at
    /// @p floor_velocity [m/s]: their velocities less floor_velocity e_z [J].
    static double
    bed_energy(const Particles &p, double floor_velocity);

    /// Update the peak with the bed's floor-frame energy now (at the floor's
    /// velocity now); true if the floor's table or pulse is over and that
    /// energy is at most the fraction of the peak.
    bool
    finished(const Simulation &sim, const FloorMotion &floor);

    LaunchRemovalSettings settings;
    double                g;
    double                peak_energy = 0; ///< largest floor-frame energy [J] (checkpointed)
    double                last_energy = 0; ///< floor-frame energy at the last check [J]
    std::size_t           removed     = 0; ///< grains removed so far
  };
} // namespace cocoa::dem
