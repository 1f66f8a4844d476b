#include "wave/point_evaluator.h"

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>

#include <limits>

namespace cocoa::wave
{
  using namespace dealii;

  PointEvaluator::PointEvaluator(const Mapping<3> &               mapping,
                                 const DoFHandler<3> &            dof_handler,
                                 const AffineConstraints<double> &constraints,
                                 const std::vector<Point<3>> &    points,
                                 double                           tolerance)
  {
    MPI_Comm comm = dof_handler.get_communicator();
    // Bounding boxes of the locally owned cells from the mapping's support
    // points (curved faces may bulge well past the vertices), enlarged a
    // little.
    std::vector<typename DoFHandler<3>::active_cell_iterator> cells;
    std::vector<std::pair<Point<3>, Point<3>>>                boxes;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto   box = mapping.get_bounding_box(cell);
          Point<3>     lo = box.get_boundary_points().first, hi = box.get_boundary_points().second;
          const double pad = 0.05 * cell->diameter();
          for (unsigned d = 0; d < 3; ++d)
            {
              lo[d] -= pad;
              hi[d] += pad;
            }
          cells.push_back(cell);
          boxes.emplace_back(lo, hi);
        }

    const MappingQ<3>   linear(1);
    const unsigned      n = points.size();
    std::vector<double> best_distance(n, std::numeric_limits<double>::max());
    std::vector<int>    best_cell(n, -1);
    std::vector<Point<3>> best_ref(n);
    for (unsigned i = 0; i < n; ++i)
      for (unsigned c = 0; c < cells.size(); ++c)
        {
          const auto &b = boxes[c];
          bool        inside = true;
          for (unsigned d = 0; d < 3; ++d)
            inside = inside && points[i][d] >= b.first[d] && points[i][d] <= b.second[d];
          if (!inside)
            continue;
          try
            {
              Point<3> ref;
              try
                {
                  ref = mapping.transform_real_to_unit_cell(cells[c], points[i]);
                }
              catch (const typename Mapping<3>::ExcTransformationFailed &)
                {
                  // Newton on the curved mapping can fail for points just
                  // outside the cell; the trilinear map gives a fair guess.
                  ref = linear.transform_real_to_unit_cell(cells[c], points[i]);
                }
              const double dist = GeometryInfo<3>::distance_to_unit_cell(ref);
              if (dist < best_distance[i])
                {
                  best_distance[i] = dist;
                  best_cell[i]     = c;
                  best_ref[i]      = ref;
                }
            }
          catch (const typename Mapping<3>::ExcTransformationFailed &)
            {}
        }

    // Owner: the rank with the smallest distance (the lowest rank on ties).
    struct DoubleInt
    {
      double d;
      int    r;
    };
    const int              rank = Utilities::MPI::this_mpi_process(comm);
    std::vector<DoubleInt> mine(n), owner(n);
    for (unsigned i = 0; i < n; ++i)
      {
        // Quantise so that round-off in the inverse mapping does not decide
        // ownership differently for different partitions.
        const double q = best_distance[i] < 1e-8 ? 0.0 : best_distance[i];
        mine[i]        = {q, rank};
      }
    MPI_Allreduce(mine.data(), owner.data(), n, MPI_DOUBLE_INT, MPI_MINLOC, comm);

    found_flags.assign(n, 0);
    distances.resize(n);
    for (unsigned i = 0; i < n; ++i)
      distances[i] = owner[i].d;
    for (unsigned i = 0; i < n; ++i)
      {
        found_flags[i] = owner[i].d <= tolerance;
        if (!found_flags[i] || owner[i].r != rank)
          continue;
        const auto &cell = cells[best_cell[i]];
        const Point<3> ref = GeometryInfo<3>::project_to_unit_cell(best_ref[i]);
        const auto &fe     = dof_handler.get_fe();
        Quadrature<3> quad(std::vector<Point<3>>{ref}, std::vector<double>{1.0});
        FEValues<3>   fev(mapping, fe, quad, update_values);
        fev.reinit(cell);
        Stencil                              s;
        std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
        cell->get_dof_indices(cell_dofs);
        for (unsigned j = 0; j < fe.n_dofs_per_cell(); ++j)
          {
            const double        w = fev.shape_value(j, 0);
            const unsigned char c = fe.system_to_component_index(j).first;
            if (const auto *line = constraints.get_constraint_entries(cell_dofs[j]))
              {
                for (const auto &[k, ck] : *line)
                  {
                    s.dofs.push_back(k);
                    s.weights.push_back(w * ck);
                    s.components.push_back(c);
                  }
              }
            else if (!constraints.is_constrained(cell_dofs[j]))
              {
                s.dofs.push_back(cell_dofs[j]);
                s.weights.push_back(w);
                s.components.push_back(c);
              }
          }
        local_ids.push_back(i);
        stencils.push_back(std::move(s));
      }
  }

  unsigned
  PointEvaluator::n_missing() const
  {
    unsigned m = 0;
    for (char f : found_flags)
      m += !f;
    return m;
  }

  void
  PointEvaluator::evaluate(const VectorType &                  u,
                           std::vector<std::array<double, 3>> &out) const
  {
    const auto *layout = u.get_partitioner().get();
    if (layout != local_layout)
      {
        local_dofs.resize(stencils.size());
        for (unsigned i = 0; i < stencils.size(); ++i)
          {
            local_dofs[i].clear();
            for (const auto dof : stencils[i].dofs)
              local_dofs[i].push_back(layout->global_to_local(dof));
          }
        local_layout = layout;
      }
    out.resize(stencils.size());
    for (unsigned i = 0; i < stencils.size(); ++i)
      {
        std::array<double, 3> v   = {{0, 0, 0}};
        const auto &          s   = stencils[i];
        const unsigned       *dof = local_dofs[i].data();
        for (unsigned j = 0; j < s.dofs.size(); ++j)
          v[s.components[j]] += s.weights[j] * u.local_element(dof[j]);
        out[i] = v;
      }
  }

  void
  PointEvaluator::shape_weights(unsigned                     local_index,
                                const std::array<double, 3> &direction,
                                const VectorType &           layout,
                                std::vector<unsigned> &      dofs,
                                std::vector<double> &        weights) const
  {
    const auto &s = stencils[local_index];
    dofs.clear();
    weights.clear();
    for (unsigned j = 0; j < s.dofs.size(); ++j)
      {
        dofs.push_back(layout.get_partitioner()->global_to_local(s.dofs[j]));
        weights.push_back(s.weights[j] * direction[s.components[j]]);
      }
  }
} // namespace cocoa::wave
