#include "wave/snapshot_writer.h"

#include "common/output_directory.h"

#include <deal.II/base/index_set.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cocoa::wave
{
  using namespace dealii;

  namespace
  {
    /// v . x / |x|
    class RadialVelocity : public DataPostprocessorScalar<3>
    {
    public:
      RadialVelocity()
        : DataPostprocessorScalar<3>("radial_velocity", update_values | update_quadrature_points)
      {}
      void
      evaluate_vector_field(const DataPostprocessorInputs::Vector<3> &in,
                            std::vector<Vector<double>> &computed) const override
      {
        for (unsigned q = 0; q < in.solution_values.size(); ++q)
          {
            const Point<3> &x = in.evaluation_points[q];
            const double    r = x.norm();
            double          s = 0;
            for (unsigned d = 0; d < 3; ++d)
              s += in.solution_values[q][d] * (r > 0 ? x[d] / r : 0.0);
            computed[q](0) = s;
          }
      }
    };
  } // namespace

  SnapshotWriter::SnapshotWriter(const Mapping<3> &               mapping,
                                 const DoFHandler<3> &            dof_handler,
                                 const AffineConstraints<double> &constraints,
                                 const std::string &              directory,
                                 unsigned                         subdivisions)
    : mapping(mapping)
    , dof_handler(dof_handler)
    , constraints(constraints)
    , directory(directory)
    , subdivisions(subdivisions)
  {
    if (Utilities::MPI::this_mpi_process(dof_handler.get_communicator()) == 0)
      std::filesystem::create_directories(directory);
    MPI_Barrier(dof_handler.get_communicator());
  }

  void
  SnapshotWriter::resume_after(const std::vector<double> &times)
  {
    records.clear();
    char stem[64];
    for (double t : times)
      {
        std::snprintf(stem, sizeof stem, "snapshot_%04zu.pvtu", records.size());
        records.emplace_back(t, stem);
      }
  }

  void
  SnapshotWriter::write(double t, const VectorType &u, const VectorType &v)
  {
    MPI_Comm       comm = dof_handler.get_communicator();
    const unsigned rank = Utilities::MPI::this_mpi_process(comm);
    const unsigned size = Utilities::MPI::n_mpi_processes(comm);
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    auto ghosted = [&](const VectorType &x) {
      VectorType g(dof_handler.locally_owned_dofs(), relevant, comm);
      g.copy_locally_owned_data_from(x);
      constraints.distribute(g);
      g.update_ghost_values();
      return g;
    };
    const VectorType gu = ghosted(u), gv = ghosted(v);
    DataOut<3>       out;
    out.attach_dof_handler(dof_handler);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      vec(3, DataComponentInterpretation::component_is_part_of_vector);
    out.add_data_vector(gu, std::vector<std::string>(3, "displacement"),
                        DataOut<3>::type_dof_data, vec);
    out.add_data_vector(gv, std::vector<std::string>(3, "velocity"),
                        DataOut<3>::type_dof_data, vec);
    RadialVelocity radial;
    out.add_data_vector(gv, radial);
    out.build_patches(mapping, subdivisions, DataOut<3>::curved_inner_cells);
    DataOutBase::VtkFlags flags;
    flags.time = t;
    out.set_flags(flags);

    char stem[64];
    std::snprintf(stem, sizeof stem, "snapshot_%04zu", records.size());
    auto piece = [&](unsigned r) {
      return std::string(stem) + "." + std::to_string(r) + ".vtu";
    };
    {
      AtomicFile    f(directory + "/" + piece(rank));
      std::ofstream os(f.temp());
      out.write_vtu(os);
      os.close();
      f.commit();
    }
    MPI_Barrier(comm);
    const std::string pvtu = std::string(stem) + ".pvtu";
    records.emplace_back(t, pvtu);
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned r = 0; r < size; ++r)
          pieces.push_back(piece(r));
        {
          AtomicFile    f(directory + "/" + pvtu);
          std::ofstream os(f.temp());
          out.write_pvtu_record(os, pieces);
          os.close();
          f.commit();
        }
        AtomicFile    f(directory + "/snapshots.pvd");
        std::ofstream os(f.temp());
        DataOutBase::write_pvd_record(os, records);
        os.close();
        f.commit();
      }
  }
} // namespace cocoa::wave
