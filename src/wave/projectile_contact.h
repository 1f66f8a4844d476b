// The synthetic projectile as a rigid sphere in Hertzian contact with the
// loaded surface patch: the force follows from the approach delta of the
// projectile to the patch-averaged surface displacement u_bar (both along
// the impact direction d),
//   F = k delta^(3/2) for delta > 0,  k = (4/3) E* sqrt(r),
// so the momentum and the energy it delivers depend on how the ground
// yields (a patch that gives way takes less force). The projectile is
// advanced by the same leapfrog as the ground: with F_n from u_bar_n,
//   V_{n+1/2} = V_{n-1/2} - dt F_n / m,   X_{n+1} = X_n + dt V_{n+1/2},
// starting in contact (X_0 = 0) with V = v0 towards the body.
#pragma once

namespace cocoa::wave
{
  class ProjectileContact
  {
  public:
    /// @p mass [kg], @p speed [m/s] towards the body, @p radius [m],
    /// @p plane_modulus E* of the surface [Pa].
    ProjectileContact(double mass, double speed, double radius, double plane_modulus);

    /// Contact force on the ground along d [N] for the patch displacement
    /// @p u_bar [m] at the current step.
    double
    force(double u_bar) const;
    /// One leapfrog step under the force @p F of this step.
    void
    advance(double F, double dt);

    /// Velocity at the last half step, positive towards the body [m/s].
    double
    velocity() const
    {
      return V;
    }
    /// Kinetic energy at the last half step plus the contact's elastic
    /// energy (2/5) k delta^(5/2) at @p u_bar [J].
    double
    energy(double u_bar) const;
    double
    mass() const
    {
      return m;
    }
    double
    initial_speed() const
    {
      return v0;
    }
    /// k [N m^-3/2]
    double
    stiffness() const
    {
      return k;
    }

    /// Position X_n along d [m] and velocity V_{n-1/2} [m/s] (for
    /// checkpoints), and back.
    double
    position() const
    {
      return X;
    }
    void
    set_state(double position, double velocity)
    {
      X = position;
      V = velocity;
    }

  private:
    double m, v0, k;
    double X = 0, V;
  };
} // namespace cocoa::wave
