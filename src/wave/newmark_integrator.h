// Implicit time stepping: Newmark's average-acceleration scheme
// (beta = 1/4, gamma = 1/2, unconditionally stable, energy-conserving for the
// undamped elastic system), each step solving (M + beta dt^2 K) a = f - K u*
// by CG preconditioned with algebraic multigrid on an assembled matrix, with
// PETSc (hypre BoomerAMG) or Trilinos (ML or MueLu) as the backend.
//
// K is assembled with the same Gauss-Lobatto quadrature as the matrix-free
// operator, and M is the same lumped mass, so the explicit and implicit
// schemes discretize space identically. Elastic only (no attenuation).
#pragma once

#include "wave/elastic_operator.h"
#include "wave/source_load.h"
#include "wave/source_time_function.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <functional>
#include <memory>
#include <string>

namespace cocoa::wave
{
  struct NewmarkSettings
  {
    std::string backend        = "Trilinos"; ///< "PETSc" or "Trilinos"
    std::string preconditioner = "AMG";      ///< Trilinos: "ML" or "MueLu"; PETSc: BoomerAMG
    double      tolerance      = 1e-10;      ///< relative residual of CG
  };

  /// What the integrator needs: the discretization, the lumped mass, the
  /// source (load and time function, or none), the step and the end time.
  struct NewmarkProblem
  {
    const dealii::Mapping<3> &               mapping;
    const dealii::DoFHandler<3> &            dof_handler;
    const dealii::AffineConstraints<double> &constraints;
    const MaterialFunction &                 material;
    const ElasticOperator &                  op;
    const VectorType &                       lumped_mass;
    const SpatialLoad *                      load;          ///< may be null
    const SourceTimeFunction *               time_function; ///< may be null
    double                                   momentum;
    double                                   dt, end_time;
  };

  /// Newmark's average-acceleration scheme, one step at a time (the
  /// stepper of the implicit scheme under the common time loop): u and v
  /// are the caller's, advanced in place; the acceleration is held here.
  class NewmarkIntegrator
  {
  public:
    /// Assemble M + beta dt^2 K and set up its preconditioner; a is the
    /// consistent initial acceleration M^-1 (f_0 - K u) of the current u.
    NewmarkIntegrator(const NewmarkProblem &problem, const NewmarkSettings &settings,
                      VectorType &u, VectorType &v, bool verbose);
    ~NewmarkIntegrator();

    /// From t_{n+1} - dt to @p t_next = t_{n+1}: u, v and a at t_{n+1}.
    /// Returns the energy 1/2 v M v + 1/2 u K u there [J].
    double
    step(double t_next);

    /// a at the current step (a restart sets the one its checkpoint holds).
    VectorType &
    acceleration();
    const VectorType &
    acceleration() const;

    /// CG iterations in all steps so far.
    unsigned long
    cg_iterations() const;

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace cocoa::wave
