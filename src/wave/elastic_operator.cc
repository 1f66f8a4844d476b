// The only translation unit that instantiates MatrixFree. Debian's deal.II is
// configured without SIMD (VectorizedArray of width 1). With COCOA_SIMD, this
// file (and simd_factories.cc) is compiled against a copy of deal.II's
// config.h made at configure time with the CPU's vector width
// (build/simd_include, see src/wave/CMakeLists.txt), and instantiates the
// matrix-free templates it needs itself, so the cell loop processes 8
// (AVX-512) or 4 (AVX2) cells at once. Nothing of width > 1 crosses this
// file's interface, which takes and returns plain vectors.
#include <deal.II/base/config.h> // with COCOA_SIMD: the copy in the build tree

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#if DEAL_II_VECTORIZATION_WIDTH_IN_BITS > 0
// deal.II's library holds the matrix-free setup only for width 1.
#  include <deal.II/matrix_free/dof_info.templates.h>
#  include <deal.II/matrix_free/mapping_info.templates.h>
#  include <deal.II/matrix_free/matrix_free.templates.h>
#  include <deal.II/matrix_free/shape_info.templates.h>
#endif

#include "wave/elastic_operator.h"
#include "wave/cell_records.h"
#include "wave/state_storage.h"

#include <algorithm>
#include <array>
#include <cstdint>

namespace cocoa::wave
{
  using namespace dealii;

  namespace
  {
    using VA = VectorizedArray<double>;

    template <int degree>
    class ElasticOperatorImpl : public ElasticOperator
    {
    public:
      ElasticOperatorImpl(const Mapping<3> &                mapping,
                          const DoFHandler<3> &             dof_handler,
                          const AffineConstraints<double> & constraints,
                          const MaterialFunction &          material)
      {
        typename MatrixFree<3, double, VA>::AdditionalData data;
        data.tasks_parallel_scheme =
          MatrixFree<3, double, VA>::AdditionalData::none;
        data.mapping_update_flags =
          update_gradients | update_JxW_values | update_quadrature_points;
        matrix_free.reinit(mapping, dof_handler, constraints,
                           QGaussLobatto<1>(degree + 1), data);

        const unsigned n_batches = matrix_free.n_cell_batches();
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(matrix_free);
        lambda.reinit(n_batches, phi.n_q_points);
        mu.reinit(n_batches, phi.n_q_points);
        rho.reinit(n_batches, phi.n_q_points);
        for (unsigned cell = 0; cell < n_batches; ++cell)
          {
            phi.reinit(cell);
            for (unsigned q = 0; q < phi.n_q_points; ++q)
              {
                const auto p = phi.quadrature_point(q);
                for (unsigned l = 0; l < VA::size(); ++l)
                  {
                    Point<3> x;
                    for (unsigned d = 0; d < 3; ++d)
                      x[d] = p[d][l];
                    // Lanes past the last cell repeat a valid point.
                    const MaterialPoint m = material(x);
                    lambda(cell, q)[l]    = m.lambda;
                    mu(cell, q)[l]        = m.mu;
                    rho(cell, q)[l]       = m.rho;
                  }
              }
          }
      }

      void
      initialize_dof_vector(VectorType &v) const override
      {
        matrix_free.initialize_dof_vector(v);
      }

      void
      apply(VectorType &dst, const VectorType &src) const override
      {
        matrix_free.cell_loop(&ElasticOperatorImpl::local_apply, this, dst,
                              src, true);
      }

      void
      next_internal_force(VectorType &ku, const VectorType &u, double) const override
      {
        apply(ku, u);
      }

      void
      leapfrog_step(VectorType &      u,
                    VectorType &      v,
                    VectorType &      ku,
                    const VectorType &inv_mass,
                    double            dt) const override
      {
        fused_step(&ElasticOperatorImpl::local_apply, this, u, v, ku, inv_mass, dt);
      }

      void
      compute_lumped_mass(VectorType &mass) const override
      {
        VectorType ones;
        initialize_dof_vector(ones);
        ones = 1.0;
        initialize_dof_vector(mass);
        matrix_free.cell_loop(&ElasticOperatorImpl::local_mass, this, mass,
                              ones, true);
      }

