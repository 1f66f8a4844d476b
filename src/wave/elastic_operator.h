// The matrix-free elastic operator: stiffness K u, the diagonal (lumped
// Gauss-Lobatto) mass, loads, and the fused leapfrog update.
//
// The implementation (elastic_operator.cc) is the only translation unit that
// instantiates deal.II's MatrixFree; it is compiled with explicit SIMD
// vectorization over cells (the Debian deal.II is built without), which is
// why no MatrixFree type appears in this header.
#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <deal.II/base/symmetric_tensor.h>

#include "wave/attenuation.h"
#include "wave/cell_records.h"
#include "wave/plasticity.h"

#include <functional>
#include <stdexcept>
#include <vector>
#include <memory>
#include <string>

namespace cocoa::wave
{
  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  /// Lame parameters and density at a point.
  struct MaterialPoint
  {
    double lambda, mu, rho;
  };
  using MaterialFunction = std::function<MaterialPoint(const dealii::Point<3> &)>;

  /// What makes the stress depend on the history: relaxation mechanisms
  /// (constant Q) and frictional plasticity about a prestress. Either, both
  /// or neither (then the operator is the elastic one).
  struct InelasticModel
  {
    const RelaxationMechanisms *bulk  = nullptr; ///< of the bulk modulus
    const RelaxationMechanisms *shear = nullptr; ///< of the shear modulus
    const DruckerPrager *       plasticity = nullptr;
    /// Stress of the body at rest [Pa], tension positive (plasticity only).
    std::function<dealii::SymmetricTensor<2, 3>(const dealii::Point<3> &)> prestress;
    bool isotropic_prestress = true; ///< prestress = -p I (stored as p)
    /// Store the quadrature-point state in single precision (arithmetic
    /// stays double): half the state's memory and traffic; the energy
    /// identity then holds to the float rounding of the state.
    bool single_precision_state = false;

    bool
    attenuation() const
    {
      return bulk && shear && !bulk->omega.empty();
    }
  };

  /// Energies of the inelastic operator on this rank, summed over the
  /// quadrature points (weights JxW) and, for the dissipation, over all
  /// steps so far [J]. With sigma = prestress + s (s the wave stress):
  ///  - attenuation: sum over steps of |d zeta|^2 / (dt omega Y M_U), the
  ///    exact dissipation of the trapezoidal memory update;
  ///  - plastic: sum of (sigma_n + sigma_{n-1}) / 2 : d eps_p (>= 0 to
  ///    O(dt), the dissipation the discrete scheme conserves exactly);
  ///  - prestress_work: sum of prestress : d eps_p (the work of the
  ///    self-gravity stresses on the plastic strain);
  ///  - stored: the free energy psi(eps_e, zeta) of the last step in which
  ///    it was requested (elastic strain energy plus the memory variables').
  struct EnergyTally
  {
    double        attenuation = 0, plastic = 0, prestress_work = 0, stored = 0;
    unsigned long yielded = 0; ///< quadrature points that yielded in the last step
    /// Quadrature points where the prestress lies outside the yield surface.
    unsigned long prestress_outside = 0;
    /// The first point where the plastic state was not finite or off the
    /// yield surface beyond tolerance, and the yield function there [Pa].
    bool             failed = false;
    dealii::Point<3> failure_point;
    double           failure_value = 0;
    unsigned long    failure_step  = 0; ///< leapfrog steps done, that one included
  };

  /// What ElasticOperator::save_state() gives (see there).
  struct InelasticState
  {
    /// This rank's dissipated energies: attenuation, plastic, prestress
    /// work [J] (additive over ranks).
    std::vector<double> sums;
    unsigned long       steps = 0; ///< leapfrog steps done (every rank's)
    CellRecords         cells;     ///< per cell: each array at each point
  };

  class ElasticOperator
  {
  public:
    virtual ~ElasticOperator() = default;

    /// Allocate a vector with the operator's layout (owned + ghost dofs).
    virtual void
    initialize_dof_vector(VectorType &v) const = 0;

