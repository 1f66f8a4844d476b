// Throughput of the wave operator on the Dimorphos mesh: the stiffness
// operator alone (K u) and the full leapfrog step (K u fused with the vector
// updates), in dof-updates per second, for degrees 2, 3, 4; plus memory.
// The full step is timed for each rheology: elastic; constant Q (3
// mechanisms); elastoplastic about the lithostatic prestress with every
// point yielding (strains of 1e-3) and with none (strains of 1e-9); and
// elastoplastic with constant Q; each inelastic case also with the state
// stored in single precision; the elastic case again at the end.
//   mpirun -np N build/bin/cocoa-bench-wave [element size m] [out.csv] [degree] [cases]
// with cases a comma-separated list of elastic, q, q-single, p-yield,
// p-yield-single, p-none, p-none-single, pq, pq-single (default: all, and the
// elastic case again at the end). One line per degree and rheology is
// appended to the CSV.
#include "wave/elastic_operator.h"
#include "wave/mesh.h"
#include "wave/prestress.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

using namespace dealii;
using namespace cocoa::wave;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  MPI_Comm                         comm  = MPI_COMM_WORLD;
  const double                     h     = argc > 1 ? std::atof(argv[1]) : 6.0;
  const std::string                csv   = argc > 2 ? argv[2] : "wave_throughput.csv";
  const unsigned                   ranks = Utilities::MPI::n_mpi_processes(comm);
  const bool                       root  = Utilities::MPI::this_mpi_process(comm) == 0;
  std::vector<unsigned> degrees = {2, 3, 4};
  if (argc > 3)
    degrees = {unsigned(std::atoi(argv[3]))};
  // The cases to run, comma separated (default all, see below).
  std::vector<std::string> keys;
  if (argc > 4)
    {
      std::istringstream in(argv[4]);
      for (std::string key; std::getline(in, key, ',');)
        keys.push_back(key);
    }
  for (unsigned k : degrees)
    {
      WaveSettings s;
      s.mesh.type         = "gmsh ball";
      s.mesh.element_size = h;
      cocoa::wave::Triangulation tria(comm);
      make_mesh(s, tria, "bench_mesh", false);
      FESystem<3>   fe(FE_Q<3>(QGaussLobatto<1>(k + 1)), 3);
      MappingQ<3>   mapping(k);
      DoFHandler<3> dof(tria);
      dof.distribute_dofs(fe);
      AffineConstraints<double> constraints;
      constraints.close();
      const double rho = 1945, mu = rho * 60 * 60, lambda = rho * 100 * 100 - 2 * mu;
      const auto   material = [=](const Point<3> &) { return MaterialPoint{lambda, mu, rho}; };
      const auto   bulk  = fit_constant_q(10, 3, 0.5, 50);
      const auto   shear = fit_constant_q(10, 3, 0.5, 50);
      const auto   law   = DruckerPrager::from_mohr_coulomb(33, 0.5, 0, 0.5);
      SphereShape  sphere(84);
      const auto   pre = make_prestress({"lithostatic", 1}, sphere, rho, rho, 0, lambda, mu);
      InelasticModel q_model, p_model, pq_model;
      q_model.bulk = pq_model.bulk = &bulk;
      q_model.shear = pq_model.shear = &shear;
      p_model.plasticity = pq_model.plasticity = &law;
      p_model.prestress = pq_model.prestress = pre.stress;
      struct Case
      {
        const char *    key; ///< for the case list on the command line
        const char *    name;
        InelasticModel *model;
        double          amplitude;
      };
      InelasticModel q_single = q_model, p_single = p_model, pq_single = pq_model;
      q_single.single_precision_state = p_single.single_precision_state =
        pq_single.single_precision_state = true;
      InelasticModel elastic;
      // The elastic case again at the end shows how much the machine's
      // speed drifted during the series.
      const std::vector<Case> all = {
        {"elastic", "elastic", &elastic, 1e-3},
        {"q", "constant Q", &q_model, 1e-3},
        {"q-single", "constant Q, single-precision state", &q_single, 1e-3},
        {"p-yield", "elastoplastic, all yielding", &p_model, 1e-3},
        {"p-yield-single", "elastoplastic, all yielding, single", &p_single, 1e-3},
        {"p-none", "elastoplastic, none yielding", &p_model, 1e-12},
        {"p-none-single", "elastoplastic, none yielding, single", &p_single, 1e-12},
        {"pq", "elastoplastic + constant Q", &pq_model, 1e-3},
        {"pq-single", "elastoplastic + constant Q, single", &pq_single, 1e-3},
        {"elastic", "elastic (again)", &elastic, 1e-3}};
      std::vector<Case> cases;
      if (keys.empty())
        cases = all;
      else
        for (const std::string &key : keys)
          {
            // the first case of that key (the elastic one: its first entry)
            const auto it = std::find_if(all.begin(), all.end(),
                                         [&](const Case &c) { return key == c.key; });
            if (it == all.end())
              throw std::invalid_argument("cocoa-bench-wave: unknown case '" + key + "'");
            cases.push_back(*it);
          }
      const double n = dof.n_dofs();
      double       elastic_rate = 0;
      for (const Case &c : cases)
        {
          auto       op = make_elastic_operator(k, mapping, dof, constraints, material, *c.model);
          VectorType u, v, ku, minv;
          op->initialize_dof_vector(u);
          op->initialize_dof_vector(v);
          op->initialize_dof_vector(ku);
          op->compute_lumped_mass(minv);
          for (auto &x : minv)
            x = 1.0 / x;
          for (unsigned i = 0; i < u.locally_owned_size(); ++i)
            {
              u.local_element(i) = c.amplitude * std::sin(0.001 * i);
              v.local_element(i) = 100 * c.amplitude * std::cos(0.0013 * i);
            }
          // Warm up, then time enough repetitions for about a second each. A
          // time step of 1e-6 s keeps the strains growing, so that the
          // yielding points keep yielding.
          op->apply(ku, u);
          const unsigned reps = std::max(5.0, 2e8 / n);
          double         apply_rate = 0;
          if (c.model == &elastic)
            {
              MPI_Barrier(comm);
              Timer t_apply;
              for (unsigned r = 0; r < reps; ++r)
                op->apply(ku, u);
              MPI_Barrier(comm);
              t_apply.stop();
              apply_rate = reps * n / t_apply.wall_time();
            }
          op->leapfrog_step(u, v, ku, minv, 1e-6);
          MPI_Barrier(comm);
          Timer t_step;
          for (unsigned r = 0; r < reps; ++r)
            op->leapfrog_step(u, v, ku, minv, 1e-6);
          MPI_Barrier(comm);
          t_step.stop();
          const double step_rate = reps * n / t_step.wall_time();
          if (c.model == &elastic && elastic_rate == 0)
            elastic_rate = step_rate;
          // The cost relative to the elastic step: NaN until an elastic case has run.
          const double cost =
            elastic_rate > 0 ? elastic_rate / step_rate : std::numeric_limits<double>::quiet_NaN();
          const double yielded = Utilities::MPI::sum(double(op->tally().yielded), comm) /
                                 Utilities::MPI::sum(double(op->n_quadrature_points()), comm);
          const double mf_bytes  = Utilities::MPI::sum(double(op->memory_consumption()), comm);
          const double vec_bytes = Utilities::MPI::sum(4.0 * u.memory_consumption(), comm);
          struct rusage ru;
          getrusage(RUSAGE_SELF, &ru);
          const double rss = Utilities::MPI::sum(double(ru.ru_maxrss) * 1024.0, comm);
          if (root)
            {
              std::cout << "degree " << k << ", " << c.name << ": " << n << " dofs on "
                        << tria.n_global_active_cells() << " cells, " << ranks
                        << " ranks, SIMD width " << op->simd_width();
              if (apply_rate > 0)
                std::cout << ": K u " << apply_rate / 1e6 << " M dof/s ("
                          << apply_rate / ranks / 1e6 << " per core)";
              std::cout << ", full step " << step_rate / 1e6 << " M dof/s ("
                        << step_rate / ranks / 1e6 << " per core, cost " << cost
                        << " x elastic; yielded fraction "
                        << yielded << "), " << (mf_bytes + vec_bytes) / n
                        << " bytes/dof (operator + state + 4 vectors), peak RSS " << rss / n
                        << " bytes/dof" << std::endl;
              const bool    header = !std::ifstream(csv).good();
              std::ofstream out(csv, std::ios::app);
              if (header)
                out << "degree,rheology,ranks,simd_width,n_dofs,n_cells,operator_dofs_per_s,"
                       "operator_dofs_per_s_per_core,step_dofs_per_s,step_dofs_per_s_per_core,"
                       "cost_vs_elastic,yielded_fraction,bytes_per_dof,peak_rss_bytes_per_dof\n";
              // the name quoted: some hold commas
              out << k << ",\"" << c.name << "\"," << ranks << "," << op->simd_width() << "," << n
                  << "," << tria.n_global_active_cells() << "," << apply_rate << ","
                  << apply_rate / ranks << "," << step_rate << "," << step_rate / ranks << ","
                  << cost << "," << yielded << ","
                  << (mf_bytes + vec_bytes) / n << "," << rss / n << "\n";
            }
        }
    }
}
