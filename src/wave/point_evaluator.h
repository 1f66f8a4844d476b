// Evaluation of the displacement-like FE fields at arbitrary points
// (receivers, cross-sections, point forces), parallel: each point belongs to
// exactly one rank, chosen the same way for any number of ranks up to ties.
#pragma once

#include "wave/elastic_operator.h"

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <array>
#include <vector>

namespace cocoa::wave
{
  class PointEvaluator
  {
  public:
    /// Locate @p points in the locally owned cells. Points further than
    /// @p tolerance (in reference-cell units) from every cell are "missing".
    /// Constrained dofs (hanging nodes, Dirichlet) are expressed through
    /// @p constraints, so evaluation needs no distribute() of the vector.
    PointEvaluator(const dealii::Mapping<3> &               mapping,
                   const dealii::DoFHandler<3> &            dof_handler,
                   const dealii::AffineConstraints<double> &constraints,
                   const std::vector<dealii::Point<3>> &    points,
                   double                                   tolerance = 1e-3);

    /// Global indices of the points this rank evaluates.
    const std::vector<unsigned> &
    local_points() const
    {
      return local_ids;
    }
    /// Whether point i was found on some rank (same answer on every rank).
    bool
    found(unsigned i) const
    {
      return found_flags[i];
    }
    unsigned
    n_missing() const;
    /// Distance of point i from the nearest cell, in reference-cell units
    /// (0 inside; huge if no cell's bounding box holds it).
    double
    distance(unsigned i) const
    {
      return distances[i];
    }

    /// Values of the vector field @p u (ghosted) at the local points, in the
    /// order of local_points().
    void
    evaluate(const VectorType &u, std::vector<std::array<double, 3>> &out) const;

    /// For the point force: the local dofs (MPI-local indices of @p layout)
    /// and weights phi_j(p) times the direction component, of local point i.
    void
    shape_weights(unsigned                   local_index,
                  const std::array<double, 3> &direction,
                  const VectorType &          layout,
                  std::vector<unsigned> &     dofs,
                  std::vector<double> &       weights) const;

  private:
    struct Stencil
    {
      std::vector<dealii::types::global_dof_index> dofs;
      std::vector<double>                          weights;
      std::vector<unsigned char>                   components;
    };
    std::vector<unsigned> local_ids;
    std::vector<Stencil>  stencils;
    /// The stencils' dofs as MPI-local indices of the vectors of
    /// @p local_layout (those evaluate() was last given; kept so that each
    /// evaluation is a plain gather, not a global-to-local search per dof).
    mutable const dealii::Utilities::MPI::Partitioner *local_layout = nullptr;
    mutable std::vector<std::vector<unsigned>>         local_dofs;
    std::vector<char>     found_flags;
    std::vector<double>   distances;
  };
} // namespace cocoa::wave
