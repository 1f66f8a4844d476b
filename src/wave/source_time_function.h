// Time functions of the impact load, normalised to unit impulse: the force is
// F(t) = P s(t) with integral of s = 1. Each gives its cumulative integral
// S(t), so the leapfrog scheme applies exactly the impulse
// P (S(t + dt/2) - S(t - dt/2)) in each step and the total is P to round-off.
#pragma once

#include "wave/settings.h"

#include <memory>
#include <string>
#include <vector>

namespace cocoa::wave
{
  class SourceTimeFunction
  {
  public:
    virtual ~SourceTimeFunction() = default;
    /// s(t) [1/s]; zero outside [0, end_time()].
    virtual double
    rate(double t) const = 0;
    /// S(t) = integral of s from 0 to t: 0 for t <= 0, 1 for t >= end_time().
    virtual double
    cumulative(double t) const = 0;
    /// [s]
    virtual double
    end_time() const = 0;
    virtual std::string
    name() const = 0;
  };

  /// s = (pi / 2T) sin(pi t / T) on [0, T].
  class HalfSinePulse : public SourceTimeFunction
  {
  public:
    explicit HalfSinePulse(double duration);
    double rate(double t) const override;
    double cumulative(double t) const override;
    double end_time() const override { return T; }
    std::string name() const override { return "half-sine"; }

  private:
    double T;
  };

  /// A Gaussian of standard deviation D / 6 centred at D / 2, truncated to
  /// [0, D] and renormalised so that S(D) = 1 exactly.
  class GaussianPulse : public SourceTimeFunction
  {
  public:
    explicit GaussianPulse(double duration);
    double rate(double t) const override;
    double cumulative(double t) const override;
    double end_time() const override { return D; }
    std::string name() const override { return "gaussian"; }

  private:
    double D, sigma, norm;
  };

  /// A force history given at nodes t_0 < t_1 < ... < t_N, linear between
  /// them and zero outside [t_0, t_N]; normalised by its trapezoidal
  /// integral (the impulse of the linear interpolant), so that s and S are
  /// exactly the interpolant's and S(t_N) = 1.
  class PiecewiseLinearPulse : public SourceTimeFunction
  {
  public:
    double rate(double t) const override;
    double cumulative(double t) const override;
    double end_time() const override { return t_table.back(); }
    /// The integral of the interpolant of the forces given to set_table
    /// (in their unit times seconds).
    double table_integral() const { return integral; }

  protected:
    PiecewiseLinearPulse() = default;
    /// Nodes @p t (strictly increasing, at least two) and values @p f >= 0.
    void set_table(std::vector<double> t, std::vector<double> f);

  private:
    double              integral = 0;
    std::vector<double> t_table, s_table, S_table;
  };

  /// A measured force history F(t) [N] (e.g. a projectile's contact force
  /// on an aggregate, Wave/Source/Force table), linear between the nodes.
  class TabulatedPulse : public PiecewiseLinearPulse
  {
  public:
    TabulatedPulse(const std::vector<double> &times, const std::vector<double> &forces);
    std::string name() const override { return "table"; }
  };

  /// The contact force of a rigid sphere (mass m, speed v, radius r) pressed
  /// into an elastic half-space of plane-strain modulus E* = E / (1 - nu^2):
  /// F = k delta^(3/2), k = (4/3) E* sqrt(r), m delta'' = -F, integrated to
  /// the end of contact with RK4. Only the shape and duration are used; the
  /// amplitude is normalised to unit impulse (the delivered momentum, which
  /// includes the rebound with restitution epsilon, scales it).
  class HertzPulse : public PiecewiseLinearPulse
  {
  public:
    HertzPulse(double mass, double speed, double radius, double plane_modulus);
    std::string name() const override { return "hertz"; }
    /// Analytic contact duration 2.9432 delta_max / v with
    /// delta_max = (5 m v^2 / (4 k))^(2/5) [s].
    double analytic_duration() const { return tc_analytic; }
    /// Peak force for unit impulse [1/s].
    double peak_rate() const { return peak; }
    double max_indentation() const { return delta_max; }

  private:
    double tc_analytic, delta_max, peak;
  };

  /// Build the time function named in the settings ("hertz", "half-sine",
  /// "gaussian"); the Hertz pulse uses the projectile and the body's moduli.
  /// ("table" is built from its nodes: TabulatedPulse.)
  std::unique_ptr<SourceTimeFunction>
  make_source_time_function(const std::string &name,
                            double             duration,
                            double             projectile_mass,
                            double             projectile_speed,
                            double             projectile_radius,
                            double             plane_modulus);

  /// The time function of @p source: its table (Time function = table) or
  /// the named pulse of its projectile on a body of @p plane_modulus [Pa].
  std::unique_ptr<SourceTimeFunction>
  make_source_time_function(const SourceSettings &source, double plane_modulus);
} // namespace cocoa::wave