      void
      assemble_load(
        const std::function<Tensor<1, 3>(const Point<3> &)> &f,
        VectorType &                                        dst) const override
      {
        initialize_dof_vector(dst);
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(matrix_free);
        for (unsigned cell = 0; cell < matrix_free.n_cell_batches(); ++cell)
          {
            phi.reinit(cell);
            for (unsigned q = 0; q < phi.n_q_points; ++q)
              {
                const auto            p = phi.quadrature_point(q);
                Tensor<1, 3, VA>      val;
                for (unsigned l = 0; l < VA::size(); ++l)
                  {
                    Point<3> x;
                    for (unsigned d = 0; d < 3; ++d)
                      x[d] = p[d][l];
                    const Tensor<1, 3> fx = f(x);
                    for (unsigned d = 0; d < 3; ++d)
                      val[d][l] = fx[d];
                  }
                phi.submit_value(val, q);
              }
            phi.integrate_scatter(EvaluationFlags::values, dst);
          }
        dst.compress(VectorOperation::add);
      }

      unsigned
      simd_width() const override
      {
        return VA::size();
      }

      std::size_t
      memory_consumption() const override
      {
        return matrix_free.memory_consumption() + lambda.memory_consumption() +
               mu.memory_consumption() + rho.memory_consumption();
      }

      unsigned long
      n_quadrature_points() const override
      {
        return (unsigned long)matrix_free.n_physical_cells() * Utilities::pow(degree + 1, 3);
      }

    protected:
      /// ku = K(u) by @p local (a cell loop of @p owner), fused with the
      /// leapfrog update v -= dt M^-1 ku, u += dt v of each vector entry as
      /// soon as the cell loop is done with it.
      template <typename Owner>
      void
      fused_step(void (Owner::*local)(const MatrixFree<3, double, VA> &, VectorType &,
                                      const VectorType &,
                                      const std::pair<unsigned int, unsigned int> &) const,
                 const Owner *     owner,
                 VectorType &      u,
                 VectorType &      v,
                 VectorType &      ku,
                 const VectorType &inv_mass,
                 double            dt) const
      {
        double *      uu = u.begin();
        double *      vv = v.begin();
        double *      kk = ku.begin();
        const double *mi = inv_mass.begin();
        matrix_free.cell_loop(
          local, owner, ku, u,
          [kk](const unsigned begin, const unsigned end) {
            for (unsigned i = begin; i < end; ++i)
              kk[i] = 0;
          },
          [uu, vv, kk, mi, dt](const unsigned begin, const unsigned end) {
            DEAL_II_OPENMP_SIMD_PRAGMA
            for (unsigned i = begin; i < end; ++i)
              {
                vv[i] -= dt * mi[i] * kk[i];
                uu[i] += dt * vv[i];
              }
          });
      }

      void
      local_apply(const MatrixFree<3, double, VA> &           data,
                  VectorType &                                dst,
                  const VectorType &                          src,
                  const std::pair<unsigned int, unsigned int> &range) const
      {
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(data);
        for (unsigned cell = range.first; cell < range.second; ++cell)
          {
            phi.reinit(cell);
            phi.gather_evaluate(src, EvaluationFlags::gradients);
            const VA *lam = &lambda(cell, 0);
            const VA *shm = &mu(cell, 0);
            for (unsigned q = 0; q < phi.n_q_points; ++q)
              {
                SymmetricTensor<2, 3, VA> eps = phi.get_symmetric_gradient(q);
                const VA tr = trace(eps) * lam[q];
                eps *= 2.0 * shm[q];
                for (unsigned d = 0; d < 3; ++d)
                  eps[d][d] += tr;
                phi.submit_symmetric_gradient(eps, q);
              }
            phi.integrate_scatter(EvaluationFlags::gradients, dst);
          }
      }

      void
      local_mass(const MatrixFree<3, double, VA> &           data,
                 VectorType &                                dst,
                 const VectorType &                          src,
                 const std::pair<unsigned int, unsigned int> &range) const
      {
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(data);
        for (unsigned cell = range.first; cell < range.second; ++cell)
          {
            phi.reinit(cell);
            phi.gather_evaluate(src, EvaluationFlags::values);
            for (unsigned q = 0; q < phi.n_q_points; ++q)
              phi.submit_value(rho(cell, q) * phi.get_value(q), q);
            phi.integrate_scatter(EvaluationFlags::values, dst);
          }
      }

      MatrixFree<3, double, VA> matrix_free;
      Table<2, VA>              lambda, mu, rho;
    };

