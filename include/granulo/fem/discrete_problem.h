#ifndef GRANULO_FEM_DISCRETE_PROBLEM_H
#define GRANULO_FEM_DISCRETE_PROBLEM_H

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/grid/cell_id.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/discrete_problem_base.h>
#include <granulo/fem/umfpack_solver.h>

#include <memory>
#include <vector>

namespace granulo::fem
{
  /// The discretised steady problem of a scene: mesh, finite element
  /// (omega and, non-local, h = ln g), Dirichlet constraints of the walls,
  /// the Jacobian matrix and its linear solver, and the current iterate. It
  /// is what the nonlinear strategies drive (NonlinearProblem); the weak
  /// forms themselves are in Physics, the start and the representation of
  /// the iterate in DiscreteProblemBase (shared with DistributedProblem).
  template <int dim>
  class DiscreteProblem : private MeshHolder<dealii::Triangulation<dim>>,
                          public DiscreteProblemBase<dim>
  {
  public:
    using VectorType = NonlinearProblem::VectorType;
    using DiscreteProblemBase<dim>::apply_boundary_values;
    using DiscreteProblemBase<dim>::constraints;
    using DiscreteProblemBase<dim>::nonlocal;
    using DiscreteProblemBase<dim>::recentre;
    using DiscreteProblemBase<dim>::relative_solution;

    /// @p parameters is moved by the continuation (A, I_reg, speeds).
    DiscreteProblem(ProblemParameters &parameters,
                    const Physics<dim> &physics,
                    const Scene<dim>   &scene);

    /// Mesh, dofs, constraints, sparsity.
    void setup();

    /// The mesh, for marking cells (adaptive refinement).
    dealii::Triangulation<dim> &mesh() { return triangulation; }
    /// Refine and coarsen the marked cells and carry the current iterate
    /// over to the new mesh (SolutionTransfer); the wall values are applied
    /// again and the hanging nodes made conforming.
    void refine_marked_cells();
    /// Undo the last refine_marked_cells (coarsen the cells it made, refine
    /// the ones it coarsened), carrying the current iterate back; false if
    /// there is none to undo. An iterate carried over by that refinement
    /// comes back exactly (the coarse space is a subspace of the fine one).
    bool undo_last_refinement();

    // NonlinearProblem (the rest is DiscreteProblemBase's)
    void assemble_residual(const VectorType &u,
                           Frozen            frozen,
                           VectorType       &residual,
                           const VectorType *frozen_stress = nullptr) const override;
    void assemble_jacobian(const VectorType &u,
                           Frozen            frozen,
                           VectorType       &residual,
                           const VectorType *frozen_stress   = nullptr,
                           bool              record_diagonal = true) override;
    bool solve_linearised(Frozen            frozen,
                          const VectorType &residual,
                          VectorType       &delta) override;
    bool verbose() const override { return this->params.solver.verbose; }

    /// 2D: the piecewise-constant lift that omega is written on (see
    /// recentre); null in 1D, where the reference wall alone does it.
    const VectorType *rigid_lift() const
    {
      return this->use_rigid_lift ? &this->lift : nullptr;
    }

    const dealii::SparsityPattern &sparsity() const { return sparsity_pattern; }
    /// The last assembled Jacobian.
    dealii::SparseMatrix<double> &matrix() { return system_matrix; }
    VectorType                   &residual_vector() { return residual; }

  protected:
    void interpolate(const dealii::Function<dim, double> &f,
                     VectorType &u) const override;
    void distribute_hanging_nodes(VectorType &u) const override;
    typename DiscreteProblemBase<dim>::RelevantValues
           relevant_values(const VectorType &owned) const override;
    double sum_over_processes(const double x) const override { return x; }
    std::pair<double, double> initial_shear_rate_integrals() const override;

  private:
    /// What the last refine_marked_cells did: the cells it refined and
    /// the parents of the cells it coarsened.
    std::vector<dealii::CellId> last_refined, last_coarsened;
    using MeshHolder<dealii::Triangulation<dim>>::triangulation;
    using Base = DiscreteProblemBase<dim>;
    using Base::current;
    using Base::dof_handler;
    using Base::finite_element;
    using Base::frozen_constraints;
    using Base::hanging_node_constraints;
    using Base::jacobian_diagonal;
    using Base::locally_owned;
    using Base::n_linear_solves;
    using Base::params;
    using Base::physics;
    using Base::scene;
    using Base::update_constraints;

    /// Dofs, constraints, sparsity and vectors on the current mesh.
    void setup_dofs();

    dealii::SparsityPattern      sparsity_pattern;
    dealii::SparseMatrix<double> system_matrix;
    VectorType                   residual;
    /// Linear solves by banded LU (narrow band: 1D) instead of UMFPACK.
    bool                         banded = false;
    /// UMFPACK, its analysis kept for the mesh (reset by setup_dofs)
    UmfpackSolver                direct;
  };
} // namespace granulo::fem

#endif
