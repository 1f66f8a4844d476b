// The tabulated source time function (Wave/Source/Time function = table,
// issue 17 item 3). The prescribed Hertz traction, written as a force table
// and read back, reproduces the analytic-source run on the small mesh of
// tests/wave/prm/small.prm to a tolerance set by the table's interpolation
// error; the momentum the body receives equals the table's integral.
//
// Tolerance. The table's nodes F_i = P s(t_i) (s the Hertz pulse of unit
// impulse) are joined linearly; the applied force differs from the
// analytic one by dF = F_table - F, whose L1 norm e1 = int |dF| dt / P is
// second order in the node spacing h (about (pi h / T)^2 / 12 for a pulse
// of length T). The body is linear (elastic run), so the velocity field
// differs by the response to dF. The pulse is short against the periods the
// mesh carries (T = 0.19 s, 30 m elements of degree 2 for v_s = 60 m/s), so
// the response to a force history is set by its impulse distribution over
// times short against those periods; |dv| / max |v| <= e1 when dF is one-signed
// and at most 2 e1 otherwise (the response to each part bounded by the
// response to an impulse of its size). The test asserts 2 e1, and that the
// error falls as h^2 (a table with half the nodes: 2.5 to 6 times larger).
#include "wave/source_force_table.h"
#include "wave/source_time_function.h"
#include "wave/wave_solver.h"
#include "wave_test_settings.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

using namespace cocoa::wave;

namespace
{
  const double momentum = 3.63e6; // [kg m/s] the System's design momentum

  /// The small mesh of tests/wave/prm/small.prm, the Hertz pulse, elastic.
  WaveSettings
  small_settings()
  {
    WaveSettings s         = small_ball_settings();
    s.source.time_function = "hertz";
    s.source.momentum      = momentum;
    s.end_time             = 0.6;
    return s;
  }

  /// E / (1 - nu^2) of the settings' wave speeds (the solver's Hertz modulus).
  double
  plane_modulus(const WaveSettings &s)
  {
    const double rho = s.material.density, vp = s.material.p_speed, vs = s.material.s_speed;
    const double mu = rho * vs * vs, lambda = rho * vp * vp - 2 * mu;
    const double E  = mu * (3 * lambda + 2 * mu) / (lambda + mu);
    const double nu = lambda / (2 * (lambda + mu));
    return E / (1 - nu * nu);
  }

  /// The pulse at @p n + 1 equally spaced nodes over its length, written to
  /// a CSV with a comment line and read back; its L1 interpolation error
  /// (relative to the momentum) in @p e1.
  ForceTable
  hertz_table(const HertzPulse &z, unsigned n, const std::string &file, double &e1)
  {
    const double T = z.end_time(), h = T / n;
    FILE        *f = std::fopen(file.c_str(), "w");
    std::fprintf(f, "# the Hertz pulse of test_source_table\ntime_s,force_N\n");
    for (unsigned i = 0; i <= n; ++i)
      std::fprintf(f, "%.17g,%.17g\n", i * h, momentum * z.rate(i * h));
    std::fclose(f);
    const ForceTable table = read_force_table(file);
    e1                     = 0;
    const unsigned sub     = 200;
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < sub; ++j)
        {
          const double a = (j + 0.5) / sub, t = (i + a) * h;
          const double lin = (1 - a) * table.forces[i] + a * table.forces[i + 1];
          e1 += std::abs(lin - momentum * z.rate(t)) * h / sub;
        }
    e1 /= momentum;
    return table;
  }

  struct Record
  {
    std::vector<std::vector<double>> v; ///< velocity (local part) every 10 steps
    RunSummary                       summary;
  };

  Record
  run(const WaveSettings &s, const std::string &dir)
  {
    WaveSolver solver(s, MPI_COMM_WORLD, dir, false);
    solver.setup();
    Record rec;
    solver.set_observer(
      [&](const StepInfo &) {
        const auto         &v = solver.velocity();
        std::vector<double> local(v.locally_owned_size());
        for (unsigned i = 0; i < local.size(); ++i)
          local[i] = v.local_element(i);
        rec.v.push_back(std::move(local));
      },
      10);
    rec.summary = solver.run(nullptr);
    return rec;
  }

  /// max |a - b| / max |b| over the records and all ranks.
  double
  relative_difference(const Record &a, const Record &b)
  {
    double d = 0, m = 0;
    EXPECT_EQ(a.v.size(), b.v.size());
    for (unsigned k = 0; k < std::min(a.v.size(), b.v.size()); ++k)
      for (unsigned i = 0; i < a.v[k].size(); ++i)
        {
          d = std::max(d, std::abs(a.v[k][i] - b.v[k][i]));
          m = std::max(m, std::abs(b.v[k][i]));
        }
    d = dealii::Utilities::MPI::max(d, MPI_COMM_WORLD);
    m = dealii::Utilities::MPI::max(m, MPI_COMM_WORLD);
    return d / m;
  }

  double
  along(const Vec3 &x, const WaveSettings &s)
  {
    double a = 0;
    for (unsigned d = 0; d < 3; ++d)
      a -= x[d] * s.impact_direction[d];
    return a;
  }
} // namespace

TEST(SourceTable, HertzAsTableReproducesTheAnalyticRun)
{
  const bool         root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const WaveSettings s    = small_settings();
  const HertzPulse   z(s.source.projectile_mass, s.source.projectile_speed,
                       s.source.projectile_radius, plane_modulus(s));
  const Record       analytic = run(s, "source_table_mesh");

  std::vector<double> errors, bounds;
  for (unsigned n : {40u, 20u})
    {
      double            e1   = 0;
      WaveSettings      t    = s;
      const std::string file = "source_table_hertz_" + std::to_string(n) + ".csv";
      t.source.time_function = "table";
      t.source.force_table   = hertz_table(z, n, file, e1);
      t.source.momentum      = force_table_impulse(t.source.force_table);
      const Record tabled    = run(t, "source_table_mesh");
      const double diff      = relative_difference(tabled, analytic);
      // The momentum the body received (sum M v after the pulse) against the
      // table's integral, and the applied impulse.
      const double I = force_table_impulse(t.source.force_table);
      const double p = along(tabled.summary.momentum, t);
      if (root)
        std::cout << n + 1 << " nodes: interpolation error e1 = " << e1 << ", velocity difference "
                  << diff << " of the peak (bound 2 e1 = " << 2 * e1 << "); table integral " << I
                  << " N s = " << I / momentum << " P; momentum after the pulse " << p << " (error "
                  << p / I - 1 << "), applied impulse " << along(tabled.summary.impulse, t)
                  << std::endl;
      EXPECT_LT(diff, 2 * e1) << n;
      EXPECT_NEAR(p / I, 1.0, 1e-3) << n;
      EXPECT_NEAR(along(tabled.summary.impulse, t) / I, 1.0, 1e-10) << n;
      errors.push_back(diff);
      bounds.push_back(e1);
    }
  // Second order in the node spacing: half the nodes, 4 times the error.
  EXPECT_GT(errors[1] / errors[0], 2.5);
  EXPECT_LT(errors[1] / errors[0], 6.0);
}
