// ParaView snapshots of the wave field: one .vtu per rank and a .pvtu per
// time, listed in snapshots.pvd, each written under a temporary name and
// renamed when complete.
#pragma once

#include "wave/elastic_operator.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <string>
#include <utility>
#include <vector>

namespace cocoa::wave
{
  class SnapshotWriter
  {
  public:
    SnapshotWriter(const dealii::Mapping<3> &               mapping,
                   const dealii::DoFHandler<3> &            dof_handler,
                   const dealii::AffineConstraints<double> &constraints,
                   const std::string &                      directory,
                   unsigned                                 subdivisions);

    /// Write displacement, velocity and radial velocity at time @p t.
    void
    write(double t, const VectorType &u, const VectorType &v);

    /// A resumed run: the snapshots of these times were written before
    /// (snapshot_0000 ... in order), the next one follows them.
    void
    resume_after(const std::vector<double> &times);

    const std::vector<std::pair<double, std::string>> &
    written() const
    {
      return records;
    }

  private:
    const dealii::Mapping<3> &               mapping;
    const dealii::DoFHandler<3> &            dof_handler;
    const dealii::AffineConstraints<double> &constraints;
    std::string                              directory;
    unsigned                                 subdivisions;
    std::vector<std::pair<double, std::string>> records;
  };
} // namespace cocoa::wave
