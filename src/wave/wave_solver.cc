#include "wave/wave_solver.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/progress.h"
#include "common/time_loop.h"
#include "wave/attenuation.h"
#include "wave/checkpoint.h"
#include "wave/mesh.h"
#include "wave/newmark_integrator.h"
#include "wave/prestress.h"
#include "wave/projectile_contact.h"
#include "wave/receiver_set.h"
#include "wave/snapshot_writer.h"
#include "wave/source_load.h"
#include "wave/source_time_function.h"
#include "wave/tridiagonal_eigenvalue.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace cocoa::wave
{
  using namespace dealii;

  namespace
  {
    /// A deal.II Function wrapping a VectorFunction.
    class WrappedFunction : public Function<3>
    {
    public:
      explicit WrappedFunction(const VectorFunction &f)
        : Function<3>(3)
        , f(f)
      {}
      double
      value(const Point<3> &p, const unsigned c) const override
      {
        return f(p)[c];
      }
      void
      vector_value(const Point<3> &p, Vector<double> &v) const override
      {
        const auto t = f(p);
        for (unsigned d = 0; d < 3; ++d)
          v(d) = t[d];
      }

    private:
      VectorFunction f;
    };

    /// Round down to 3 significant digits, so that the step does not depend
    /// on round-off in the eigenvalue estimate (and thus on the partition).
    double
    round_down(double x)
    {
      const double p = std::pow(10.0, std::floor(std::log10(x)) - 2);
      return std::floor(x / p) * p;
    }

    /// One material at the reference frequency: density, wave speeds and
    /// the Lame parameters made from them (unrelaxed when attenuating).
    struct Layer
    {
      double rho, vp, vs, lambda, mu;
    };

    /// The core (or the only material), the regolith shell (the core again
    /// unless layered) and the shell's thickness (0 unless layered).
    struct Layers
    {
      Layer  core, shell;
      double thickness = 0;
    };

    /// The plane-strain modulus E / (1 - nu^2) of @p l's wave speeds (at the
    /// reference frequency): the Hertz contact modulus of the surface.
    double
    surface_plane_modulus(const Layer &l)
    {
      const double mu = l.rho * l.vs * l.vs, lambda = l.rho * l.vp * l.vp - 2 * mu;
      const double E  = mu * (3 * lambda + 2 * mu) / (lambda + mu);
      const double nu = lambda / (2 * (lambda + mu));
      return E / (1 - nu * nu);
    }

    /// Prints the wall time of each phase of the setup (when verbose).
    class PhaseLog
    {
    public:
      explicit PhaseLog(bool verbose)
        : verbose(verbose)
      {}
      void
      operator()(const char *what)
      {
        if (verbose)
          std::cout << "wave: " << what << " (" << std::fixed << std::setprecision(1)
                    << phase.wall_time() << " s)" << std::defaultfloat << std::setprecision(6)
                    << std::endl;
        phase.restart();
      }

    private:
      bool  verbose;
      Timer phase;
    };

    /// The wave's state as the time loop's observers read it.
    struct WaveState
    {
      const VectorType *u = nullptr; ///< u_{n+1}
      /// v_{n+1/2} (leapfrog) or v_{n+1} (Newmark)
      const VectorType *v = nullptr;
      const VectorType *a = nullptr; ///< a_{n+1} (Newmark; null for the leapfrog)
      bool              has_info      = false; ///< info holds the budget after the step
      bool              source_active = false; ///< the step had a source or body force
      double            row_time      = 0;     ///< time of its energy.csv row [s]
      StepInfo          info          = {};
    };
  } // namespace

  class WaveSolver::Impl
  {
  public:
    Impl(const WaveSettings &s, MPI_Comm comm, const std::string &dir, bool verbose)
      : s(s)
      , comm(comm)
      , work_dir(dir)
      , verbose(verbose)
      , tria(comm)
      , fe(FE_Q<3>(QGaussLobatto<1>(s.degree + 1)), 3)
      , mapping(s.degree)
      , dof_handler(tria)
    {}

    void setup();
    /// The steps of setup().
    void          distribute_dofs();
    Layers        material_layers();
    void          fit_attenuation(const Layer &core);
    void          set_moduli(Layer &l) const;
    void          set_material_function(const Layers &layers);
    void          make_operator(const Layers &layers);
    void          describe_attenuation(const Layer &core) const;
    void          make_vectors();
    void          find_components_and_spacing();
    unsigned long choose_time_step(); ///< dt; returns the number of steps
    void          make_load();
    void          make_source_history();
    void          describe_setup(unsigned long n_steps) const;
    double lanczos_lambda_max();
    /// The steppers of the two schemes (each advances u and v in place).
    class Leapfrog;
    class Implicit;
    RunSummary run(OutputDirectory *out);
    /// The steps of run().
    struct StepPlan
    {
      std::unique_ptr<Stepper<WaveState>> stepper;
      Schedule energy; ///< the steps with an energy budget
      Schedule rows;   ///< the steps with an energy.csv row (with an output)
    };
    StepPlan plan_steps(unsigned long n_steps, bool with_out);
    /// The snapshot and receiver samples at the first step of the loop.
    void write_first_outputs(unsigned long start, ReceiverSet *receivers,
                             SnapshotWriter *snapshots);
    void sample_at_end(const Leapfrog &leapfrog, ReceiverSet &receivers, unsigned long n_steps);
    void summarise(const TimeLoop<WaveState> &loop, const Leapfrog *leapfrog,
                   unsigned long n_steps, unsigned long start, double wall_time);
    /// The initial state of set_initial_state() (u_0, v_{-1/2}).
    void set_initial_fields();
    /// The receivers and (at a snapshot interval) the snapshot writer of a run.
    void open_outputs(OutputDirectory &out, std::unique_ptr<ReceiverSet> &receivers,
                      std::unique_ptr<SnapshotWriter> &snapshots);
    /// The observers of a run: receivers, snapshots, the energy budget,
    /// checkpoints and the signal stop.
    void observe(TimeLoop<WaveState> &loop, OutputDirectory *out, ReceiverSet *receivers,
                 SnapshotWriter *snapshots, CsvWriter &energy_csv, const Schedule &energy,
                 const Schedule &energy_rows_due);
    void observe_receivers(TimeLoop<WaveState> &loop, ReceiverSet *receivers);
    void observe_checkpoints(TimeLoop<WaveState> &loop, OutputDirectory &out,
                             ReceiverSet *receivers, SnapshotWriter *snapshots);
    /// The stop at a signal (after the checkpoint, if At signal).
    void observe_signals(TimeLoop<WaveState> &loop, OutputDirectory &out);
    /// The energy budget after a step: checks, the caller's observer, energy.csv.
    void record_energy(const WaveState &st, CsvWriter *energy_csv);
    void write_results(OutputDirectory *out, ReceiverSet *receivers, const RunSummary &summary,
                       CsvWriter &energy_csv);
    /// The parts of write_results(): wave_summary.json's entries in order,
    /// attenuation.csv and attenuation_fit.csv, the closing lines.
    void add_run_json(JsonObject &json, const RunSummary &summary) const;
    void add_source_json(JsonObject &json, const RunSummary &summary) const;
    void add_energy_json(JsonObject &json, const RunSummary &summary) const;
    void add_rheology_json(JsonObject &json) const;
    void write_attenuation(OutputDirectory &out, JsonObject &json) const;
    void report_results(const RunSummary &summary) const;
    /// The energy budget after a leapfrog step.
    void energies(double I_n, double dt, double body_work, StepInfo &info);
    std::array<double, 2> patch_dots(const VectorType &a, const VectorType &b) const;
    double initial_energy();
    void   check_plastic_state() const;
    /// The parts of the loop's wall time over the ranks (collective).
    void   share_loop_times(RunSummary &summary) const;
    void   describe_rheology();
    /// The fields a checkpoint holds: u and v, and a for Newmark.
    std::vector<VectorType *> state_fields();
    /// The state after @p steps whole steps, for a checkpoint.
    CheckpointState checkpoint_state(unsigned long steps, const ReceiverSet *receivers,
                                     const SnapshotWriter *snapshots);
    /// The state fields at the dofs of each owned cell, keyed by cell id.
    CellRecords cell_dof_records();
    /// The owned entries of the state fields from such records (any partition's).
    void load_cell_dofs(const CellLookup &cells);
    /// Continue from a checkpoint of this run in @p out, if there is one
    /// (written on any number of ranks): returns the steps done (0: none).
    unsigned long resume(OutputDirectory &out, ReceiverSet *receivers,
                         SnapshotWriter *snapshots, CsvWriter &energy_csv);
    /// The parts of resume(): why the checkpoint's parts do not fit this run
    /// ("" if they do); the fields, inelastic state and receivers from them;
    /// the solver's tallies and energy.csv rows.
    std::string checkpoint_problem(const std::vector<CheckpointState> &parts) const;
    void        load_checkpoint_fields(const std::vector<CheckpointState> &parts, bool same,
                                       ReceiverSet *receivers);
    void        restore_tallies(const CheckpointState &st, CsvWriter &energy_csv);

    WaveSettings              s;
    MPI_Comm                  comm;
    std::string               work_dir;
    bool                      verbose;
    Triangulation             tria;
    FESystem<3>               fe;
    MappingQ<3>               mapping;
    DoFHandler<3>             dof_handler;
    AffineConstraints<double> constraints;
    std::unique_ptr<Shape>             shape;
    std::unique_ptr<ElasticOperator>   op;
    std::unique_ptr<SourceTimeFunction> time_function;
    SpatialLoad                         load;
    bool                                source_on = true, dirichlet = false;
    VectorType                          u, v, ku, mass, inv_mass;
    std::vector<unsigned char>          component; // of each locally owned dof
    std::vector<std::pair<VectorType, std::function<double(double)>>> body_forces;
    VectorFunction                      u0, v0;
    bool                                v0_half = false, have_initial = false;
    std::function<void(const StepInfo &)> observer;
    unsigned                            observe_every = 1;
    double                              lambda_max = 0, limit = 0, dt = 0;
    RelaxationMechanisms                bulk_mechanisms, shear_mechanisms;
    MaterialFunction                    material_fn;
    double                              bulk_q = 0;
    double                              min_spacing = 0, max_p_speed = 0, plane_modulus = 0;
    Vec3                                impulse = {{0, 0, 0}};
    // Rheology and source.
    DruckerPrager                       law;
    Prestress                           prestress;
    std::function<SymmetricTensor<2, 3>(const Point<3> &)> prestress_override;
    std::function<void(const DoFHandler<3> &, const Mapping<3> &, AffineConstraints<double> &)>
                                        constraints_hook;
    std::unique_ptr<ProjectileContact>  projectile;
    double                              source_work = 0; ///< so far [J]
    double                              energy_at_start = 0; ///< E_{-1/2} [J]
    double                              n_qpoints = 1; ///< quadrature points, all ranks
    double prestress_outside = 0; ///< fraction of them where the prestress violates yield
    std::vector<double> energy_rows; ///< of energy.csv so far, row-major (checkpoints)
    // The run's tallies (a checkpoint restores them).
    double     reference_energy = 0; ///< after the last source step (blow-up check) [J]
    double     body_work        = 0; ///< of the body forces so far [J]
    RunSummary summary;
    std::unique_ptr<NewmarkIntegrator> newmark; ///< the implicit scheme's integrator
  };

  void
  WaveSolver::Impl::setup()
  {
    PhaseLog lap(verbose);
    shape = make_mesh(s, tria, work_dir, verbose);
    check_cells(mapping, fe, tria);
    lap("mesh ready");
    distribute_dofs();
    const Layers layers = material_layers();
    set_material_function(layers);
    make_operator(layers);
    lap("matrix-free operator set up");
    describe_rheology();
    describe_attenuation(layers.core);
    make_vectors();
    find_components_and_spacing();
    lambda_max = lanczos_lambda_max();
    limit      = 2.0 / std::sqrt(lambda_max);
    lap("stability limit estimated");
    const unsigned long n = choose_time_step();
    if (source_on)
      {
        make_load();
        lap("source load assembled");
        make_source_history();
      }
    describe_setup(n);
  }

  void
  WaveSolver::Impl::distribute_dofs()
  {
    dof_handler.distribute_dofs(fe);
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    if (dirichlet)
      VectorTools::interpolate_boundary_values(mapping, dof_handler,
                                               s.mesh.surface_boundary_id,
                                               Functions::ZeroFunction<3>(3),
                                               constraints);
    if (constraints_hook)
      constraints_hook(dof_handler, mapping, constraints);
    constraints.close();
  }

  Layers
  WaveSolver::Impl::material_layers()
  {
    // Material at the reference frequency: the core (or the only material)
    // and, for the layered model, the regolith shell.
    const auto &ms   = s.material;
    const double rho_core = ms.bulk_density ? s.body_mass / shape->volume() : ms.density;
    if (verbose && ms.bulk_density)
      std::cout << "wave: density = body mass / volume = " << rho_core << " kg/m^3" << std::endl;
    s.material.density = rho_core;
    Layers layers;
    layers.core  = {rho_core, ms.p_speed, ms.s_speed, 0, 0};
    layers.shell = layers.core;
    if (ms.model == "layered")
      layers.shell = {ms.regolith_density, ms.regolith_p_speed, ms.regolith_s_speed, 0, 0};
    layers.thickness = ms.model == "layered" ? ms.regolith_thickness : 0;
    if (s.attenuation.enabled)
      fit_attenuation(layers.core);
    for (Layer *l : {&layers.core, &layers.shell})
      set_moduli(*l);
    return layers;
  }

  void
  WaveSolver::Impl::fit_attenuation(const Layer &core)
  {
    const auto  &att = s.attenuation;
    const double Qk  = bulk_quality(att.Qp, att.Qs, core.vp, core.vs);
    bulk_mechanisms  = fit_constant_q(Qk, att.mechanisms, att.f_min, att.f_max);
    shear_mechanisms = fit_constant_q(att.Qs, att.mechanisms, att.f_min, att.f_max);
    bulk_q           = Qk;
  }

  void
  WaveSolver::Impl::set_moduli(Layer &l) const
  {
    const auto &att = s.attenuation;
    if (att.enabled)
      {
        const double w_ref = 2 * numbers::PI * att.f_reference;
        l.mu               = unrelaxed_shear_modulus(l.rho, l.vs, shear_mechanisms, w_ref);
        const double kU =
          unrelaxed_bulk_modulus(l.rho, l.vp, l.mu, bulk_mechanisms, shear_mechanisms, w_ref);
        l.lambda = kU - 2.0 / 3.0 * l.mu;
      }
    else
      {
        l.mu     = l.rho * l.vs * l.vs;
        l.lambda = l.rho * l.vp * l.vp - 2 * l.mu;
      }
  }

  void
  WaveSolver::Impl::set_material_function(const Layers &layers)
  {
    const Layer &core = layers.core, &shell = layers.shell;
    max_p_speed = std::max(std::sqrt((core.lambda + 2 * core.mu) / core.rho),
                           std::sqrt((shell.lambda + 2 * shell.mu) / shell.rho));
    plane_modulus          = surface_plane_modulus(shell);
    const double thickness = layers.thickness;
    const Shape *body      = shape.get();
    material_fn = [=](const Point<3> &x) {
      // Depth below the surface, measured along the ray from the centre.
      const Layer &l = (thickness > 0 && body->radial_depth(x) < thickness) ? shell : core;
      return MaterialPoint{l.lambda, l.mu, l.rho};
    };
  }

  void
  WaveSolver::Impl::make_operator(const Layers &layers)
  {
    InelasticModel model;
    if (s.attenuation.enabled)
      {
        model.bulk  = &bulk_mechanisms;
        model.shear = &shear_mechanisms;
      }
    if (s.rheology.plastic)
      {
        const auto &r = s.rheology;
        law = DruckerPrager::from_mohr_coulomb(r.friction_angle_deg, r.cohesion,
                                               r.dilation_angle_deg, r.tensile_strength,
                                               r.viscous_relaxation_time);
        prestress = make_prestress(r.prestress, *shape, layers.core.rho, layers.shell.rho,
                                   layers.thickness, layers.core.lambda, layers.core.mu);
        if (prestress_override)
          prestress = {prestress_override, false, "set by the caller"};
        model.plasticity          = &law;
        model.prestress           = prestress.stress;
        model.isotropic_prestress = prestress.isotropic;
      }
    model.single_precision_state = s.single_precision_state;
    op = make_elastic_operator(s.degree, mapping, dof_handler, constraints, material_fn, model);
    n_qpoints = Utilities::MPI::sum(double(op->n_quadrature_points()), comm);
  }

  void
  WaveSolver::Impl::describe_attenuation(const Layer &core) const
  {
    const auto &att = s.attenuation;
    if (!verbose || !att.enabled)
      return;
    std::cout << "wave: constant Q over " << att.f_min << "-" << att.f_max
              << " Hz: Qs = " << att.Qs << ", Qp = " << att.Qp << " (Q_kappa = " << bulk_q
              << "); " << att.mechanisms << " mechanisms, relaxation times [s] / "
              << "Y_kappa / Y_mu:";
    for (unsigned l = 0; l < att.mechanisms; ++l)
      std::cout << " " << 1 / shear_mechanisms.omega[l] << "/" << bulk_mechanisms.Y[l] << "/"
                << shear_mechanisms.Y[l];
    std::cout << "\nwave: unrelaxed moduli (core) lambda_U = " << core.lambda
              << " Pa, mu_U = " << core.mu << " Pa, so that v_p, v_s hold at "
              << att.f_reference << " Hz" << std::endl;
  }

  void
  WaveSolver::Impl::make_vectors()
  {
    op->initialize_dof_vector(u);
    op->initialize_dof_vector(v);
    op->initialize_dof_vector(ku);
    op->compute_lumped_mass(mass);
    op->initialize_dof_vector(inv_mass);
    for (unsigned i = 0; i < mass.locally_owned_size(); ++i)
      inv_mass.local_element(i) =
        mass.local_element(i) > 0 ? 1.0 / mass.local_element(i) : 0.0;
    for (const auto &line : constraints.get_lines())
      if (mass.get_partitioner()->in_local_range(line.index))
        inv_mass(line.index) = 0;
  }

  void
  WaveSolver::Impl::find_components_and_spacing()
  {
    component.assign(u.locally_owned_size(), 0);
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    const auto                           part = u.get_partitioner();
    min_spacing = std::numeric_limits<double>::max();
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          for (unsigned j = 0; j < dofs.size(); ++j)
            if (part->in_local_range(dofs[j]))
              component[part->global_to_local(dofs[j])] =
                fe.system_to_component_index(j).first;
          min_spacing = std::min(min_spacing, cell->minimum_vertex_distance());
        }
    min_spacing = Utilities::MPI::min(min_spacing, comm);
    // Smallest Gauss-Lobatto node spacing of the reference interval.
    const QGaussLobatto<1> gll(s.degree + 1);
    min_spacing *= gll.point(1)[0] - gll.point(0)[0];
  }

  unsigned long
  WaveSolver::Impl::choose_time_step()
  {
    const double allowed = s.safety_factor * limit;
    if (s.time_step > 0)
      {
        if (s.scheme == "explicit" && s.time_step > allowed)
          {
            std::ostringstream os;
            os << "Entry 'Wave/Time stepping/Time step' = " << s.time_step
               << " s exceeds the stable limit of this mesh and material: "
               << "Safety factor " << s.safety_factor << " x 2/sqrt(lambda_max) = "
               << allowed << " s (lambda_max of M^-1 K = " << lambda_max
               << " s^-2; smallest node spacing " << min_spacing
               << " m, P speed " << max_p_speed
               << " m/s). Set Time step to at most " << allowed << " s, or to 0.";
            throw InputError(os.str());
          }
        dt = s.time_step;
      }
    else
      dt = round_down(allowed);
    const unsigned long n = std::ceil(s.end_time / dt - 1e-9);
    dt                    = s.end_time / n;
    return n;
  }

  void
  WaveSolver::Impl::make_load()
  {
    const Tensor<1, 3> ray({s.impact_direction[0], s.impact_direction[1],
                            s.impact_direction[2]});
    const Point<3>     impact_point = shape->surface_point(ray);
    Vec3               d;
    if (s.source.direction == "radially inward")
      for (unsigned k = 0; k < 3; ++k)
        d[k] = shape->centre()[k] - impact_point[k];
    else
      d = s.source.direction_vector;
    const double nd = std::hypot(d[0], d[1], d[2]);
    for (auto &x : d)
      x /= nd;
    if (s.source.type == "point force")
      load = make_point_load(mapping, dof_handler, constraints, u,
                             Point<3>(s.source.point[0], s.source.point[1], s.source.point[2]),
                             d);
    else
      load = make_patch_load(mapping, dof_handler, constraints, u, impact_point,
                             s.source.patch_radius, d, s.mesh.surface_boundary_id);
  }

  void
  WaveSolver::Impl::make_source_history()
  {
    if (s.source.model == "projectile contact")
      projectile = std::make_unique<ProjectileContact>(s.source.projectile_mass,
                                                       s.source.projectile_speed,
                                                       s.source.projectile_radius,
                                                       plane_modulus);
    else
      time_function = make_source_time_function(s.source, plane_modulus);
  }

  void
  WaveSolver::Impl::describe_setup(unsigned long n) const
  {
    if (!verbose)
      return;
    std::cout << "wave: degree " << s.degree << ", " << dof_handler.n_dofs()
              << " dofs on " << tria.n_global_active_cells() << " cells, "
              << Utilities::MPI::n_mpi_processes(comm) << " ranks, SIMD width "
              << op->simd_width() << "\n"
              << "wave: stability limit 2/sqrt(lambda_max) = " << limit
              << " s (Lanczos); node-spacing estimate h_min/v_p = "
              << min_spacing / max_p_speed << " s; time step " << dt << " s, "
              << n << " steps" << std::endl;
    if (time_function)
      std::cout << "wave: source " << s.source.type << ", " << time_function->name()
                << " pulse of " << time_function->end_time() << " s, momentum "
                << s.source.momentum << " kg m/s" << std::endl;
    if (projectile)
      std::cout << "wave: source: projectile of " << projectile->mass() << " kg at "
                << projectile->initial_speed() << " m/s (momentum "
                << projectile->mass() * projectile->initial_speed()
                << " kg m/s) in Hertzian contact with the patch, k = "
                << projectile->stiffness() << " N/m^1.5" << std::endl;
  }

  double
  WaveSolver::Impl::lanczos_lambda_max()
  {
    // Lanczos on A = M^-1/2 K M^-1/2 (symmetric), started from a vector that
    // depends only on the dof positions, so that the estimate does not
    // depend on the partition beyond round-off.
    VectorType sq, q, q_old, w, tmp;
    op->initialize_dof_vector(sq);
    for (unsigned i = 0; i < sq.locally_owned_size(); ++i)
      sq.local_element(i) = std::sqrt(inv_mass.local_element(i));
    op->initialize_dof_vector(q);
    VectorTools::interpolate(
      mapping, dof_handler,
      WrappedFunction([](const Point<3> &p) {
        Tensor<1, 3> t;
        for (unsigned c = 0; c < 3; ++c)
          {
            const double x = std::sin(12.9898 * p[0] + 78.233 * p[1] + 37.719 * p[2] +
                                      11.3 * c) * 43758.5453;
            t[c] = x - std::floor(x) - 0.5;
          }
        return t;
      }),
      q);
    q.scale(sq);
    q /= q.l2_norm();
    q_old.reinit(q);
    w.reinit(q);
    tmp.reinit(q);
    std::vector<double> alpha, beta;
    double              estimate = 0, previous = 0;
    for (unsigned j = 0; j < 80; ++j)
      {
        tmp = q;
        tmp.scale(sq);
        op->apply(w, tmp);
        w.scale(sq);
        const double a = w * q;
        alpha.push_back(a);
        w.add(-a, q);
        if (j > 0)
          w.add(-beta.back(), q_old);
        const double b = w.l2_norm();
        estimate       = largest_eigenvalue_tridiagonal(alpha, beta);
        if (j > 10 && std::abs(estimate - previous) < 1e-6 * estimate)
          break;
        previous = estimate;
        if (b == 0)
          break;
        beta.push_back(b);
        q_old = q;
        q     = w;
        q /= b;
      }
    return estimate;
  }

  std::array<double, 2>
  WaveSolver::Impl::patch_dots(const VectorType &a, const VectorType &b) const
  {
    // b-weighted patch averages along the load direction (sum b_i = 1).
    double s[2] = {0, 0};
    for (unsigned k = 0; k < load.dofs.size(); ++k)
      {
        s[0] += load.values[k] * a.local_element(load.dofs[k]);
        s[1] += load.values[k] * b.local_element(load.dofs[k]);
      }
    Utilities::MPI::sum(ArrayView<const double>(s, 2), comm, ArrayView<double>(s, 2));
    return {{s[0], s[1]}};
  }

  double
  WaveSolver::Impl::initial_energy()
  {
    // E_{-1/2} = 1/2 v M v + 1/2 K(u_0) . (u_0 - dt v), v = v_{-1/2}: the
    // discrete energy before the first step (exact for the elastic operator;
    // zero for a run from rest, whatever the rheology).
    if (!have_initial)
      return 0;
    op->apply(ku, u);
    double e = 0;
    for (unsigned i = 0; i < u.locally_owned_size(); ++i)
      if (inv_mass.local_element(i) > 0)
        {
          const double vi = v.local_element(i), ui = u.local_element(i);
          e += 0.5 * mass.local_element(i) * vi * vi + 0.5 * ku.local_element(i) * (ui - dt * vi);
        }
    return Utilities::MPI::sum(e, comm);
  }

  void
  WaveSolver::Impl::check_plastic_state() const
  {
    // Collective: the rank of lowest number with a failure reports it.
    const auto &   tl    = op->tally();
    const unsigned ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned first =
      Utilities::MPI::min(tl.failed ? Utilities::MPI::this_mpi_process(comm) : ranks, comm);
    if (first == ranks)
      return;
    double where[5] = {tl.failure_point[0], tl.failure_point[1], tl.failure_point[2],
                       tl.failure_value, double(tl.failure_step)};
    MPI_Bcast(where, 5, MPI_DOUBLE, first, comm);
    std::ostringstream os;
    os << "The plastic state failed at step " << (unsigned long)where[4] << " (t = "
       << where[4] * dt << " s) at x = (" << where[0] << ", " << where[1] << ", " << where[2]
       << ") m: after the return mapping the yield function is " << where[3]
       << " Pa (not finite, or off the yield surface beyond tolerance). Hint: reduce "
          "Wave/Time stepping/Safety factor, check the mesh there, and the plasticity "
          "parameters.";
    throw RunError(os.str());
  }

  void
  WaveSolver::Impl::describe_rheology()
  {
    const auto &r = s.rheology;
    if (!r.plastic)
      return;
    // Collective (verbose may hold on one rank only).
    const double outside =
      Utilities::MPI::sum(double(op->tally().prestress_outside), comm) / n_qpoints;
    prestress_outside = outside;
    if (verbose)
      {
        std::cout << "wave: elastoplastic (Drucker-Prager on Mohr-Coulomb's compressive "
                     "meridian): phi = "
                  << r.friction_angle_deg << " deg, c = " << r.cohesion
                  << " Pa, psi = " << r.dilation_angle_deg << " deg, tension cut-off "
                  << law.tension << " Pa (apex " << law.apex()
                  << " Pa), unconfined strength " << law.unconfined_strength()
                  << " Pa\nwave: prestress: " << prestress.description << "; "
                  << 100 * outside << " % of the quadrature points lie outside the yield "
                  << "surface at rest" << std::endl;
      }
  }

  void
  WaveSolver::Impl::energies(double I_n, double step_dt, double body_work, StepInfo &info)
  {
    // After the step: u = u_{n+1}, v = v_{n+1/2}, ku = K(u_n) (the internal
    // force of the step, elastic or not).
    double ke_half = 0, pe_disc = 0, ke_n = 0, pe_n = 0;
    double p[3] = {0, 0, 0};
    // v_{n-1/2} = v_{n+1/2} - M^-1 (impulse - dt K u_n): the impulse of the
    // source is sparse (applied below), that of body forces dense. (Raw
    // pointers and the sums in locals: a store through p[] could alias the
    // vectors' data and reload it every entry; same sums, same order.)
    const unsigned       n_own = u.locally_owned_size();
    const double        *mi_   = inv_mass.begin(), *m_ = mass.begin(), *v_ = v.begin();
    const double        *k_ = ku.begin(), *u_ = u.begin();
    const unsigned char *c_ = component.data();
    std::vector<std::pair<const double *, double>> forces; // (F, dt g(t_n))
    for (const auto &[F, g] : body_forces)
      forces.emplace_back(F.begin(), step_dt * g(info.time - step_dt));
    for (unsigned i = 0; i < n_own; ++i)
      {
        const double mi = mi_[i];
        if (mi == 0)
          continue; // constrained
        const double m = m_[i], vi = v_[i];
        const double k = k_[i], ui = u_[i];
        double       src = 0;
        for (const auto &[F, gn] : forces)
          src += gn * F[i];
        const double v_old = vi - mi * (src - step_dt * k);
        const double vn    = 0.5 * (vi + v_old);
        ke_half += 0.5 * m * vi * vi;
        ke_n += 0.5 * m * vn * vn;
        pe_disc += 0.5 * k * ui;
        pe_n += 0.5 * k * (ui - step_dt * vi);
        p[c_[i]] += m * vi;
      }
    // Correct the kinetic energy at t_n for the sparse source impulse.
    for (unsigned k = 0; k < load.dofs.size() && I_n != 0; ++k)
      {
        const unsigned i  = load.dofs[k];
        const double   mi = inv_mass.local_element(i);
        if (mi == 0)
          continue;
        const double m = mass.local_element(i), vi = v.local_element(i);
        double       src = 0;
        for (const auto &[F, g] : body_forces)
          src += step_dt * g(info.time - step_dt) * F.local_element(i);
        const double kk     = ku.local_element(i);
        const double v_wrong = 0.5 * (vi + vi - mi * (src - step_dt * kk));
        const double v_right = 0.5 * (vi + vi - mi * (src + I_n * load.values[k] - step_dt * kk));
        ke_n += 0.5 * m * (v_right * v_right - v_wrong * v_wrong);
      }
    const auto &tl    = op->tally();
    const bool  inel  = op->inelastic();
    double      sums[13] = {ke_half,        pe_disc,    ke_n,           pe_n,
                            p[0],           p[1],       p[2],           tl.attenuation,
                            tl.plastic,     tl.prestress_work,          inel ? tl.stored : 0.0,
                            double(tl.yielded), body_work};
    Utilities::MPI::sum(ArrayView<const double>(sums, 13), comm, ArrayView<double>(sums, 13));
    info.kinetic        = sums[2];
    info.kinetic_half   = sums[0];
    // Stored energy: psi_n + 1/2 K(u_n) . (u_{n+1} - u_n); for the elastic
    // operator psi_n = 1/2 u_n K u_n, so that this is 1/2 u_n K u_{n+1}.
    info.strain         = inel ? sums[10] : sums[3];
    info.stored         = inel ? sums[1] - sums[3] + sums[10] : sums[1];
    info.discrete       = info.kinetic_half + info.stored;
    info.attenuation    = sums[7];
    info.plastic        = sums[8];
    info.prestress_work = sums[9];
    info.source_work    = source_work + sums[12];
    info.balance        = info.source_work + energy_at_start -
                   (info.discrete + info.attenuation + info.plastic - info.prestress_work);
    info.yielded_fraction = sums[11] / n_qpoints;
    info.momentum         = {{sums[4], sums[5], sums[6]}};
    info.impulse          = impulse;
  }

  namespace
  {
  std::vector<std::string>
  energy_columns()
  {
    return {"time_s",           "source_work_J",        "kinetic_J",
            "strain_J",         "attenuation_dissipated_J", "plastic_dissipated_J",
            "prestress_work_J", "balance_error_J",      "discrete_energy_J",
            "yielded_fraction", "momentum_x_kg_m_s",    "momentum_y_kg_m_s",
            "momentum_z_kg_m_s", "impulse_x_kg_m_s",    "impulse_y_kg_m_s",
            "impulse_z_kg_m_s"};
  }

  /// One row of energy.csv at t_{n+1/2}, and the run's extremes.
  void
  record(const StepInfo &info, double time, CsvWriter *csv, RunSummary &summary,
         std::vector<double> *rows = nullptr)
  {
    if (csv)
      {
        const std::vector<double> row = {
          time, info.source_work, info.kinetic_half, info.stored, info.attenuation,
          info.plastic, info.prestress_work, info.balance, info.discrete,
          info.yielded_fraction, info.momentum[0], info.momentum[1], info.momentum[2],
          info.impulse[0], info.impulse[1], info.impulse[2]};
        csv->row(row);
        if (rows)
          rows->insert(rows->end(), row.begin(), row.end());
      }
    summary.momentum              = info.momentum;
    summary.final_discrete_energy = info.discrete;
    summary.last                  = info;
    summary.max_balance_error     = std::max(summary.max_balance_error, std::abs(info.balance));
    summary.max_yielded_fraction  = std::max(summary.max_yielded_fraction, info.yielded_fraction);
    summary.max_source_work       = std::max(summary.max_source_work, std::abs(info.source_work));
  }
  } // namespace

  namespace
  {
  /// The dof updates per second of the operator's step alone (0: not timed):
  /// the loop's rate over the kernel's share of its wall time.
  double
  kernel_rate(const RunSummary &summary)
  {
    return summary.kernel_time > 0 ?
             summary.dof_updates_per_second * summary.wall_time / summary.kernel_time :
             0.0;
  }

  JsonObject
  loop_times_json(const RunSummary &summary)
  {
    JsonObject j, max;
    for (unsigned i = 0; i < summary.loop_times.size(); ++i)
      {
        j.add(summary.loop_times[i].first, summary.loop_times[i].second);
        if (i < summary.loop_times_max.size())
          max.add(summary.loop_times[i].first, summary.loop_times_max[i]);
      }
    return JsonObject().add("rank_0", j).add("max_over_ranks", max);
  }

  /// "wave: loop wall time (rank 0): kernel ..., ...; beyond the kernel N %
  /// of it", or nothing if the kernel was not timed.
  std::string
  loop_times_line(const RunSummary &summary)
  {
    if (summary.kernel_time <= 0)
      return "";
    std::ostringstream os;
    os << std::setprecision(3) << "wave: loop wall time [s] (rank 0 / largest over ranks):";
    const char *sep = " ";
    for (unsigned i = 0; i < summary.loop_times.size(); ++i)
      {
        os << sep << summary.loop_times[i].first << " " << summary.loop_times[i].second;
        if (i < summary.loop_times_max.size())
          os << " / " << summary.loop_times_max[i];
        sep = ", ";
      }
    os << "; the loop costs " << summary.wall_time / summary.kernel_time
       << " x the kernel alone (" << 100 * (summary.wall_time / summary.kernel_time - 1)
       << " % beyond it; the kernel alone " << kernel_rate(summary) / 1e6
       << " million dof-updates/s)\n";
    return os.str();
  }
  } // namespace

  void
  WaveSolver::Impl::set_initial_fields()
  {
    if (!have_initial)
      return;
    VectorTools::interpolate(mapping, dof_handler, WrappedFunction(u0), u);
    VectorTools::interpolate(mapping, dof_handler, WrappedFunction(v0), v);
    constraints.set_zero(u);
    constraints.set_zero(v);
    if (v0_half)
      return;
    // v_{-1/2} = v_0 - dt/2 a_0 with a_0 = M^-1 (f_0 - K u_0).
    op->apply(ku, u);
    for (unsigned i = 0; i < v.locally_owned_size(); ++i)
      {
        double f = -ku.local_element(i);
        for (const auto &[F, g] : body_forces)
          f += g(0.0) * F.local_element(i);
        v.local_element(i) -= 0.5 * dt * inv_mass.local_element(i) * f;
      }
  }

  /// The explicit scheme: the leapfrog of ElasticOperator::leapfrog_step with
  /// the source's impulse (projectile contact or prescribed) and the body
  /// forces, and the energy budget at the steps of @p energy.
  class WaveSolver::Impl::Leapfrog : public Stepper<WaveState>
  {
  public:
    Leapfrog(Impl &w, Schedule energy)
      : w(w)
      , energy(std::move(energy))
    {
      st.u = &w.u;
      st.v = &w.v;
    }

    void
    advance(const LoopClock &now, double dt) override
    {
      const unsigned long n           = now.step;
      const double        t           = now.time;
      const bool          energy_step = energy.due(n + 1);
      w.op->request_stored_energy(energy_step);
      // Impulse of this step: the contact force of the projectile at u_n
      // times dt, or P (S(t + dt/2) - S(t - dt/2)); its work is
      // I_n b . (v_{n-1/2} + v_{n+1/2}) / 2.
      double I_n = 0, bv_before = 0;
      if (w.projectile)
        timed(parts, "source", [&] {
          // (b . u_n, b . v_{n-1/2}): kept from the end of the last step, where
          // one reduction gave both, or computed (the first step of a run)
          const auto   ub = have_patch_dots ? patch_dots : w.patch_dots(w.u, w.v);
          const double F  = w.projectile->force(ub[0]);
          w.projectile->advance(F, dt);
          I_n       = dt * F;
          bv_before = ub[1];
        });
      else if ((I_n = prescribed_impulse(t, dt)) != 0)
        bv_before = w.patch_dots(w.v, w.v)[0];
      if (I_n != 0)
        {
          add_impulse(I_n, w.v);
          for (unsigned d = 0; d < 3; ++d)
            w.impulse[d] += I_n * w.load.total[d];
        }
      for (const auto &[F, g] : w.body_forces)
        {
          const double gn = dt * g(t);
          w.body_work += 0.5 * gn * (F * w.v); // with the velocity after the step below
          add_body_force(gn, F, w.v);
          w.body_work -= 0.5 * gn * (F * w.v);
        }
      timed(parts, "kernel", [&] { w.op->leapfrog_step(w.u, w.v, w.ku, w.inv_mass, dt); });
      have_patch_dots = false;
      if (w.projectile)
        timed(parts, "source", [&] {
          patch_dots      = w.patch_dots(w.u, w.v); // (b . u_{n+1}, b . v_{n+1/2})
          have_patch_dots = true;
          if (I_n != 0)
            w.source_work += I_n * 0.5 * (bv_before + patch_dots[1]);
        });
      else if (I_n != 0)
        timed(parts, "source", [&] {
          w.source_work += I_n * 0.5 * (bv_before + w.patch_dots(w.v, w.v)[0]);
        });
      for (const auto &[F, g] : w.body_forces)
        w.body_work += 0.5 * dt * g(t) * (F * w.v);

      st.has_info      = energy_step;
      st.source_active = I_n != 0 || !w.body_forces.empty();
      if (energy_step)
        {
          StepInfo info;
          info.step = n + 1;
          info.time = t + dt;
          timed(parts, "energy sums", [&] { w.energies(I_n, dt, w.body_work, info); });
          st.info     = info;
          st.row_time = t + 0.5 * dt;
        }
    }

    const WaveState &
    state() const override
    {
      return st;
    }

    /// The wall time of the step's parts: "kernel" (the operator's leapfrog
    /// step, as cocoa-bench-wave times it; at the energy budget's steps the
    /// elastoplastic operator also sums its stored energy there), "source"
    /// (the projectile or the load), "energy sums" (the budget's pass over
    /// the vectors).
    const LoopTimes &
    times() const
    {
      return parts;
    }

    /// Into @p v_next the v_{n+1/2} that the step from @p now would give,
    /// changing no state: the receivers' sample at the last step (t_N) needs
    /// the v_{N+1/2} of a step N that the run does not take.
    void
    look_ahead(const LoopClock &now, double dt, VectorType &v_next) const
    {
      const double t   = now.time;
      const double I_n = w.projectile ? dt * w.projectile->force(w.patch_dots(w.u, w.v)[0]) :
                                        prescribed_impulse(t, dt);
      v_next = w.v;
      if (I_n != 0)
        add_impulse(I_n, v_next);
      for (const auto &[F, g] : w.body_forces)
        add_body_force(dt * g(t), F, v_next);
      VectorType k;
      w.op->initialize_dof_vector(k);
      w.op->next_internal_force(k, w.u, dt);
      // (as the fused step updates v)
      double *      vv = v_next.begin();
      const double *mi = w.inv_mass.begin(), *kk = k.begin();
      for (unsigned i = 0; i < v_next.locally_owned_size(); ++i)
        vv[i] -= dt * mi[i] * kk[i];
    }

  private:
    /// The prescribed load's impulse P (S(t + dt/2) - S(t - dt/2)) of the
    /// step from @p t (0 without one).
    double
    prescribed_impulse(double t, double dt) const
    {
      if (!w.time_function || !(t - 0.5 * dt < w.time_function->end_time()))
        return 0;
      return w.s.source.momentum * (w.time_function->cumulative(t + 0.5 * dt) -
                                    w.time_function->cumulative(t - 0.5 * dt));
    }
    /// The source's impulse @p I_n on the velocity @p x.
    void
    add_impulse(double I_n, VectorType &x) const
    {
      const auto &load = w.load;
      for (unsigned k = 0; k < load.dofs.size(); ++k)
        x.local_element(load.dofs[k]) +=
          I_n * load.values[k] * w.inv_mass.local_element(load.dofs[k]);
    }
    /// The body force @p F times @p gn (dt g(t_n)) on the velocity @p x.
    void
    add_body_force(double gn, const VectorType &F, VectorType &x) const
    {
      for (unsigned i = 0; i < x.locally_owned_size(); ++i)
        x.local_element(i) += gn * w.inv_mass.local_element(i) * F.local_element(i);
    }

    Impl &    w;
    Schedule  energy;
    WaveState st;
    LoopTimes parts;
    /// The projectile's patch averages of u and v after the last step.
    std::array<double, 2> patch_dots      = {{0, 0}};
    bool                  have_patch_dots = false;
  };

  /// The implicit scheme: Newmark's average acceleration (NewmarkIntegrator),
  /// the work of the load by the trapezoidal rule under which it conserves
  /// the energy, and the energy budget after every step.
  class WaveSolver::Impl::Implicit : public Stepper<WaveState>
  {
  public:
    Implicit(Impl &w, bool verbose)
      : w(w)
    {
      if (!w.body_forces.empty())
        throw std::logic_error("the implicit scheme takes no body forces");
      const NewmarkProblem problem{w.mapping,
                                   w.dof_handler,
                                   w.constraints,
                                   w.material_fn,
                                   *w.op,
                                   w.mass,
                                   w.time_function ? &w.load : nullptr,
                                   w.time_function.get(),
                                   w.s.source.momentum,
                                   w.dt,
                                   w.s.end_time};
      NewmarkSettings ns;
      ns.backend        = w.s.implicit.backend;
      ns.preconditioner = w.s.implicit.preconditioner;
      ns.tolerance      = w.s.implicit.tolerance;
      w.newmark = std::make_unique<NewmarkIntegrator>(problem, ns, w.u, w.v, verbose);
      st.u      = &w.u;
      st.v      = &w.v;
      st.a      = &w.newmark->acceleration();
    }

    /// The load's force at t_n: the impulse of the step around it over dt.
    double
    force(double t) const
    {
      const double dt = w.dt;
      return w.time_function ? w.s.source.momentum *
                                 (w.time_function->cumulative(t + 0.5 * dt) -
                                  w.time_function->cumulative(t - 0.5 * dt)) /
                                 dt
                             : 0.0;
    }

    void
    advance(const LoopClock &now, double dt) override
    {
      // (from the current u: after a restart too)
      if (!bu_valid)
        bu_old = w.patch_dots(w.u, w.u)[0];
      bu_valid        = true;
      const double t  = (now.step + 1) * dt;
      const double e  = w.newmark->step(t);
      const auto   bu = w.patch_dots(w.u, w.u)[0];
      // Work of the load with the trapezoidal rule of average acceleration,
      // (f_n + f_{n+1}) / 2 . (u_{n+1} - u_n).
      w.source_work += 0.5 * (force(t - dt) + force(t)) * (bu - bu_old);
      bu_old = bu;
      StepInfo info;
      info.step = now.step + 1;
      info.time = t;
      double kin = 0;
      Vec3   p   = {{0, 0, 0}};
      for (unsigned i = 0; i < w.v.locally_owned_size(); ++i)
        if (w.inv_mass.local_element(i) > 0)
          {
            const double m = w.mass.local_element(i), vi = w.v.local_element(i);
            p[w.component[i]] += m * vi;
            kin += 0.5 * m * vi * vi;
          }
      double sums[4] = {kin, p[0], p[1], p[2]};
      Utilities::MPI::sum(ArrayView<const double>(sums, 4), w.comm, ArrayView<double>(sums, 4));
      info.kinetic = info.kinetic_half = sums[0];
      info.strain = info.stored = e - sums[0];
      info.discrete             = e;
      info.source_work          = w.source_work;
      info.balance              = w.source_work - e;
      info.momentum             = {{sums[1], sums[2], sums[3]}};
      info.impulse              = info.momentum; // internal forces sum to zero
      st.info                   = info;
      st.has_info               = true;
      st.row_time               = t;
      st.source_active          = force(t) != 0 || force(t - dt) != 0;
    }

    const WaveState &
    state() const override
    {
      return st;
    }

  private:
    Impl &                          w;
    WaveState                       st;
    double                          bu_old   = 0;
    bool                            bu_valid = false;
  };

  void
  WaveSolver::Impl::record_energy(const WaveState &st, CsvWriter *energy_csv)
  {
    const StepInfo &info = st.info;
    if (s.rheology.plastic)
      check_plastic_state();
    if (!std::isfinite(info.discrete))
      {
        std::ostringstream os;
        if (newmark)
          os << "The implicit solution became NaN at step " << info.step
             << "; check the mesh and the linear solver tolerance.";
        else
          os << "The solution became NaN at step " << info.step << ", t = " << info.time
             << " s. Hint: reduce Wave/Time stepping/Safety factor or the "
                "time step, and check the mesh for badly shaped cells.";
        throw RunError(os.str());
      }
    // Blow-up: the energy more than doubles after the last step with a source
    // impulse (no source can add energy then).
    if (st.source_active)
      reference_energy = 0;
    else if (reference_energy == 0)
      reference_energy = std::abs(info.discrete);
    else if (std::abs(info.discrete) > 2 * reference_energy + 1e-300)
      {
        std::ostringstream os;
        os << "Energy blow-up at step " << info.step << ", t = " << info.time
           << " s: the discrete energy grew from " << reference_energy << " J to "
           << info.discrete
           << " J after the source ended. Hint: reduce Wave/Time "
              "stepping/Safety factor or the time step.";
        throw RunError(os.str());
      }
    if (observer && info.step % observe_every == 0)
      observer(info);
    record(info, st.row_time, energy_csv, summary, &energy_rows);
  }

  void
  WaveSolver::Impl::observe(TimeLoop<WaveState> &loop, OutputDirectory *out,
                            ReceiverSet *receivers, SnapshotWriter *snapshots,
                            CsvWriter &energy_csv, const Schedule &energy,
                            const Schedule &energy_rows_due)
  {
    if (receivers)
      observe_receivers(loop, receivers);
    if (snapshots)
      loop.after_step(Schedule::interval(s.output.snapshot_interval, dt),
                      [=](const LoopClock &c, const WaveState &st) {
                        snapshots->write(c.time, *st.u, *st.v);
                      },
                      "snapshots");
    loop.after_step(energy, [this, out, &energy_csv, energy_rows_due](const LoopClock &c,
                                                                       const WaveState &st) {
      if (st.has_info)
        record_energy(st, out && energy_rows_due.due(c.step) ? &energy_csv : nullptr);
    }, "energy budget");
    if (!out)
      return;
    observe_checkpoints(loop, *out, receivers, snapshots);
    observe_signals(loop, *out);
  }

  void
  WaveSolver::Impl::observe_receivers(TimeLoop<WaveState> &loop, ReceiverSet *receivers)
  {
    const double dt = this->dt;
    if (newmark) // all fields at t_{n+1}
      {
        loop.after_step(Schedule::every(1), [=](const LoopClock &c, const WaveState &st) {
          for (const VectorType *x : {st.u, st.v, st.a})
            x->update_ghost_values();
          receivers->record(c.step, dt, *st.u, *st.v, *st.a);
          for (const VectorType *x : {st.u, st.v, st.a})
            x->zero_out_ghost_values();
        }, "receivers");
        return;
      }
    // The leapfrog: u at t_n before the step, v_{n+1/2} after it.
    loop.before_step(Schedule::when([=](unsigned long n) { return receivers->due(n, dt); }),
                     [=](const LoopClock &c, const WaveState &st) {
                       // (both exchanges at once: one wait, not two)
                       st.u->update_ghost_values_start(0);
                       st.v->update_ghost_values_start(1);
                       st.u->update_ghost_values_finish();
                       st.v->update_ghost_values_finish();
                       receivers->before_step(c.step, dt, *st.u, *st.v);
                       st.u->zero_out_ghost_values();
                       st.v->zero_out_ghost_values();
                     },
                     "receivers");
    loop.after_step(
      Schedule::when([=](unsigned long k) { return receivers->due(k - 1, dt); }),
      [=](const LoopClock &c, const WaveState &st) {
        st.v->update_ghost_values();
        receivers->after_step(c.step - 1, dt, *st.v);
        st.v->zero_out_ghost_values();
      },
      "receivers");
  }

  void
  WaveSolver::Impl::observe_checkpoints(TimeLoop<WaveState> &loop, OutputDirectory &out,
                                        ReceiverSet *receivers, SnapshotWriter *snapshots)
  {
    // Checkpoints after a whole step: at the interval and at a signal (every
    // rank agrees on it), never after the last step.
    OutputDirectory *dir = &out;
    loop.checkpoint(Schedule::interval(s.checkpoint_interval, dt), s.checkpoint_at_signal,
                    [=](const LoopClock &c, const WaveState &) {
                      Timer w;
                      write_checkpoint(dir->directory(), dir->parameter_hash(),
                                       checkpoint_state(c.step, receivers, snapshots), comm);
                      if (verbose)
                        std::cout << "wave: checkpoint of step " << c.step << " (t = " << c.time
                                  << " s) written to " << checkpoint_index(dir->directory())
                                  << " in " << w.wall_time() << " s" << std::endl;
                    });
  }

  void
  WaveSolver::Impl::observe_signals(TimeLoop<WaveState> &loop, OutputDirectory &out)
  {
    const unsigned long n_steps = loop.steps();
    OutputDirectory    *dir     = &out;
    // (one step late, so that no rank waits for the others at every step)
    auto poll = std::make_shared<PipelinedSignalPoll>(comm);
    loop.interrupt([poll] { return (*poll)(); },
                   [=](int signal, const LoopClock &c) {
                     std::ostringstream os;
                     os << "interrupted by signal " << signal
                        << (signal == 15 ? " (SIGTERM)" : signal == 2 ? " (SIGINT)" : "")
                        << ": the wave stage stopped after step " << c.step << " of " << n_steps
                        << " (t = " << c.time << " s); "
                        << (s.checkpoint_at_signal
                              ? "checkpoint written to " + checkpoint_index(dir->directory()) +
                                  ": rerun the same command to continue"
                              : std::string(
                                  "no checkpoint written at the signal (Wave/Checkpoint/"
                                  "At signal = false): a rerun continues from the last "
                                  "periodic checkpoint, if any"));
                     throw Interrupted(os.str());
                   });
  }

  void
  WaveSolver::Impl::open_outputs(OutputDirectory &out, std::unique_ptr<ReceiverSet> &receivers,
                                 std::unique_ptr<SnapshotWriter> &snapshots)
  {
    Timer t_rec;
    receivers = std::make_unique<ReceiverSet>(s, *shape, mapping, dof_handler, constraints);
    if (verbose)
      std::cout << "wave: receivers located (" << t_rec.wall_time() << " s)" << std::endl;
    if (s.output.snapshot_interval > 0)
      snapshots = std::make_unique<SnapshotWriter>(
        mapping, dof_handler, constraints, out.path("snapshots"),
        s.output.snapshot_subdivisions ? s.output.snapshot_subdivisions : s.degree);
    if (verbose)
      std::cout << "wave: " << receivers->n_receivers() << " receivers" << std::endl;
  }

  WaveSolver::Impl::StepPlan
  WaveSolver::Impl::plan_steps(unsigned long n_steps, bool with_out)
  {
    // The stepper, and the steps with an energy budget and an energy.csv row:
    // the leapfrog's at the caller's observer, the rows (at the receivers'
    // samples, or every Energy interval) and the last step; Newmark's after
    // every step, a row at the samples or every Energy interval. (The
    // dissipation and the source work are summed at every step: a budget at
    // any step closes.)
    const unsigned sample = s.receivers.sample_every, every = observe_every;
    const bool     obs         = static_cast<bool>(observer);
    const bool     by_interval = s.output.energy_interval > 0;
    const Schedule at_interval = Schedule::interval(s.output.energy_interval, dt);
    StepPlan       plan;
    if (s.scheme == "implicit")
      {
        plan.stepper = std::make_unique<Implicit>(*this, verbose && with_out);
        plan.energy  = Schedule::every(1);
        plan.rows    = by_interval ? at_interval : Schedule::every(sample);
        return plan;
      }
    const auto row_due = [=](unsigned long k) {
      return by_interval ? at_interval.due(k) : (k - 1) % sample == 0;
    };
    plan.energy  = Schedule::when([=](unsigned long k) {
                    return (obs && k % every == 0) || (with_out && row_due(k));
                  }).or_at(n_steps);
    plan.rows    = plan.energy;
    plan.stepper = std::make_unique<Leapfrog>(*this, plan.energy);
    return plan;
  }

  void
  WaveSolver::Impl::write_first_outputs(unsigned long start, ReceiverSet *receivers,
                                        SnapshotWriter *snapshots)
  {
    const Schedule snapshot_steps = Schedule::interval(s.output.snapshot_interval, dt);
    if (snapshots && start > 0 && snapshot_steps.due(start) &&
        (snapshots->written().empty() ||
         snapshots->written().back().first < start * dt - 0.5 * dt))
      snapshots->write(start * dt, u, v); // (a checkpoint of the earlier loop, which wrote it
                                          // after resuming)
    if (start > 0)
      return;
    // The state at t = 0.
    if (receivers && newmark)
      {
        VectorType a0; // (the receivers' acceleration at rest)
        op->initialize_dof_vector(a0);
        u.update_ghost_values();
        v.update_ghost_values();
        receivers->record(0, dt, u, v, a0);
        u.zero_out_ghost_values();
        v.zero_out_ghost_values();
      }
    if (snapshots)
      snapshots->write(0, u, v);
  }

  void
  WaveSolver::Impl::sample_at_end(const Leapfrog &leapfrog, ReceiverSet &receivers,
                                  unsigned long n_steps)
  {
    // The sample at t_N: u_N, v_{N-1/2} and the v_{N+1/2} of a step N.
    VectorType v_next;
    leapfrog.look_ahead(LoopClock{n_steps, double(n_steps) * dt}, dt, v_next);
    u.update_ghost_values_start(0);
    v.update_ghost_values_start(1);
    v_next.update_ghost_values_start(2);
    u.update_ghost_values_finish();
    v.update_ghost_values_finish();
    v_next.update_ghost_values_finish();
    receivers.before_step(n_steps, dt, u, v);
    receivers.after_step(n_steps, dt, v_next);
    u.zero_out_ghost_values();
    v.zero_out_ghost_values();
  }

  void
  WaveSolver::Impl::summarise(const TimeLoop<WaveState> &loop, const Leapfrog *leapfrog,
                              unsigned long n_steps, unsigned long start, double wall_time)
  {
    summary.steps     = n_steps;
    summary.wall_time = wall_time;
    // (the steps of this run: a resumed run did fewer)
    summary.dof_updates_per_second =
      double(n_steps - start) * dof_handler.n_dofs() / std::max(summary.wall_time, 1e-30);
    double kernel_alone = 0; // the operator's steps
    if (leapfrog)
      {
        summary.loop_times = leapfrog->times().all();
        kernel_alone       = leapfrog->times().of("kernel");
      }
    for (const auto &part : loop.times().all())
      summary.loop_times.push_back(part);
    share_loop_times(summary);
    summary.kernel_time = Utilities::MPI::max(kernel_alone, comm);
    // Newmark: the momentum is the impulse applied (internal forces sum to zero).
    summary.impulse = newmark ? summary.last.momentum : impulse;
    if (projectile)
      {
        summary.projectile_velocity = projectile->velocity();
        summary.projectile_energy   = projectile->energy(patch_dots(u, u)[0]);
      }
  }

  RunSummary
  WaveSolver::Impl::run(OutputDirectory *out)
  {
    const unsigned long n_steps = std::llround(s.end_time / dt);
    set_initial_fields();
    energy_at_start = initial_energy();

    std::unique_ptr<ReceiverSet>    receivers;
    std::unique_ptr<SnapshotWriter> snapshots;
    CsvWriter                       energy_csv(energy_columns());
    if (out)
      open_outputs(*out, receivers, snapshots);
    summary           = RunSummary();
    summary.time_step = dt;
    reference_energy = body_work = 0;

    const StepPlan      plan = plan_steps(n_steps, out != nullptr);
    const unsigned long start =
      out && s.checkpoint_resume ? resume(*out, receivers.get(), snapshots.get(), energy_csv) : 0;
    write_first_outputs(start, receivers.get(), snapshots.get());
    TimeLoop<WaveState> loop(n_steps, dt);
    loop.account_time();
    observe(loop, out, receivers.get(), snapshots.get(), energy_csv, plan.energy, plan.rows);
    Progress progress(newmark ? "wave (implicit)" : "wave", n_steps, verbose && out,
                      s.progress_interval, start);
    loop.progress(progress);
    // A signal during the stepping only sets a flag, polled after each step.
    std::unique_ptr<InterruptPolling> polling;
    if (out)
      polling = std::make_unique<InterruptPolling>();
    Timer timer;
    loop.run(*plan.stepper, start);
    timer.stop();
    const auto *leapfrog = dynamic_cast<const Leapfrog *>(plan.stepper.get());
    if (receivers && leapfrog && receivers->due(n_steps, dt))
      sample_at_end(*leapfrog, *receivers, n_steps);
    summarise(loop, leapfrog, n_steps, start, timer.wall_time());
    if (newmark && verbose && out)
      std::cout << "wave: " << n_steps - start << " implicit steps, "
                << newmark->cg_iterations() << " CG iterations in all ("
                << double(newmark->cg_iterations()) / std::max<unsigned long>(1, n_steps - start)
                << " per step), " << summary.wall_time << " s" << std::endl;
    polling.reset();
    write_results(out, receivers.get(), summary, energy_csv);
    if (out)
      remove_checkpoint(out->directory(), comm);
    return summary;
  }

  void
  WaveSolver::Impl::share_loop_times(RunSummary &summary) const
  {
    // Rank 0's parts, in its order, with each rank's time of the same part.
    const auto names = Utilities::MPI::broadcast(comm, [&] {
      std::vector<std::string> n;
      for (const auto &p : summary.loop_times)
        n.push_back(p.first);
      return n;
    }());
    std::vector<double> mine(names.size(), 0.0);
    for (unsigned i = 0; i < names.size(); ++i)
      for (const auto &p : summary.loop_times)
        if (p.first == names[i])
          mine[i] = p.second;
    summary.loop_times_max.assign(mine.size(), 0.0);
    Utilities::MPI::max(ArrayView<const double>(mine), comm,
                        ArrayView<double>(summary.loop_times_max));
  }

  std::vector<VectorType *>
  WaveSolver::Impl::state_fields()
  {
    if (newmark)
      return {&u, &v, &newmark->acceleration()};
    return {&u, &v};
  }

  CheckpointState
  WaveSolver::Impl::checkpoint_state(unsigned long steps, const ReceiverSet *receivers,
                                     const SnapshotWriter *snapshots)
  {
    CheckpointState st;
    st.step   = steps;
    st.n_dofs = double(dof_handler.n_dofs());
    st.dofs                = cell_dof_records();
    InelasticState history = op->save_state();
    st.inelastic_sums      = history.sums;
    st.inelastic_steps     = history.steps;
    st.inelastic           = std::move(history.cells);
    if (receivers)
      {
        st.receivers = receivers->save_state();
        receivers->local_ids(st.receiver_ids, st.section_ids);
      }
    st.energy_rows = energy_rows;
    st.scalars     = {projectile ? projectile->position() : 0.0,
                      projectile ? projectile->velocity() : 0.0,
                      source_work,
                      body_work,
                      impulse[0],
                      impulse[1],
                      impulse[2],
                      reference_energy,
                      energy_at_start,
                      summary.max_balance_error,
                      summary.max_yielded_fraction,
                      summary.max_source_work};
    if (snapshots)
      for (const auto &r : snapshots->written())
        st.snapshot_times.push_back(r.first);
    return st;
  }

  CellRecords
  WaveSolver::Impl::cell_dof_records()
  {
    // Copies with their ghost entries up to date: every dof of an owned cell.
    // (Reserved: deal.II's vector copy constructor, which a reallocation
    // would use, copies the owned entries only.)
    const auto              state = state_fields();
    std::vector<VectorType> fields;
    fields.reserve(state.size());
    for (const VectorType *x : state)
      fields.emplace_back(*x);
    for (const VectorType &x : fields)
      x.update_ghost_values();
    const unsigned      n = dof_handler.get_fe().n_dofs_per_cell();
    CellRecords         r;
    std::vector<double> values(fields.size() * n);
    r.width = values.size();
    Vector<double> local(n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          for (std::size_t f = 0; f < fields.size(); ++f)
            {
              cell->get_dof_values(fields[f], local);
              std::copy(local.begin(), local.end(), values.begin() + f * n);
            }
          r.add(cell->id().to_binary<3>(), values.data());
        }
    return r;
  }

  void
  WaveSolver::Impl::load_cell_dofs(const CellLookup &cells)
  {
    const unsigned n      = dof_handler.get_fe().n_dofs_per_cell();
    const auto     fields = state_fields();
    if (cells.width() != fields.size() * n)
      throw std::runtime_error(
        "its dof values have " + std::to_string(cells.width()) +
        " values per cell where this run has " + std::to_string(fields.size() * n) + " (" +
        std::to_string(fields.size()) + " fields of " + std::to_string(n) +
        " dofs: another degree or time-stepping scheme)");
    const auto &                         owned = *u.get_partitioner();
    std::vector<types::global_dof_index> dofs(n);
    std::vector<char>                    set(u.locally_owned_size(), 0);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const double *r = cells.find(cell->id().to_binary<3>());
          if (!r)
            throw std::runtime_error("it has no dof values for cell " + cell->id().to_string() +
                                     " of this mesh (another mesh)");
          cell->get_dof_indices(dofs);
          for (unsigned i = 0; i < n; ++i)
            if (owned.in_local_range(dofs[i]))
              {
                const auto k = owned.global_to_local(dofs[i]);
                for (std::size_t f = 0; f < fields.size(); ++f)
                  fields[f]->local_element(k) = r[f * n + i];
                set[k] = 1;
              }
        }
    if (std::find(set.begin(), set.end(), 0) != set.end())
      throw std::runtime_error("some of this rank's dofs lie on no cell of its records");
  }

  std::string
  WaveSolver::Impl::checkpoint_problem(const std::vector<CheckpointState> &parts) const
  {
    const CheckpointState &st       = parts.front();
    const std::size_t      n_energy = energy_columns().size();
    std::string            problem;
    for (const auto &p : parts)
      if (p.n_dofs != double(dof_handler.n_dofs()))
        problem = "it was written for a mesh of " + std::to_string((unsigned long)p.n_dofs) +
                  " dofs";
      else if (p.scalars.size() != 12 || p.energy_rows.size() % n_energy != 0 ||
               p.scalars != st.scalars || p.energy_rows != st.energy_rows ||
               p.inelastic_sums.size() != st.inelastic_sums.size())
        problem = "its solver sums are malformed";
    return problem;
  }

  void
  WaveSolver::Impl::load_checkpoint_fields(const std::vector<CheckpointState> &parts, bool same,
                                           ReceiverSet *receivers)
  {
    const CheckpointState              &st = parts.front();
    std::vector<const CellRecords *>    dofs, history;
    std::vector<ReceiverSet::SavedPart> saved;
    std::vector<double>                 sums = st.inelastic_sums;
    if (!same) // the old ranks' total on rank 0
      for (std::size_t k = 0; k < sums.size(); ++k)
        {
          sums[k] = 0;
          if (Utilities::MPI::this_mpi_process(comm) == 0)
            for (const auto &p : parts)
              sums[k] += p.inelastic_sums[k];
        }
    for (const auto &p : parts)
      {
        dofs.push_back(&p.dofs);
        history.push_back(&p.inelastic);
        saved.push_back({&p.receivers, &p.receiver_ids, &p.section_ids});
      }
    load_cell_dofs(CellLookup(dofs));
    op->load_state(sums, st.inelastic_steps, CellLookup(history));
    if (receivers)
      receivers->load_state(saved);
  }

  void
  WaveSolver::Impl::restore_tallies(const CheckpointState &st, CsvWriter &energy_csv)
  {
    if (projectile)
      projectile->set_state(st.scalars[0], st.scalars[1]);
    source_work                  = st.scalars[2];
    body_work                    = st.scalars[3];
    impulse                      = {{st.scalars[4], st.scalars[5], st.scalars[6]}};
    reference_energy             = st.scalars[7];
    energy_at_start              = st.scalars[8];
    summary.max_balance_error    = st.scalars[9];
    summary.max_yielded_fraction = st.scalars[10];
    summary.max_source_work      = st.scalars[11];
    energy_rows                  = st.energy_rows;
    const std::size_t n_energy   = energy_columns().size();
    for (std::size_t k = 0; k < energy_rows.size(); k += n_energy)
      energy_csv.row(std::vector<double>(energy_rows.begin() + k,
                                         energy_rows.begin() + k + n_energy));
  }

  unsigned long
  WaveSolver::Impl::resume(OutputDirectory &out, ReceiverSet *receivers,
                           SnapshotWriter *snapshots, CsvWriter &energy_csv)
  {
    std::vector<CheckpointState> parts;
    bool                         same = false;
    std::string                  why;
    if (!read_checkpoint(out.directory(), out.parameter_hash(), checkpoint_needs(tria, receivers),
                         parts, same, why, comm))
      return 0;
    if (verbose && !same)
      std::cout << "wave: " << why << ": each rank takes its cells and receivers from the "
                << "files that hold them (the results equal an uninterrupted run's to "
                << "round-off, not bit for bit)" << std::endl;
    // Every rank checks its part before any takes it.
    std::string problem = checkpoint_problem(parts);
    if (problem.empty())
      try
        {
          load_checkpoint_fields(parts, same, receivers);
        }
      catch (const std::exception &e)
        {
          problem = e.what();
        }
    const int bad = Utilities::MPI::max(int(!problem.empty()), comm);
    if (bad)
      throw InputError("The wave checkpoint " + checkpoint_index(out.directory()) +
                       " does not fit this run" +
                       (problem.empty() ? std::string(" on another rank") : ": " + problem) +
                       ". Remove it and the wave_checkpoint.step*.h5 files next to it to "
                       "start the wave stage from the beginning.");
    const CheckpointState &st = parts.front();
    restore_tallies(st, energy_csv);
    if (snapshots)
      snapshots->resume_after(st.snapshot_times);
    if (verbose)
      std::cout << "wave: resuming from " << checkpoint_index(out.directory()) << " at step "
                << st.step << " (t = " << st.step * dt << " s)" << std::endl;
    return st.step;
  }

  void
  WaveSolver::Impl::add_run_json(JsonObject &json, const RunSummary &summary) const
  {
    json.add("degree", double(s.degree))
      .add("n_dofs", double(dof_handler.n_dofs()))
      .add("n_cells", double(tria.n_global_active_cells()))
      .add("n_ranks", double(Utilities::MPI::n_mpi_processes(comm)))
      .add("simd_width", double(op->simd_width()))
      .add("lambda_max_s2", lambda_max)
      .add("stability_limit_s", limit)
      .add("safety_factor", s.safety_factor)
      .add("time_step_s", dt)
      .add("steps", double(summary.steps))
      .add("end_time_s", s.end_time)
      .add("scheme", s.scheme == "implicit" ? "implicit Newmark (" + s.implicit.backend + ")"
                                            : std::string("explicit leapfrog"))
      .add("wall_time_loop_s", summary.wall_time)
      .add("dof_updates_per_second", summary.dof_updates_per_second)
      .add("dof_updates_per_second_per_rank",
           summary.dof_updates_per_second / Utilities::MPI::n_mpi_processes(comm))
      .add("loop_wall_time_s", loop_times_json(summary))
      .add("kernel_alone_s", summary.kernel_time)
      .add("kernel_dof_updates_per_second", kernel_rate(summary));
  }

  void
  WaveSolver::Impl::add_source_json(JsonObject &json, const RunSummary &summary) const
  {
    const double P        = s.source.momentum;
    const double t_source = time_function ? time_function->end_time() : 0.0;
    json.add("source_model", s.source.model)
      .add("source_time_function", time_function ? time_function->name()
                                   : projectile      ? std::string("projectile contact")
                                                     : std::string("none"))
      .add("source_duration_s", t_source)
      .add("source_force_table", s.source.force_table_file)
      .add("prescribed_momentum_kg_m_s", source_on && !projectile ? P : 0.0)
      .add("applied_impulse_kg_m_s", std::vector<double>(impulse.begin(), impulse.end()))
      .add("final_momentum_kg_m_s",
           std::vector<double>(summary.momentum.begin(), summary.momentum.end()))
      .add("final_discrete_energy_J", summary.final_discrete_energy)
      .add("density_kg_m3", s.material.density)
      .add("p_speed_m_s", s.material.p_speed)
      .add("s_speed_m_s", s.material.s_speed)
      .add("rheology", s.rheology.plastic ? "elastoplastic" : "elastic");
  }

  void
  WaveSolver::Impl::add_energy_json(JsonObject &json, const RunSummary &summary) const
  {
    const StepInfo &e = summary.last;
    json.add("energy_source_work_J", e.source_work)
      .add("energy_kinetic_J", e.kinetic_half)
      .add("energy_stored_J", e.stored)
      .add("energy_attenuation_dissipated_J", e.attenuation)
      .add("energy_plastic_dissipated_J", e.plastic)
      .add("energy_prestress_work_J", e.prestress_work)
      .add("energy_balance_error_J", e.balance)
      .add("energy_max_balance_error_relative",
           summary.max_balance_error / std::max(summary.max_source_work, 1e-300))
      .add("residual_energy_J", s.source.residual_energy)
      .add("injected_to_residual_energy",
           s.source.residual_energy > 0 ? e.source_work / s.source.residual_energy : 0.0)
      .add("max_yielded_fraction", summary.max_yielded_fraction);
  }

  void
  WaveSolver::Impl::add_rheology_json(JsonObject &json) const
  {
    const auto &r = s.rheology;
    if (r.plastic)
      json.add("friction_angle_deg", r.friction_angle_deg)
        .add("cohesion_Pa", r.cohesion)
        .add("dilation_angle_deg", r.dilation_angle_deg)
        .add("tension_cutoff_Pa", law.tension)
        .add("viscous_relaxation_time_s", r.viscous_relaxation_time)
        .add("prestress", prestress.description)
        .add("prestress_outside_yield_fraction", prestress_outside);
    if (projectile)
      {
        double along = 0;
        for (unsigned d = 0; d < 3; ++d)
          along += impulse[d] * load.direction[d];
        json.add("projectile_mass_kg", projectile->mass())
          .add("projectile_initial_speed_m_s", projectile->initial_speed())
          .add("projectile_final_velocity_m_s", projectile->velocity())
          .add("projectile_restitution", -projectile->velocity() / projectile->initial_speed())
          .add("delivered_momentum_kg_m_s", along);
      }
  }

  void
  WaveSolver::Impl::write_attenuation(OutputDirectory &out, JsonObject &json) const
  {
    const auto &att = s.attenuation;
    json.add("Qp", att.Qp).add("Qs", att.Qs).add("Q_kappa", bulk_q);
    if (Utilities::MPI::this_mpi_process(comm) != 0)
      return;
    CsvWriter mech({"mechanism", "relaxation_time_s", "omega_rad_s", "Y_kappa", "Y_mu"});
    for (unsigned l = 0; l < shear_mechanisms.omega.size(); ++l)
      mech.row({double(l), 1 / shear_mechanisms.omega[l], shear_mechanisms.omega[l],
                bulk_mechanisms.Y[l], shear_mechanisms.Y[l]});
    mech.write(out.file("attenuation.csv"));
    CsvWriter fit({"frequency_Hz", "Q_kappa_fitted", "Q_mu_fitted"});
    for (int k = 0; k <= 60; ++k)
      {
        const double f = att.f_min / 10 * std::pow(100 * att.f_max / att.f_min, k / 60.0);
        fit.row({f, bulk_mechanisms.quality(2 * numbers::PI * f),
                 shear_mechanisms.quality(2 * numbers::PI * f)});
      }
    fit.write(out.file("attenuation_fit.csv"));
  }

  void
  WaveSolver::Impl::report_results(const RunSummary &summary) const
  {
    if (!verbose)
      return;
    const StepInfo &e = summary.last;
    std::cout << "wave: " << summary.steps << " steps in " << summary.wall_time << " s, "
              << summary.dof_updates_per_second / 1e6 << " million dof-updates/s\n"
              << loop_times_line(summary)
              << "wave: energy budget at the end [J]: source work " << e.source_work
              << " (" << (s.source.residual_energy > 0 ? e.source_work / s.source.residual_energy : 0.0)
              << " x f_ke E), kinetic " << e.kinetic_half << ", stored " << e.stored
              << ", attenuation " << e.attenuation << ", plastic " << e.plastic
              << ", prestress work " << e.prestress_work << "; balance error "
              << e.balance << " (max " << summary.max_balance_error / std::max(summary.max_source_work, 1e-300)
              << " of the work)" << std::endl;
    if (projectile)
      std::cout << "wave: projectile leaves at " << projectile->velocity()
                << " m/s (restitution " << -projectile->velocity() / projectile->initial_speed()
                << ")" << std::endl;
  }

  void
  WaveSolver::Impl::write_results(OutputDirectory *out, ReceiverSet *receivers,
                                  const RunSummary &summary, CsvWriter &energy_csv)
  {
    if (!out)
      return;
    JsonObject json;
    add_run_json(json, summary);
    add_source_json(json, summary);
    add_energy_json(json, summary);
    add_rheology_json(json);
    if (s.attenuation.enabled)
      write_attenuation(*out, json);
    receivers->write(*out, json);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        energy_csv.write(out->file("energy.csv"));
        write_file_atomically(out->file("wave_summary.json"), json.str());
      }
    report_results(summary);
  }

  WaveSolver::WaveSolver(const WaveSettings &settings, MPI_Comm comm,
                         const std::string &work_directory, bool verbose)
    : impl(std::make_unique<Impl>(settings, comm, work_directory, verbose))
  {}
  WaveSolver::~WaveSolver() = default;

  void
  WaveSolver::setup()
  {
    impl->setup();
  }
  double
  WaveSolver::stability_limit() const
  {
    return impl->limit;
  }
  double
  WaveSolver::time_step() const
  {
    return impl->dt;
  }
  void
  WaveSolver::set_dirichlet_boundary(bool on)
  {
    impl->dirichlet = on;
  }
  void
  WaveSolver::set_initial_state(const VectorFunction &u0, const VectorFunction &v0,
                                bool half)
  {
    impl->u0           = u0;
    impl->v0           = v0;
    impl->v0_half      = half;
    impl->have_initial = true;
  }
  void
  WaveSolver::add_body_force(const VectorFunction &f, const std::function<double(double)> &g)
  {
    VectorType F;
    impl->op->assemble_load(f, F);
    impl->body_forces.emplace_back(std::move(F), g);
  }
  void
  WaveSolver::disable_source()
  {
    impl->source_on = false;
  }
  void
  WaveSolver::set_constraints_hook(
    const std::function<void(const DoFHandler<3> &, const Mapping<3> &,
                             AffineConstraints<double> &)> &hook)
  {
    impl->constraints_hook = hook;
  }
  void
  WaveSolver::set_prestress(const std::function<SymmetricTensor<2, 3>(const Point<3> &)> &sigma0)
  {
    impl->prestress_override = sigma0;
  }
  void
  WaveSolver::set_observer(const std::function<void(const StepInfo &)> &obs, unsigned every)
  {
    impl->observer      = obs;
    impl->observe_every = every;
  }
  RunSummary
  WaveSolver::run(OutputDirectory *out)
  {
    return impl->run(out);
  }
  const VectorType &
  WaveSolver::displacement() const
  {
    return impl->u;
  }
  const VectorType &
  WaveSolver::velocity() const
  {
    return impl->v;
  }
  const DoFHandler<3> &
  WaveSolver::dof_handler() const
  {
    return impl->dof_handler;
  }
  const Mapping<3> &
  WaveSolver::mapping() const
  {
    return impl->mapping;
  }
  const VectorType &
  WaveSolver::lumped_mass() const
  {
    return impl->mass;
  }
  void
  WaveSolver::interpolate(const VectorFunction &f, VectorType &v) const
  {
    impl->op->initialize_dof_vector(v);
    VectorTools::interpolate(impl->mapping, impl->dof_handler, WrappedFunction(f), v);
  }
  double
  WaveSolver::l2_error(const VectorFunction &exact) const
  {
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(impl->dof_handler, relevant);
    VectorType g(impl->dof_handler.locally_owned_dofs(), relevant, impl->comm);
    g.copy_locally_owned_data_from(impl->u);
    impl->constraints.distribute(g);
    g.update_ghost_values();
    Vector<float> cellwise(impl->tria.n_active_cells());
    VectorTools::integrate_difference(impl->mapping, impl->dof_handler, g,
                                      WrappedFunction(exact), cellwise,
                                      QGauss<3>(impl->s.degree + 2),
                                      VectorTools::L2_norm);
    return VectorTools::compute_global_error(impl->tria, cellwise, VectorTools::L2_norm);
  }
  types::global_dof_index
  WaveSolver::n_dofs() const
  {
    return impl->dof_handler.n_dofs();
  }
  unsigned long
  WaveSolver::n_cells() const
  {
    return impl->tria.n_global_active_cells();
  }
  const ElasticOperator &
  WaveSolver::elastic_operator() const
  {
    return *impl->op;
  }
} // namespace cocoa::wave