    /// The inelastic variant: constant-Q memory variables and/or Drucker-
    /// Prager plasticity about a prestress, at the quadrature points.
    ///
    /// State per point: the elastic strain of the previous step eps_e, the
    /// plastic strain eps_p (plasticity) and, per mechanism l, the memory
    /// variables zeta_kappa (scalar) and zeta_mu (a deviator, 5 entries
    /// stored), all stored as S (double, or float to halve the traffic; the
    /// arithmetic is double). The wave stress
    /// is s = kappa_U tr(eps_e) I + 2 mu_U dev(eps_e) - sum_l (zeta_kappa_l I
    /// + 2 zeta_mu_l), the memory variables advanced by the trapezoidal rule
    ///   zeta^n = ((1 - h) zeta^{n-1} + h Y M_U (eps_e^{n-1} + eps_e^n)) / (1 + h),
    /// h = omega_l dt / 2. Since zeta^n = A + (h Y / (1 + h)) M_U eps_e^n is
    /// linear in eps_e^n, s(eps_e^n) is an elastic law with the moduli
    /// M_U (1 - sum_l h Y_l / (1 + h)) and an offset; the return mapping of
    /// prestress + s uses these effective moduli, so that stress, plastic
    /// strain and memory variables stay consistent and the energy identity of
    /// the scheme holds exactly (EnergyTally; with S = float to the rounding
    /// of the stored state, about 1e-7 relative per step).
    template <int degree, typename S>
    class InelasticOperatorImpl : public ElasticOperatorImpl<degree>
    {
    public:
      static constexpr unsigned max_mechanisms = 8;

      InelasticOperatorImpl(const Mapping<3> &                mapping,
                            const DoFHandler<3> &             dof_handler,
                            const AffineConstraints<double> & constraints,
                            const MaterialFunction &          material,
                            const InelasticModel &            model)
        : ElasticOperatorImpl<degree>(mapping, dof_handler, constraints, material)
        , plastic(model.plasticity != nullptr)
        , n_mech(model.attenuation() ? model.bulk->omega.size() : 0)
      {
        if (n_mech > max_mechanisms)
          throw std::invalid_argument("cocoa::wave: at most 8 relaxation mechanisms");
        if (n_mech)
          {
            bulk  = *model.bulk;
            shear = *model.shear;
          }
        const std::size_t n = std::size_t(this->matrix_free.n_cell_batches()) * nq * W;
        n_points            = n / W;
        ee.resize(6 * n, S());
        zk.resize(n_mech * n, S());
        zm.resize(5 * n_mech * n, S());
        if (plastic)
          {
            law = *model.plasticity;
            iso = model.isotropic_prestress;
            ep.resize(6 * n, S());
            sigma0.resize((iso ? 1 : 6) * n / W, VA());
            tabulate_prestress(model);
          }
      }

      void
      leapfrog_step(VectorType &      u,
                    VectorType &      v,
                    VectorType &      ku,
                    const VectorType &inv_mass,
                    double            dt) const override
      {
        prepare(dt);
        this->fused_step(&InelasticOperatorImpl::local_apply_inelastic<true>, this, u, v, ku,
                         inv_mass, dt);
      }

      void
      next_internal_force(VectorType &ku, const VectorType &u, double dt) const override
      {
        // The step's stress without storing its state; its sums put back.
        const EnergyTally   tally = energies;
        const unsigned long steps = steps_done;
        const bool          want  = want_stored;
        want_stored               = false;
        prepare(dt);
        this->matrix_free.cell_loop(&InelasticOperatorImpl::local_apply_inelastic<false>, this,
                                    ku, u, true);
        energies    = tally;
        steps_done  = steps;
        want_stored = want;
      }

      bool
      inelastic() const override
      {
        return true;
      }
      void
      request_stored_energy(bool on) const override
      {
        want_stored = on;
      }
      const EnergyTally &
      tally() const override
      {
        return energies;
      }

      InelasticState
      save_state() const override
      {
        InelasticState st;
        st.sums        = {energies.attenuation, energies.plastic, energies.prestress_work};
        st.steps       = steps_done;
        st.cells.width = values_per_cell();
        std::vector<double> buf(st.cells.width);
        for_each_cell([&](unsigned batch, unsigned lane, const CellKey &key) {
          std::size_t k = 0;
          for (const auto *a : state_arrays())
            {
              const std::size_t c = components(*a);
              for (unsigned q = 0; q < nq; ++q)
                for (std::size_t j = 0; j < c; ++j)
                  buf[k++] = double((*a)[((std::size_t(batch) * nq + q) * c + j) * W + lane]);
            }
          st.cells.add(key, buf.data());
        });
        return st;
      }