    /// dst = K src (constrained rows and columns are left out).
    virtual void
    apply(VectorType &dst, const VectorType &src) const = 0;

    /// The lumped (row-sum) Gauss-Lobatto mass: m_i = sum_j M_ij, which is
    /// the exact diagonal of M away from hanging nodes.
    virtual void
    compute_lumped_mass(VectorType &mass) const = 0;

    /// dst_i = integral of f . phi_i with the Gauss-Lobatto quadrature.
    virtual void
    assemble_load(const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)> &f,
                  VectorType &dst) const = 0;

    /// One leapfrog step fused with the operator evaluation:
    ///   ku = K u;  v -= dt * inv_mass .* ku;  u += dt * v,
    /// each vector entry updated as soon as the cell loop is done with it.
    virtual void
    leapfrog_step(VectorType &      u,
                  VectorType &      v,
                  VectorType &      ku,
                  const VectorType &inv_mass,
                  double            dt) const = 0;

    /// ku = the internal force that the next leapfrog_step() of step size
    /// @p dt would evaluate at @p u (for the inelastic operator: from its
    /// history, the stress of that step), leaving every state and energy
    /// sum as it is. The elastic operator: apply().
    virtual void
    next_internal_force(VectorType &ku, const VectorType &u, double dt) const = 0;

    /// Number of SIMD lanes over cells in the cell loop.
    virtual unsigned
    simd_width() const = 0;

    /// Memory of the MatrixFree data and material tables [bytes].
    virtual std::size_t
    memory_consumption() const = 0;

    /// Whether the stress depends on the history (then K u of apply() is
    /// the unrelaxed elastic operator and leapfrog_step() evaluates the
    /// inelastic stress, advancing its state by one step each call).
    virtual bool
    inelastic() const
    {
      return false;
    }
    /// Evaluate the stored energy in the next leapfrog steps (costs a few
    /// flops per quadrature point).
    virtual void
    request_stored_energy(bool) const
    {}
    /// The energy accounting (all zero for the elastic operator).
    virtual const EnergyTally &
    tally() const
    {
      static const EnergyTally none;
      return none;
    }
    /// The history state for a checkpoint: this rank's energy sums, the
    /// steps done, and the quadrature-point state (previous elastic strain,
    /// plastic strain, memory variables) of each locally owned cell keyed by
    /// its cell id, as doubles (exact for a single-precision state): a run
    /// on any number of ranks finds its cells' state. Empty for the elastic
    /// operator.
    virtual InelasticState
    save_state() const
    {
      return {};
    }
    /// Restore a state saved on any partition of the same mesh and model:
    /// @p sums are this rank's share of the energy sums (a rank's own on the
    /// same partition; on another, rank 0 takes the old ranks' total and the
    /// others zero), @p steps the steps done, @p cells every old rank's cell
    /// records (at least this rank's cells). Throws std::runtime_error,
    /// naming the mismatch, otherwise.
    virtual void
    load_state(const std::vector<double> &sums, unsigned long steps, const CellLookup &cells)
    {
      (void)steps;
      if (!sums.empty() || cells.size() != 0)
        throw std::runtime_error("cocoa::wave: a saved inelastic state cannot be loaded "
                                 "into the elastic operator (the rheology differs)");
    }
    /// Quadrature points per cell times cells on this rank (for fractions).
    virtual unsigned long
    n_quadrature_points() const = 0;
  };

  /// Build the operator for degree 1-4 on the given discretization. With an
  /// inelastic model, the material function gives the unrelaxed moduli,
  /// apply() is the unrelaxed elastic operator (used for the stability
  /// limit), and leapfrog_step() evaluates the stress with memory variables
  /// and/or plastic strain at the quadrature points.
  std::unique_ptr<ElasticOperator>
  make_elastic_operator(unsigned                                  degree,
                        const dealii::Mapping<3> &                mapping,
                        const dealii::DoFHandler<3> &             dof_handler,
                        const dealii::AffineConstraints<double> & constraints,
                        const MaterialFunction &                  material,
                        const InelasticModel &                    model = {});
} // namespace cocoa::wave
