#include "wave/wave_solver.h"

#include "common/csv.h"
#include "common/error.h"
#include "common/interrupt.h"
#include "common/json.h"
#include "common/output_directory.h"
#include "common/progress.h"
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
    double lanczos_lambda_max();
    RunSummary run(OutputDirectory *out);
    RunSummary run_implicit(OutputDirectory *out, ReceiverSet *receivers,
                            SnapshotWriter *snapshots, unsigned long snapshot_every,
                            CsvWriter &energy_csv);
    void write_results(OutputDirectory *out, ReceiverSet *receivers, const RunSummary &summary,
                       CsvWriter &energy_csv);
    void energies(double I_n, double dt, double body_work, StepInfo &info);
    std::array<double, 2> patch_dots(const VectorType &a, const VectorType &b) const;
    double initial_energy();
    void   check_plastic_state() const;
    void   describe_rheology();
    /// The state after @p steps whole steps, for a checkpoint.
    CheckpointState checkpoint_state(unsigned long steps, const ReceiverSet *receivers,
                                     const SnapshotWriter *snapshots, double reference_energy,
                                     double body_work, const RunSummary &summary) const;
    /// u and v at the dofs of each owned cell, keyed by cell id.
    CellRecords cell_dof_records() const;
    /// The owned entries of u and v from such records (any partition's).
    void load_cell_dofs(const CellLookup &cells);
    /// Continue from a checkpoint of this run in @p out, if there is one
    /// (written on any number of ranks): returns the steps done (0: none).
    unsigned long resume(OutputDirectory &out, ReceiverSet *receivers,
                         SnapshotWriter *snapshots, CsvWriter &energy_csv,
                         double &reference_energy, double &body_work, RunSummary &summary);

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
  };

  void
  WaveSolver::Impl::setup()
  {
    Timer phase;
    auto  lap = [&](const char *what) {
      if (verbose)
        std::cout << "wave: " << what << " (" << std::fixed << std::setprecision(1)
                  << phase.wall_time() << " s)" << std::defaultfloat
                  << std::setprecision(6) << std::endl;
      phase.restart();
    };
    shape = make_mesh(s, tria, work_dir, verbose);
    check_cells(mapping, fe, tria);
    lap("mesh ready");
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

    // Material at the reference frequency: the core (or the only material)
    // and, for the layered model, the regolith shell.
    struct Layer
    {
      double rho, vp, vs, lambda, mu;
    };
    const auto &ms   = s.material;
    const double rho_core = ms.bulk_density ? s.body_mass / shape->volume() : ms.density;
    if (verbose && ms.bulk_density)
      std::cout << "wave: density = body mass / volume = " << rho_core << " kg/m^3" << std::endl;
    s.material.density = rho_core;
    Layer       core = {rho_core, ms.p_speed, ms.s_speed, 0, 0};
    Layer       shell = core;
    if (ms.model == "layered")
      shell = {ms.regolith_density, ms.regolith_p_speed, ms.regolith_s_speed, 0, 0};
    const auto &att = s.attenuation;
    if (att.enabled)
      {
        const double Qk = bulk_quality(att.Qp, att.Qs, core.vp, core.vs);
        bulk_mechanisms  = fit_constant_q(Qk, att.mechanisms, att.f_min, att.f_max);
        shear_mechanisms = fit_constant_q(att.Qs, att.mechanisms, att.f_min, att.f_max);
        bulk_q           = Qk;
      }
    const double w_ref = 2 * numbers::PI * att.f_reference;
    for (Layer *l : {&core, &shell})
      {
        if (att.enabled)
          {
            l->mu = unrelaxed_shear_modulus(l->rho, l->vs, shear_mechanisms, w_ref);
            const double kU =
              unrelaxed_bulk_modulus(l->rho, l->vp, l->mu, bulk_mechanisms, shear_mechanisms, w_ref);
            l->lambda = kU - 2.0 / 3.0 * l->mu;
          }
        else
          {
            l->mu     = l->rho * l->vs * l->vs;
            l->lambda = l->rho * l->vp * l->vp - 2 * l->mu;
          }
      }
    max_p_speed = std::max(std::sqrt((core.lambda + 2 * core.mu) / core.rho),
                           std::sqrt((shell.lambda + 2 * shell.mu) / shell.rho));
    {
      // Hertz contact modulus of the surface material at the reference frequency.
      const double mu = shell.rho * shell.vs * shell.vs,
                   lambda = shell.rho * shell.vp * shell.vp - 2 * mu;
      const double E  = mu * (3 * lambda + 2 * mu) / (lambda + mu);
      const double nu = lambda / (2 * (lambda + mu));
      plane_modulus   = E / (1 - nu * nu);
    }
    const double thickness = ms.model == "layered" ? ms.regolith_thickness : 0;
    const Shape *body      = shape.get();
    material_fn = [=](const Point<3> &x) {
      // Depth below the surface, measured along the ray from the centre.
      const Layer &l = (thickness > 0 && body->radial_depth(x) < thickness) ? shell : core;
      return MaterialPoint{l.lambda, l.mu, l.rho};
    };
    InelasticModel model;
    if (att.enabled)
      {
        model.bulk  = &bulk_mechanisms;
        model.shear = &shear_mechanisms;
      }
    if (s.rheology.plastic)
      {
        const auto &r = s.rheology;
        law = DruckerPrager::from_mohr_coulomb(r.friction_angle_deg, r.cohesion,
                                               r.dilation_angle_deg, r.tensile_strength);
        prestress = make_prestress(r.prestress, *shape, core.rho, shell.rho, thickness,
                                   core.lambda, core.mu);
        if (prestress_override)
          prestress = {prestress_override, false, "set by the caller"};
        model.plasticity          = &law;
        model.prestress           = prestress.stress;
        model.isotropic_prestress = prestress.isotropic;
      }
    model.single_precision_state = s.single_precision_state;
    op = make_elastic_operator(s.degree, mapping, dof_handler, constraints, material_fn, model);
    n_qpoints = Utilities::MPI::sum(double(op->n_quadrature_points()), comm);
    lap("matrix-free operator set up");
    describe_rheology();
    if (verbose && att.enabled)
      {
        std::cout << "wave: constant Q over " << att.f_min << "-" << att.f_max
                  << " Hz: Qs = " << att.Qs << ", Qp = " << att.Qp << " (Q_kappa = " << bulk_q
                  << "); " << att.mechanisms << " mechanisms, relaxation times [s] / "
                  << "Y_kappa / Y_mu:";
        for (unsigned l = 0; l < att.mechanisms; ++l)
          std::cout << " " << 1 / shear_mechanisms.omega[l] << "/" << bulk_mechanisms.Y[l]
                    << "/" << shear_mechanisms.Y[l];
        std::cout << "\nwave: unrelaxed moduli (core) lambda_U = " << core.lambda
                  << " Pa, mu_U = " << core.mu << " Pa, so that v_p, v_s hold at "
                  << att.f_reference << " Hz" << std::endl;
      }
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

    lambda_max = lanczos_lambda_max();
    limit      = 2.0 / std::sqrt(lambda_max);
    lap("stability limit estimated");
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

    // Source.
    if (source_on)
      {
        const Tensor<1, 3> ray({s.impact_direction[0], s.impact_direction[1],
                                s.impact_direction[2]});
        const Point<3>     impact_point = shape->surface_point(ray);
        Vec3               d;
        if (s.source.direction == "radially inward")
          for (unsigned k = 0; k < 3; ++k)
            d[k] = shape->centre()[k] - impact_point[k];
        else
          {
            std::istringstream in(s.source.direction);
            char               comma;
            in >> d[0] >> comma >> d[1] >> comma >> d[2];
          }
        const double nd = std::hypot(d[0], d[1], d[2]);
        for (auto &x : d)
          x /= nd;
        if (s.source.type == "point force")
          load = make_point_load(mapping, dof_handler, constraints, u,
                                 Point<3>(s.source.point[0], s.source.point[1],
                                          s.source.point[2]),
                                 d);
        else
          {
            load = make_patch_load(mapping, dof_handler, constraints, u, impact_point,
                                   s.source.patch_radius, d,
                                   s.mesh.surface_boundary_id);
          }
        lap("source load assembled");
        if (s.source.model == "projectile contact")
          projectile = std::make_unique<ProjectileContact>(s.source.projectile_mass,
                                                           s.source.projectile_speed,
                                                           s.source.projectile_radius,
                                                           plane_modulus);
        else
          time_function = make_source_time_function(
            s.source.time_function, s.source.duration, s.source.projectile_mass,
            s.source.projectile_speed, s.source.projectile_radius, plane_modulus);
      }

    if (verbose)
      {
        std::cout << "wave: degree " << s.degree << ", " << dof_handler.n_dofs()
                  << " dofs on " << tria.n_global_active_cells() << " cells, "
                  << Utilities::MPI::n_mpi_processes(comm) << " ranks, SIMD width "
                  << op->simd_width() << "\n"
                  << "wave: stability limit 2/sqrt(lambda_max) = " << limit
                  << " s (Lanczos); node-spacing estimate h_min/v_p = "
                  << min_spacing / max_p_speed << " s; time step " << dt << " s, "
                  << n << " steps" << std::endl;
        if (time_function)
          std::cout << "wave: source " << s.source.type << ", "
                    << time_function->name() << " pulse of "
                    << time_function->end_time() << " s, momentum "
                    << s.source.momentum << " kg m/s" << std::endl;
        if (projectile)
          std::cout << "wave: source: projectile of " << projectile->mass() << " kg at "
                    << projectile->initial_speed() << " m/s (momentum "
                    << projectile->mass() * projectile->initial_speed()
                    << " kg m/s) in Hertzian contact with the patch, k = "
                    << projectile->stiffness() << " N/m^1.5" << std::endl;
      }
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
    Vec3   p       = {{0, 0, 0}};
    // v_{n-1/2} = v_{n+1/2} - M^-1 (impulse - dt K u_n): the impulse of the
    // source is sparse (applied below), that of body forces dense.
    for (unsigned i = 0; i < u.locally_owned_size(); ++i)
      {
        const double mi = inv_mass.local_element(i);
        if (mi == 0)
          continue; // constrained
        const double m = mass.local_element(i), vi = v.local_element(i);
        const double k = ku.local_element(i), ui = u.local_element(i);
        double       src = 0;
        for (const auto &[F, g] : body_forces)
          src += step_dt * g(info.time - step_dt) * F.local_element(i);
        const double v_old = vi - mi * (src - step_dt * k);
        const double vn    = 0.5 * (vi + v_old);
        ke_half += 0.5 * m * vi * vi;
        ke_n += 0.5 * m * vn * vn;
        pe_disc += 0.5 * k * ui;
        pe_n += 0.5 * k * (ui - step_dt * vi);
        p[component[i]] += m * vi;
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

  RunSummary
  WaveSolver::Impl::run(OutputDirectory *out)
  {
    const unsigned long n_steps = std::llround(s.end_time / dt);
    // Initial state.
    if (have_initial)
      {
        VectorTools::interpolate(mapping, dof_handler, WrappedFunction(u0), u);
        VectorTools::interpolate(mapping, dof_handler, WrappedFunction(v0), v);
        constraints.set_zero(u);
        constraints.set_zero(v);
        if (!v0_half)
          {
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
      }
    energy_at_start = initial_energy();

    std::unique_ptr<ReceiverSet>    receivers;
    std::unique_ptr<SnapshotWriter> snapshots;
    CsvWriter                       energy_csv(energy_columns());
    if (out)
      {
        Timer t_rec;
        receivers = std::make_unique<ReceiverSet>(s, *shape, mapping, dof_handler, constraints);
        if (verbose)
          std::cout << "wave: receivers located (" << t_rec.wall_time() << " s)" << std::endl;
        if (s.output.snapshot_interval > 0)
          snapshots = std::make_unique<SnapshotWriter>(
            mapping, dof_handler, constraints, out->path("snapshots"),
            s.output.snapshot_subdivisions ? s.output.snapshot_subdivisions : s.degree);
        if (verbose)
          std::cout << "wave: " << receivers->n_receivers() << " receivers" << std::endl;
      }
    const unsigned long snapshot_every =
      s.output.snapshot_interval > 0
        ? std::max<unsigned long>(1, std::llround(s.output.snapshot_interval / dt))
        : 0;

    if (s.scheme == "implicit")
      return run_implicit(out, receivers.get(), snapshots.get(), snapshot_every, energy_csv);

    const double P        = s.source.momentum;
    const double t_source = time_function ? time_function->end_time() : 0.0;
    double       reference_energy = 0, body_work = 0;
    RunSummary   summary;
    summary.time_step = dt;
    const unsigned long checkpoint_every =
      s.checkpoint_interval > 0
        ? std::max<unsigned long>(1, std::llround(s.checkpoint_interval / dt))
        : 0;
    const unsigned long start =
      out && s.checkpoint_resume
        ? resume(*out, receivers.get(), snapshots.get(), energy_csv, reference_energy,
                 body_work, summary)
        : 0;
    Progress progress("wave", n_steps, verbose && out, s.progress_interval, start);
    // A signal during the stepping only sets a flag, polled after each step.
    std::unique_ptr<InterruptPolling> polling;
    if (out)
      polling = std::make_unique<InterruptPolling>();
    Timer timer;
    for (unsigned long n = start; n < n_steps; ++n)
      {
        const double t = n * dt;
        if (receivers && receivers->due(n, dt))
          {
            u.update_ghost_values();
            v.update_ghost_values();
            receivers->before_step(n, dt, u, v);
            u.zero_out_ghost_values();
            v.zero_out_ghost_values();
          }
        if (snapshots && n % snapshot_every == 0)
          snapshots->write(t, u, v);
        const bool energy_step =
          (observer && (n + 1) % observe_every == 0) ||
          (out && n % s.receivers.sample_every == 0) || n + 1 == n_steps;
        op->request_stored_energy(energy_step);

        // Impulse of this step: the contact force of the projectile at u_n
        // times dt, or P (S(t + dt/2) - S(t - dt/2)); its work is
        // I_n b . (v_{n-1/2} + v_{n+1/2}) / 2.
        double I_n = 0, bv_before = 0;
        if (projectile)
          {
            const auto   ub = patch_dots(u, v);
            const double F  = projectile->force(ub[0]);
            projectile->advance(F, dt);
            I_n       = dt * F;
            bv_before = ub[1];
          }
        else if (time_function && t - 0.5 * dt < t_source)
          {
            I_n = P * (time_function->cumulative(t + 0.5 * dt) -
                       time_function->cumulative(t - 0.5 * dt));
            if (I_n != 0)
              bv_before = patch_dots(v, v)[0];
          }
        if (I_n != 0)
          {
            for (unsigned k = 0; k < load.dofs.size(); ++k)
              v.local_element(load.dofs[k]) +=
                I_n * load.values[k] * inv_mass.local_element(load.dofs[k]);
            for (unsigned d = 0; d < 3; ++d)
              impulse[d] += I_n * load.total[d];
          }
        for (const auto &[F, g] : body_forces)
          {
            const double gn = dt * g(t);
            body_work += 0.5 * gn * (F * v); // with the velocity after the step below
            for (unsigned i = 0; i < v.locally_owned_size(); ++i)
              v.local_element(i) += gn * inv_mass.local_element(i) * F.local_element(i);
            body_work -= 0.5 * gn * (F * v);
          }
        op->leapfrog_step(u, v, ku, inv_mass, dt);
        if (I_n != 0)
          source_work += I_n * 0.5 * (bv_before + patch_dots(v, v)[0]);
        for (const auto &[F, g] : body_forces)
          body_work += 0.5 * dt * g(t) * (F * v);

        if (receivers && receivers->due(n, dt))
          {
            v.update_ghost_values();
            receivers->after_step(n, dt, v);
            v.zero_out_ghost_values();
          }
        if (energy_step)
          {
            StepInfo info;
            info.step = n + 1;
            info.time = t + dt;
            energies(I_n, dt, body_work, info);
            if (s.rheology.plastic)
              check_plastic_state();
            if (!std::isfinite(info.discrete))
              {
                std::ostringstream os;
                os << "The solution became NaN at step " << n + 1 << ", t = " << t + dt
                   << " s. Hint: reduce Wave/Time stepping/Safety factor or the "
                      "time step, and check the mesh for badly shaped cells.";
                throw RunError(os.str());
              }
            // Blow-up: the energy more than doubles after the last step with
            // a source impulse (no source can add energy then).
            if (I_n != 0 || !body_forces.empty())
              reference_energy = 0;
            else if (reference_energy == 0)
              reference_energy = std::abs(info.discrete);
            else if (std::abs(info.discrete) > 2 * reference_energy + 1e-300)
              {
                std::ostringstream os;
                os << "Energy blow-up at step " << n + 1 << ", t = " << t + dt
                   << " s: the discrete energy grew from " << reference_energy
                   << " J to " << info.discrete
                   << " J after the source ended. Hint: reduce Wave/Time "
                      "stepping/Safety factor or the time step.";
                throw RunError(os.str());
              }
            if (observer && (n + 1) % observe_every == 0)
              observer(info);
            record(info, t + 0.5 * dt, out ? &energy_csv : nullptr, summary, &energy_rows);
          }
        progress.update(n + 1, t + dt);
        // Checkpoints after a whole step: at the interval and at a signal
        // (every rank agrees on it), never after the last step.
        if (out && n + 1 < n_steps)
          {
            const int  signal   = agreed_interrupt_signal(comm);
            const bool periodic = checkpoint_every && (n + 1) % checkpoint_every == 0;
            if (periodic || (signal && s.checkpoint_at_signal))
              {
                Timer w;
                write_checkpoint(out->directory(), out->parameter_hash(),
                                 checkpoint_state(n + 1, receivers.get(), snapshots.get(),
                                                  reference_energy, body_work, summary),
                                 comm);
                if (verbose)
                  std::cout << "wave: checkpoint of step " << n + 1 << " (t = " << t + dt
                            << " s) written to " << checkpoint_index(out->directory()) << " in "
                            << w.wall_time() << " s" << std::endl;
              }
            if (signal)
              {
                std::ostringstream os;
                os << "interrupted by signal " << signal
                   << (signal == 15 ? " (SIGTERM)" : signal == 2 ? " (SIGINT)" : "")
                   << ": the wave stage stopped after step " << n + 1 << " of " << n_steps
                   << " (t = " << t + dt << " s); "
                   << (s.checkpoint_at_signal
                         ? "checkpoint written to " + checkpoint_index(out->directory()) +
                             ": rerun the same command to continue"
                         : std::string("no checkpoint written at the signal (Wave/Checkpoint/"
                                       "At signal = false): a rerun continues from the last "
                                       "periodic checkpoint, if any"));
                throw Interrupted(os.str());
              }
          }
      }
    timer.stop();
    summary.steps     = n_steps;
    summary.wall_time = timer.wall_time();
    // (the steps of this run: a resumed run did fewer)
    summary.dof_updates_per_second =
      double(n_steps - start) * dof_handler.n_dofs() / std::max(summary.wall_time, 1e-30);
    summary.impulse = impulse;
    if (projectile)
      {
        summary.projectile_velocity = projectile->velocity();
        summary.projectile_energy   = projectile->energy(patch_dots(u, u)[0]);
      }

    if (out && snapshots && n_steps % snapshot_every == 0)
      snapshots->write(n_steps * dt, u, v);
    polling.reset();
    write_results(out, receivers.get(), summary, energy_csv);
    if (out)
      remove_checkpoint(out->directory(), comm);
    return summary;
  }

  CheckpointState
  WaveSolver::Impl::checkpoint_state(unsigned long steps, const ReceiverSet *receivers,
                                     const SnapshotWriter *snapshots, double reference_energy,
                                     double body_work, const RunSummary &summary) const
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
  WaveSolver::Impl::cell_dof_records() const
  {
    // Copies with their ghost entries up to date: every dof of an owned cell.
    VectorType ug(u), vg(v);
    ug.update_ghost_values();
    vg.update_ghost_values();
    const unsigned      n = dof_handler.get_fe().n_dofs_per_cell();
    CellRecords         r;
    std::vector<double> values(2 * n);
    r.width = values.size();
    Vector<double> cu(n), cv(n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_values(ug, cu);
          cell->get_dof_values(vg, cv);
          std::copy(cu.begin(), cu.end(), values.begin());
          std::copy(cv.begin(), cv.end(), values.begin() + n);
          r.add(cell->id().to_binary<3>(), values.data());
        }
    return r;
  }

  void
  WaveSolver::Impl::load_cell_dofs(const CellLookup &cells)
  {
    const unsigned n = dof_handler.get_fe().n_dofs_per_cell();
    if (cells.width() != 2 * n)
      throw std::runtime_error("its dof values have " + std::to_string(cells.width() / 2) +
                               " values per cell where this mesh has " + std::to_string(n) +
                               " (another degree)");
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
                u.local_element(k) = r[i];
                v.local_element(k) = r[n + i];
                set[k]             = 1;
              }
        }
    if (std::find(set.begin(), set.end(), 0) != set.end())
      throw std::runtime_error("some of this rank's dofs lie on no cell of its records");
  }

  unsigned long
  WaveSolver::Impl::resume(OutputDirectory &out, ReceiverSet *receivers,
                           SnapshotWriter *snapshots, CsvWriter &energy_csv,
                           double &reference_energy, double &body_work, RunSummary &summary)
  {
    std::vector<CheckpointState> parts;
    bool                         same = false;
    std::string                  why;
    if (!read_checkpoint(out.directory(), out.parameter_hash(), parts, same, why, comm))
      return 0;
    if (verbose && !same)
      std::cout << "wave: " << why << ": each rank takes its cells and receivers from every "
                << "rank's file (the results equal an uninterrupted run's to round-off, not "
                << "bit for bit)" << std::endl;
    const CheckpointState &st = parts.front();
    // Every rank checks its part before any takes it.
    std::string       problem;
    const std::size_t n_energy = energy_columns().size();
    for (const auto &p : parts)
      if (p.n_dofs != double(dof_handler.n_dofs()))
        problem = "it was written for a mesh of " + std::to_string((unsigned long)p.n_dofs) +
                  " dofs";
      else if (p.scalars.size() != 12 || p.energy_rows.size() % n_energy != 0 ||
               p.scalars != st.scalars || p.energy_rows != st.energy_rows ||
               p.inelastic_sums.size() != st.inelastic_sums.size())
        problem = "its solver sums are malformed";
    if (problem.empty())
      try
        {
          std::vector<const CellRecords *> dofs, history;
          std::vector<ReceiverSet::SavedPart> saved;
          std::vector<double> sums = st.inelastic_sums;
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
    for (std::size_t k = 0; k < energy_rows.size(); k += n_energy)
      energy_csv.row(std::vector<double>(energy_rows.begin() + k,
                                         energy_rows.begin() + k + n_energy));
    if (snapshots)
      snapshots->resume_after(st.snapshot_times);
    if (verbose)
      std::cout << "wave: resuming from " << checkpoint_index(out.directory()) << " at step "
                << st.step << " (t = " << st.step * dt << " s)" << std::endl;
    return st.step;
  }

  void
  WaveSolver::Impl::write_results(OutputDirectory *out, ReceiverSet *receivers,
                                  const RunSummary &summary, CsvWriter &energy_csv)
  {
    if (!out)
      return;
    const unsigned long n_steps  = summary.steps;
    const double        P        = s.source.momentum;
    const double        t_source = time_function ? time_function->end_time() : 0.0;
    const StepInfo &    e        = summary.last;
    const auto &        r        = s.rheology;
    JsonObject          json;
    json.add("degree", double(s.degree))
      .add("n_dofs", double(dof_handler.n_dofs()))
      .add("n_cells", double(tria.n_global_active_cells()))
      .add("n_ranks", double(Utilities::MPI::n_mpi_processes(comm)))
      .add("simd_width", double(op->simd_width()))
      .add("lambda_max_s2", lambda_max)
      .add("stability_limit_s", limit)
      .add("safety_factor", s.safety_factor)
      .add("time_step_s", dt)
      .add("steps", double(n_steps))
      .add("end_time_s", s.end_time)
      .add("scheme", s.scheme == "implicit" ? "implicit Newmark (" + s.implicit.backend + ")"
                                            : std::string("explicit leapfrog"))
      .add("wall_time_loop_s", summary.wall_time)
      .add("dof_updates_per_second", summary.dof_updates_per_second)
      .add("dof_updates_per_second_per_rank",
           summary.dof_updates_per_second / Utilities::MPI::n_mpi_processes(comm))
      .add("source_model", s.source.model)
      .add("source_time_function", time_function ? time_function->name()
                                   : projectile      ? std::string("projectile contact")
                                                     : std::string("none"))
      .add("source_duration_s", t_source)
      .add("prescribed_momentum_kg_m_s", source_on && !projectile ? P : 0.0)
      .add("applied_impulse_kg_m_s", std::vector<double>(impulse.begin(), impulse.end()))
      .add("final_momentum_kg_m_s",
           std::vector<double>(summary.momentum.begin(), summary.momentum.end()))
      .add("final_discrete_energy_J", summary.final_discrete_energy)
      .add("density_kg_m3", s.material.density)
      .add("p_speed_m_s", s.material.p_speed)
      .add("s_speed_m_s", s.material.s_speed)
      .add("rheology", r.plastic ? "elastoplastic" : "elastic")
      .add("energy_source_work_J", e.source_work)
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
    if (r.plastic)
      json.add("friction_angle_deg", r.friction_angle_deg)
        .add("cohesion_Pa", r.cohesion)
        .add("dilation_angle_deg", r.dilation_angle_deg)
        .add("tension_cutoff_Pa", law.tension)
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
    if (s.attenuation.enabled)
      {
        json.add("Qp", s.attenuation.Qp).add("Qs", s.attenuation.Qs).add("Q_kappa", bulk_q);
        if (Utilities::MPI::this_mpi_process(comm) == 0)
          {
            CsvWriter mech({"mechanism", "relaxation_time_s", "omega_rad_s", "Y_kappa",
                            "Y_mu"});
            for (unsigned l = 0; l < shear_mechanisms.omega.size(); ++l)
              mech.row({double(l), 1 / shear_mechanisms.omega[l], shear_mechanisms.omega[l],
                        bulk_mechanisms.Y[l], shear_mechanisms.Y[l]});
            mech.write(out->file("attenuation.csv"));
            CsvWriter fit({"frequency_Hz", "Q_kappa_fitted", "Q_mu_fitted"});
            for (int k = 0; k <= 60; ++k)
              {
                const double f = s.attenuation.f_min / 10 *
                                 std::pow(100 * s.attenuation.f_max / s.attenuation.f_min, k / 60.0);
                fit.row({f, bulk_mechanisms.quality(2 * numbers::PI * f),
                         shear_mechanisms.quality(2 * numbers::PI * f)});
              }
            fit.write(out->file("attenuation_fit.csv"));
          }
      }
    receivers->write(*out, json);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        energy_csv.write(out->file("energy.csv"));
        write_file_atomically(out->file("wave_summary.json"), json.str());
      }
    if (verbose)
      {
        std::cout << "wave: " << n_steps << " steps in " << summary.wall_time << " s, "
                  << summary.dof_updates_per_second / 1e6 << " million dof-updates/s\n"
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
  }

  RunSummary
  WaveSolver::Impl::run_implicit(OutputDirectory *out, ReceiverSet *receivers,
                                 SnapshotWriter *snapshots, unsigned long snapshot_every,
                                 CsvWriter &energy_csv)
  {
    if (!body_forces.empty())
      throw std::logic_error("the implicit scheme takes no body forces");
    NewmarkProblem problem{mapping,  dof_handler,  constraints,
                           material_fn, *op,       mass,
                           time_function ? &load : nullptr, time_function.get(),
                           s.source.momentum, dt, s.end_time};
    NewmarkSettings ns;
    ns.backend        = s.implicit.backend;
    ns.preconditioner = s.implicit.preconditioner;
    ns.tolerance      = s.implicit.tolerance;
    if (receivers)
      {
        // The state at t = 0.
        VectorType a0;
        op->initialize_dof_vector(a0);
        u.update_ghost_values();
        v.update_ghost_values();
        receivers->record(0, dt, u, v, a0);
        u.zero_out_ghost_values();
        v.zero_out_ghost_values();
      }
    // Work of the load with the trapezoidal rule of average acceleration,
    // (f_n + f_{n+1}) / 2 . (u_{n+1} - u_n), under which Newmark conserves
    // the energy exactly; the force is the impulse of the step over dt.
    auto force = [&](double t) {
      return time_function ? s.source.momentum *
                               (time_function->cumulative(t + 0.5 * dt) -
                                time_function->cumulative(t - 0.5 * dt)) /
                               dt
                           : 0.0;
    };
    double     bu_old = patch_dots(u, u)[0];
    RunSummary summary;
    summary.time_step = dt;
    const auto result = run_newmark(
      problem, ns, u, v,
      [&](unsigned long step, double t, const VectorType &uu, const VectorType &vv,
          const VectorType &aa, double energy) {
        if (receivers)
          receivers->record(step, dt, uu, vv, aa);
        if (snapshots && step % snapshot_every == 0)
          snapshots->write(t, uu, vv);
        const auto bu = patch_dots(uu, uu)[0];
        source_work += 0.5 * (force(t - dt) + force(t)) * (bu - bu_old);
        bu_old = bu;
        StepInfo info;
        info.step = step;
        info.time = t;
        double kin = 0;
        Vec3   p   = {{0, 0, 0}};
        for (unsigned i = 0; i < vv.locally_owned_size(); ++i)
          if (inv_mass.local_element(i) > 0)
            {
              p[component[i]] += mass.local_element(i) * vv.local_element(i);
              kin += 0.5 * mass.local_element(i) * vv.local_element(i) * vv.local_element(i);
            }
        double sums[4] = {kin, p[0], p[1], p[2]};
        Utilities::MPI::sum(ArrayView<const double>(sums, 4), comm, ArrayView<double>(sums, 4));
        info.kinetic = info.kinetic_half = sums[0];
        info.strain = info.stored = energy - sums[0];
        info.discrete    = energy;
        info.source_work = source_work;
        info.balance     = source_work - energy;
        info.momentum    = {{sums[1], sums[2], sums[3]}};
        info.impulse     = info.momentum; // internal forces sum to zero
        summary.impulse  = info.momentum;
        if (observer && step % observe_every == 0)
          observer(info);
        record(info, t, out && step % s.receivers.sample_every == 0 ? &energy_csv : nullptr,
               summary);
      },
      verbose && out);
    summary.steps     = result.steps;
    summary.wall_time = result.wall_time;
    summary.dof_updates_per_second =
      double(result.steps) * dof_handler.n_dofs() / std::max(result.wall_time, 1e-30);
    write_results(out, receivers, summary, energy_csv);
    return summary;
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