      void
      load_state(const std::vector<double> &sums, unsigned long steps,
                 const CellLookup &cells) override
      {
        const std::size_t width = values_per_cell();
        if (sums.size() != 3 || (cells.size() != 0 && cells.width() != width))
          throw std::runtime_error(
            "cocoa::wave: the saved quadrature-point state has " +
            std::to_string(cells.width()) + " values per cell where this operator needs " +
            std::to_string(width) +
            ": it was written with another degree, rheology or number of relaxation "
            "mechanisms");
        for (auto *a : state_arrays())
          std::fill(a->begin(), a->end(), S());
        for_each_cell([&](unsigned batch, unsigned lane, const CellKey &key) {
          const double *r = cells.find(key);
          if (!r)
            throw std::runtime_error("cocoa::wave: the saved quadrature-point state has no "
                                     "record of a cell of this mesh: it was written with "
                                     "another mesh");
          std::size_t k = 0;
          for (auto *a : state_arrays())
            {
              const std::size_t c = components(*a);
              for (unsigned q = 0; q < nq; ++q)
                for (std::size_t j = 0; j < c; ++j)
                  (*a)[((std::size_t(batch) * nq + q) * c + j) * W + lane] = S(r[k++]);
            }
        });
        energies.attenuation    = sums[0];
        energies.plastic        = sums[1];
        energies.prestress_work = sums[2];
        steps_done              = steps;
      }

      std::size_t
      memory_consumption() const override
      {
        return ElasticOperatorImpl<degree>::memory_consumption() +
               (ee.size() + ep.size() + zk.size() + zm.size()) * sizeof(S) +
               sigma0.size() * sizeof(VA);
      }

    private:
      static constexpr unsigned nq       = Utilities::pow(degree + 1, 3);
      static constexpr unsigned W        = VA::size();
      /// The quadrature-point arrays a checkpoint keeps; array a holds
      /// components(a) values per point, at ((batch nq + q) c + j) W + lane.
      std::array<AlignedVector<S> *, 4>
      state_arrays() const
      {
        return {&ee, &ep, &zk, &zm};
      }
      std::size_t
      components(const AlignedVector<S> &a) const
      {
        const std::size_t n = std::size_t(this->matrix_free.n_cell_batches()) * nq * W;
        return n ? a.size() / n : 0;
      }
      std::size_t
      values_per_cell() const
      {
        std::size_t w = 0;
        for (const auto *a : state_arrays())
          w += nq * components(*a);
        return w;
      }
      /// f(batch, lane, cell id) for every cell of this rank (the lanes
      /// past a batch's last cell are left out: they hold no cell).
      template <class F>
      void
      for_each_cell(const F &f) const
      {
        const auto &mf = this->matrix_free;
        for (unsigned b = 0; b < mf.n_cell_batches(); ++b)
          for (unsigned l = 0; l < mf.n_active_entries_per_cell_batch(b); ++l)
            f(b, l, mf.get_cell_iterator(b, l)->id().template to_binary<3>());
      }
      using Tensor2                      = SymmetricTensor<2, 3, VA>;

      /// The symmetric tensor whose 6 raw entries start at entry @p k.
      static Tensor2
      load_sym(const AlignedVector<S> &a, std::size_t k)
      {
        Tensor2 t;
        for (unsigned c = 0; c < 6; ++c)
          t.access_raw_entry(c) = load_lanes<VA>(&a[(k + c) * W]);
        return t;
      }
      static void
      store_sym(AlignedVector<S> &a, std::size_t k, const Tensor2 &t)
      {
        for (unsigned c = 0; c < 6; ++c)
          store_lanes(&a[(k + c) * W], t.access_raw_entry(c));
      }
      /// A deviator stored as its raw entries 0, 1, 3, 4, 5 (xx, yy, xy, xz,
      /// yz; zz = -xx - yy) from entry @p k.
      static Tensor2
      load_dev(const AlignedVector<S> &a, std::size_t k)
      {
        Tensor2 t;
        for (unsigned j = 0; j < 5; ++j)
          t.access_raw_entry(dev_entry[j]) = load_lanes<VA>(&a[(k + j) * W]);
        t.access_raw_entry(2) = -(t.access_raw_entry(0) + t.access_raw_entry(1));
        return t;
      }
      static void
      store_dev(AlignedVector<S> &a, std::size_t k, const Tensor2 &t)
      {
        for (unsigned j = 0; j < 5; ++j)
          store_lanes(&a[(k + j) * W], t.access_raw_entry(dev_entry[j]));
      }
      static constexpr unsigned dev_entry[5] = {0, 1, 3, 4, 5};

