// The explicit spectral-element wave solver: setup, time loop, outputs.
#pragma once

#include "wave/elastic_operator.h"
#include "wave/settings.h"

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

namespace cocoa
{
  class OutputDirectory;
}

namespace cocoa::wave
{
  using VectorFunction =
    std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)>;

  /// What an observer sees after each step n (state at t_{n+1} / t_{n+1/2}).
  ///
  /// The energy budget: the scheme satisfies exactly (to round-off), for a
  /// run from rest or an elastic run,
  ///   source_work + initial = kinetic_half + stored + attenuation + plastic
  ///                           - prestress_work
  /// where stored = psi(eps_e^n, zeta^n) + 1/2 dt v_{n+1/2} . K(u_n)
  /// (= 1/2 u_n K u_{n+1} for the elastic operator); balance is the
  /// difference (ElasticOperator's EnergyTally has the definitions).
  struct StepInfo
  {
    unsigned long step;       ///< n + 1 steps done
    double        time;       ///< t_{n+1} [s]
    double        kinetic;    ///< 1/2 v_n M v_n at t_n [J]
    double        strain;     ///< stored energy psi_n at t_n (1/2 u_n K u_n if elastic) [J]
    double        discrete;   ///< kinetic_half + stored [J]
    double        kinetic_half = 0; ///< 1/2 v_{n+1/2} M v_{n+1/2} [J]
    double        stored = 0;       ///< discrete stored energy at t_{n+1/2} [J]
    double        source_work = 0;  ///< work of the source and body forces so far [J]
    double        attenuation = 0;  ///< dissipated by the memory variables so far [J]
    double        plastic = 0;      ///< dissipated by plastic flow so far [J]
    double        prestress_work = 0; ///< prestress : plastic strain so far [J]
    double        balance = 0;        ///< source_work + initial - the sum above [J]
    double        yielded_fraction = 0; ///< of the quadrature points, in this step
    Vec3          momentum;   ///< sum M v_{n+1/2} [kg m/s]
    Vec3          impulse;    ///< applied so far [kg m/s]
  };

  /// Results of a run, also written to wave_summary.json.
  struct RunSummary
  {
    unsigned long steps      = 0;
    double        time_step  = 0;
    double        wall_time  = 0;  ///< of the time loop [s]
    double        dof_updates_per_second = 0;
    /// Rank 0's wall time in each part of the loop [s]: "kernel" (the
    /// operator's step), "source", "energy sums" (within the step; explicit scheme),
    /// "step" (the stepper's whole step), then the observers
    /// ("receivers", "snapshots", "energy budget"), "progress",
    /// "signal poll", "checkpoint".
    std::vector<std::pair<std::string, double>> loop_times;
    /// The same parts' largest time over the ranks [s] (a rank that waits
    /// for another at a collective counts that wait where it waits).
    std::vector<double> loop_times_max;
    /// The operator's steps alone, the largest over the ranks [s] (0: not
    /// timed): a rank's wait for a slower one's kernel is the kernel's cost.
    double        kernel_time = 0;
    Vec3          impulse    = {{0, 0, 0}};
    Vec3          momentum   = {{0, 0, 0}};
    double        final_discrete_energy = 0;
    StepInfo      last;            ///< the energy budget at the end
    double        max_balance_error = 0; ///< max |balance| over the run [J]
    double        max_yielded_fraction = 0;
    double        max_source_work = 0;   ///< [J]
    /// Projectile contact: velocity towards the body at the end [m/s] and
    /// kinetic plus contact energy [J] (NaN for a prescribed traction).
    double projectile_velocity = NAN, projectile_energy = NAN;
  };

  class WaveSolver
  {
  public:
    WaveSolver(const WaveSettings &settings,
               MPI_Comm            comm,
               const std::string & work_directory,
               bool                verbose);
    ~WaveSolver();

    /// Mesh, dofs, operator, mass, source, stability limit. Throws
    /// InputError for a bad mesh or a time step above the limit.
    void
    setup();

    /// 2 / sqrt(lambda_max(M^-1 K)) [s].
    double
    stability_limit() const;
    /// The step the run uses [s].
    double
    time_step() const;

    /// Verification hooks (before run()).
    /// Homogeneous Dirichlet conditions on the whole boundary.
    void
    set_dirichlet_boundary(bool on);
    /// Initial displacement, and velocity at t = 0 (or, if
    /// @p velocity_at_minus_half_step, at t = -dt/2).
    void
    set_initial_state(const VectorFunction &u0,
                      const VectorFunction &v0,
                      bool                  velocity_at_minus_half_step);
    /// A body force f(x) g(t), assembled with the Gauss-Lobatto quadrature.
    void
    add_body_force(const VectorFunction &f, const std::function<double(double)> &g);
    /// Switch the impact source off.
    void
    disable_source();
    /// Add constraints before they are closed (e.g. fixed faces, or
    /// components held at zero for a uniaxial-strain test).
    void
    set_constraints_hook(
      const std::function<void(const dealii::DoFHandler<3> &, const dealii::Mapping<3> &,
                               dealii::AffineConstraints<double> &)> &hook);
    /// Replace the prestress of the settings by @p sigma0 (Pa, tension
    /// positive), e.g. a column under uniform gravity.
    void
    set_prestress(const std::function<dealii::SymmetricTensor<2, 3>(const dealii::Point<3> &)>
                    &sigma0);
    /// Called after every @p every steps.
    void
    set_observer(const std::function<void(const StepInfo &)> &observer,
                 unsigned every = 1);

    /// Run the time loop. If @p output is given, write the stage's result
    /// files into it (on rank 0) and progress lines.
    RunSummary
    run(OutputDirectory *output);

    /// Current displacement u, velocity v (at the last half step) and lumped
    /// mass (for observers).
    const VectorType &
    displacement() const;
    const VectorType &
    velocity() const;
    const dealii::DoFHandler<3> &
    dof_handler() const;
    const dealii::Mapping<3> &
    mapping() const;
    const VectorType &
    lumped_mass() const;
    /// Interpolate a function into a vector of the solver's layout.
    void
    interpolate(const VectorFunction &f, VectorType &v) const;
    /// L2 norm of u - exact over the body, with a Gauss rule of degree + 2.
    double
    l2_error(const VectorFunction &exact) const;

    dealii::types::global_dof_index
    n_dofs() const;
    unsigned long
    n_cells() const;
    const ElasticOperator &
    elastic_operator() const;

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace cocoa::wave