      /// Ask the cache for the @p n values of @p a from entry @p k on (every
      /// cache line they touch), to be read and written soon. Only a hint:
      /// no value computed changes. (An asm statement: GCC 12 dropped every
      /// __builtin_prefetch of this file, 0 prefetch instructions in the
      /// binary.)
      static void
      prefetch(const AlignedVector<S> &a, std::size_t k, std::size_t n)
      {
#if defined(__x86_64__) || defined(__i386__)
        const char *p   = reinterpret_cast<const char *>(a.data() + k);
        const char *end = reinterpret_cast<const char *>(a.data() + k + n);
        for (p -= reinterpret_cast<std::uintptr_t>(p) % 64; p < end; p += 64)
          asm volatile("prefetcht0 (%0)" : : "r"(p));
#else
        (void)a, (void)k, (void)n;
#endif
      }
      /// Prefetch the state of quadrature point @p at (cell batch times nq
      /// plus point; the arrays are in that order, so a point a few ahead of
      /// the current one may lie in the next cell batch).
      void
      prefetch_state(std::size_t at) const
      {
        if (at >= n_points)
          return;
        prefetch(ee, 6 * at * W, 6 * W);
        if (plastic)
          prefetch(ep, 6 * at * W, 6 * W);
        if (n_mech)
          {
            prefetch(zk, at * n_mech * W, n_mech * W);
            prefetch(zm, 5 * at * n_mech * W, 5 * n_mech * W);
          }
      }

      void
      tabulate_prestress(const InelasticModel &model)
      {
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(this->matrix_free);
        for (unsigned cell = 0; cell < this->matrix_free.n_cell_batches(); ++cell)
          {
            phi.reinit(cell);
            for (unsigned q = 0; q < nq; ++q)
              for (unsigned l = 0; l < W; ++l)
                {
                  Point<3> x;
                  for (unsigned d = 0; d < 3; ++d)
                    x[d] = phi.quadrature_point(q)[d][l];
                  const SymmetricTensor<2, 3> s0 =
                    model.prestress ? model.prestress(x) : SymmetricTensor<2, 3>();
                  if (l < this->matrix_free.n_active_entries_per_cell_batch(cell) &&
                      yield_function(law, s0) > 0)
                    ++energies.prestress_outside;
                  VA *dst = &sigma0[(std::size_t(cell) * nq + q) * (iso ? 1 : 6)];
                  if (iso)
                    dst[0][l] = trace(s0) / 3;
                  else
                    for (unsigned c = 0; c < 6; ++c)
                      dst[c][l] = s0.access_raw_entry(c);
                }
          }
      }

      Tensor2
      prestress_at(std::size_t at) const
      {
        Tensor2 s0;
        if (iso)
          for (unsigned d = 0; d < 3; ++d)
            s0[d][d] = sigma0[at];
        else
          for (unsigned c = 0; c < 6; ++c)
            s0.access_raw_entry(c) = sigma0[6 * at + c];
        return s0;
      }

      /// Per-step coefficients of the memory update.
      void
      prepare(double dt) const
      {
        keep_k = 1;
        keep_m = 1;
        for (unsigned l = 0; l < n_mech; ++l)
          {
            h[l]  = 0.5 * bulk.omega[l] * dt;
            bk[l] = h[l] * bulk.Y[l] / (1 + h[l]);
            bm[l] = h[l] * shear.Y[l] / (1 + h[l]);
            keep_k -= bk[l];
            keep_m -= bm[l];
          }
        viscous_share    = plastic ? law.viscous_share(dt) : 1.0;
        energies.yielded = 0;
        energies.stored  = 0;
        ++steps_done;
      }

      /// Sum of the lanes that hold cells.
      static double
      lane_sum(const VA &x, unsigned n_lanes)
      {
        double s = 0;
        for (unsigned l = 0; l < n_lanes; ++l)
          s += x[l];
        return s;
      }

      /// The wave stress of the previous step, from its elastic strain and
      /// memory variables @p zk0, @p zm0.
      Tensor2
      previous_stress(const VA &kU, const VA &mU, const Tensor2 &e_prev, const VA *zk0,
                      const Tensor2 *zm0) const
      {
        Tensor2 s  = (2.0 * mU) * deviatoric_part(e_prev);
        VA      pk = kU * trace(e_prev);
        for (unsigned l = 0; l < n_mech; ++l)
          {
            pk -= zk0[l];
            s -= 2.0 * zm0[l];
          }
        for (unsigned d = 0; d < 3; ++d)
          s[d][d] += pk;
        return s;
      }

      /// Return mapping of prestress + s with the effective moduli (kE, mE),
      /// where the trial is outside the elastic domain in some lane: updates
      /// s, the elastic strain e and the plastic strain e_p, sets the
      /// dissipation (sigma_n + sigma_{n-1}) / 2 : d eps_p and the prestress
      /// work in @p d_pl and @p w_pre (per unit volume), and returns whether
      /// some lane yielded (else nothing changes). @p e_prev gives the
      /// previous elastic strain (loaded only when needed).
      template <typename PreviousStrain>
      bool
      plastic_correction(const FEEvaluation<3, degree, degree + 1, 3, double, VA> &phi,
                         unsigned q, unsigned lanes, std::size_t at, const VA &kU, const VA &mU,
                         const VA &kE, const VA &mE, const PreviousStrain &e_prev,
                         const VA *zk0, const Tensor2 *zm0, Tensor2 &s, Tensor2 &e,
                         Tensor2 &e_p, VA &d_pl, VA &w_pre) const
      {
        const Tensor2 s0    = prestress_at(at);
        Tensor2       sigma = s + s0;
        const VA      f     = yield_function(law, sigma);
        unsigned      n_out = 0;
        for (unsigned l = 0; l < lanes; ++l)
          n_out += f[l] > 0;
        if (n_out == 0)
          return false;
        energies.yielded += n_out;
        const Tensor2 trial = sigma;
        Tensor2       dep   = return_map(law, kE, mE, sigma);
        check_on_yield_surface(phi, q, lanes, sigma);
        // Duvaut-Lions: the step takes the share dt / (dt + tau) of the return.
        relax_overstress(trial, viscous_share, sigma, dep);
        const Tensor2 s_prev = previous_stress(kU, mU, e_prev(), zk0, zm0);
        d_pl  = (0.5 * (sigma + s_prev + s0)) * dep; // (sigma_n + sigma_{n-1}) / 2 : d eps_p
        w_pre = s0 * dep;
        s     = sigma - s0;
        e -= dep;
        e_p += dep;
        return true;
      }

      /// The returned stress (the projection, for the viscoplastic law) must
      /// lie on or inside the yield surface: the first lane that does not is
      /// recorded as the failure (step and place).
      void
      check_on_yield_surface(const FEEvaluation<3, degree, degree + 1, 3, double, VA> &phi,
                             unsigned q, unsigned lanes, const Tensor2 &sigma) const
      {
        const VA after = yield_function(law, sigma);
        for (unsigned l = 0; l < lanes; ++l)
          {
            const double scale = law.xi_c + std::abs(trace(sigma)[l]) + 1e-300;
            if (!(after[l] <= 1e-8 * scale) && !energies.failed)
              {
                energies.failed        = true;
                energies.failure_value = after[l];
                energies.failure_step  = steps_done;
                for (unsigned d = 0; d < 3; ++d)
                  energies.failure_point[d] = phi.quadrature_point(q)[d][l];
              }
          }
      }

      /// psi(eps_e, zeta) per unit volume: 1/2 kU tr^2 - sum zk tr + sum
      /// zk^2 / (2 Yk kU) + mU e:e - 2 sum zm:e + sum zm:zm / (Ym mU).
      VA
      free_energy(const VA &kU, const VA &mU, const Tensor2 &e, const VA *zk1,
                  const Tensor2 *zm1) const
      {
        const VA      tr  = trace(e);
        const Tensor2 dev = deviatoric_part(e);
        VA            psi = 0.5 * kU * tr * tr + mU * (dev * dev);
        for (unsigned l = 0; l < n_mech; ++l)
          {
            psi -= zk1[l] * tr + 2.0 * (zm1[l] * dev);
            if (bulk.Y[l] > 0)
              psi += zk1[l] * zk1[l] / ((2 * bulk.Y[l]) * kU);
            if (shear.Y[l] > 0)
              psi += (zm1[l] * zm1[l]) / (shear.Y[l] * mU);
          }
        return psi;
      }

      /// The step's stress at each point; with @p commit its state (elastic
      /// and plastic strain, memory variables) stored for the next step.
      template <bool commit>
      void
      local_apply_inelastic(const MatrixFree<3, double, VA> &           data,
                            VectorType &                                dst,
                            const VectorType &                          src,
                            const std::pair<unsigned int, unsigned int> &range) const
      {
        FEEvaluation<3, degree, degree + 1, 3, double, VA> phi(data);
        VA      Ak[max_mechanisms], Zk[max_mechanisms];
        Tensor2 Am[max_mechanisms], Zm[max_mechanisms];
        for (unsigned cell = range.first; cell < range.second; ++cell)
          {
            phi.reinit(cell);
            phi.gather_evaluate(src, EvaluationFlags::gradients);
            const unsigned lanes = data.n_active_entries_per_cell_batch(cell);
            const VA *     lam   = &this->lambda(cell, 0);
            const VA *     shm   = &this->mu(cell, 0);
            VA             d_att = VA(), d_pl = VA(), w_pre = VA(), stored = VA();
            for (unsigned q = 0; q < nq; ++q)
              {
                const std::size_t at = std::size_t(cell) * nq + q;
                prefetch_state(at + prefetch_ahead);
                const VA          kU = lam[q] + (2.0 / 3.0) * shm[q], mU = shm[q];
                const VA          JxW = phi.JxW(q);
                Tensor2           e   = phi.get_symmetric_gradient(q);
                Tensor2           ep0;
                if (plastic)
                  {
                    ep0 = load_sym(ep, 6 * at);
                    e -= ep0;
                  }
                // The previous elastic strain: needed by the memory update,
                // and by the plastic dissipation only where a lane yields.
                Tensor2 e_prev;
                if (n_mech)
                  e_prev = load_sym(ee, 6 * at);
                auto previous = [&]() { return n_mech ? e_prev : load_sym(ee, 6 * at); };
                // The offsets A_l of the memory variables, and the trial wave
                // stress s = kE tr(e) I + 2 mE dev(e) - sum_l (A_k,l I + 2 A_m,l).
                VA      A_k = VA();
                Tensor2 A_m;
                if (n_mech)
                  {
                    const VA      tr_prev  = trace(e_prev);
                    const Tensor2 dev_prev = deviatoric_part(e_prev);
                    for (unsigned l = 0; l < n_mech; ++l)
                      {
                        const double g = 1 / (1 + h[l]);
                        Zk[l]          = load_lanes<VA>(&zk[(at * n_mech + l) * W]);
                        Zm[l]          = load_dev(zm, 5 * (at * n_mech + l));
                        Ak[l] = g * ((1 - h[l]) * Zk[l] + (h[l] * bulk.Y[l]) * kU * tr_prev);
                        Am[l] = g * ((1 - h[l]) * Zm[l] + ((h[l] * shear.Y[l]) * mU) * dev_prev);
                        A_k += Ak[l];
                        A_m += Am[l];
                      }
                  }
                const VA kE = keep_k * kU, mE = keep_m * mU;
                Tensor2  s  = (2.0 * mE) * deviatoric_part(e) - 2.0 * A_m;
                {
                  const VA p = kE * trace(e) - A_k;
                  for (unsigned d = 0; d < 3; ++d)
                    s[d][d] += p;
                }
                if (plastic)
                  {
                    VA dq = VA(), wq = VA();
                    if (plastic_correction(phi, q, lanes, at, kU, mU, kE, mE, previous, Zk, Zm,
                                           s, e, ep0, dq, wq))
                      {
                        if constexpr (commit)
                          store_sym(ep, 6 * at, ep0);
                        d_pl += JxW * dq;
                        w_pre += JxW * wq;
                      }
                  }
                // Memory variables from the final elastic strain, and their
                // dissipation |d zeta|^2 / (2 h Y M_U) (shear: 2 |d zeta|^2).
                if (n_mech)
                  {
                    const VA      tr  = trace(e);
                    const Tensor2 dev = deviatoric_part(e);
                    VA            dq  = VA();
                    for (unsigned l = 0; l < n_mech; ++l)
                      {
                        const VA zn = Ak[l] + bk[l] * kU * tr;
                        if (bulk.Y[l] > 0)
                          dq += (zn - Zk[l]) * (zn - Zk[l]) / ((2 * h[l] * bulk.Y[l]) * kU);
                        Zk[l] = zn;
                        if constexpr (commit)
                          store_lanes(&zk[(at * n_mech + l) * W], zn);
                        const Tensor2 zmn = Am[l] + (bm[l] * mU) * dev;
                        const Tensor2 dz  = zmn - Zm[l];
                        if (shear.Y[l] > 0)
                          dq += (dz * dz) / ((h[l] * shear.Y[l]) * mU);
                        Zm[l] = zmn;
                        if constexpr (commit)
                          store_dev(zm, 5 * (at * n_mech + l), zmn);
                      }
                    d_att += JxW * dq;
                  }
                if (want_stored)
                  stored += JxW * free_energy(kU, mU, e, Zk, Zm);
                if constexpr (commit)
                  store_sym(ee, 6 * at, e);
                phi.submit_symmetric_gradient(s, q);
              }
            energies.attenuation += lane_sum(d_att, lanes);
            energies.plastic += lane_sum(d_pl, lanes);
            energies.prestress_work += lane_sum(w_pre, lanes);
            energies.stored += lane_sum(stored, lanes);
            phi.integrate_scatter(EvaluationFlags::gradients, dst);
          }
      }

      const bool           plastic;
      const unsigned       n_mech;
      std::size_t          n_points = 0; ///< cell batches times nq
      /// How many points ahead the state is prefetched (measured: 4 makes
      /// the constant-Q step about 8 % faster, doc/wave.md "Performance").
      static constexpr unsigned prefetch_ahead = 4;

      bool                 iso = true;
      DruckerPrager        law;
      RelaxationMechanisms bulk, shear;
      mutable double       h[max_mechanisms] = {}, bk[max_mechanisms] = {}, bm[max_mechanisms] = {};
      mutable double       keep_k = 1, keep_m = 1;
      mutable double       viscous_share = 1; ///< dt / (dt + tau) of this step
      mutable bool         want_stored = false;
      mutable unsigned long steps_done = 0;
      mutable EnergyTally  energies;
      /// State at the quadrature points, (cell batch, point[, mechanism],
      /// entry, lane) major, stored as S.
      mutable AlignedVector<S> ee, ep, zk, zm;
      AlignedVector<VA>        sigma0; ///< prestress: mean stress, or 6 entries
    };
  } // namespace

  std::unique_ptr<ElasticOperator>
  make_elastic_operator(unsigned                          degree,
                        const Mapping<3> &                mapping,
                        const DoFHandler<3> &             dof_handler,
                        const AffineConstraints<double> & constraints,
                        const MaterialFunction &          material,
                        const InelasticModel &            model)
  {
    if (model.attenuation() && (model.bulk->omega != model.shear->omega))
      throw std::invalid_argument("cocoa::wave: bulk and shear mechanisms must share "
                                  "their relaxation frequencies");
    const bool inelastic = model.attenuation() || model.plasticity;
    auto make = [&](auto tag) -> std::unique_ptr<ElasticOperator> {
      constexpr int k = decltype(tag)::value;
      if (inelastic && model.single_precision_state)
        return std::make_unique<InelasticOperatorImpl<k, float>>(mapping, dof_handler,
                                                                 constraints, material, model);
      if (inelastic)
        return std::make_unique<InelasticOperatorImpl<k, double>>(mapping, dof_handler,
                                                                  constraints, material, model);
      return std::make_unique<ElasticOperatorImpl<k>>(mapping, dof_handler, constraints,
                                                      material);
    };
    switch (degree)
      {
        case 1:
          return make(std::integral_constant<int, 1>());
        case 2:
          return make(std::integral_constant<int, 2>());
        case 3:
          return make(std::integral_constant<int, 3>());
        case 4:
          return make(std::integral_constant<int, 4>());
        default:
          throw std::invalid_argument("cocoa::wave: degree must be 1 to 4");
      }
  }
} // namespace cocoa::wave
