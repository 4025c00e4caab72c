#ifndef GRANULO_FEM_DISTRIBUTED_PROBLEM_H
#define GRANULO_FEM_DISTRIBUTED_PROBLEM_H

#include <deal.II/base/index_set.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/discrete_problem_base.h>
#include <granulo/fem/mumps_solver.h>

#include <Epetra_Import.h>

#include <memory>
#include <vector>

namespace granulo::fem
{
  /// The discretised steady problem on a distributed mesh (MPI, Dimension
  /// = 2): a p4est triangulation (parallel::distributed::Triangulation),
  /// Trilinos matrix and vectors through deal.II's wrappers, and a parallel
  /// linear solver (Amesos direct, or GMRES with ML's algebraic multigrid
  /// or ILU; Parallel subsection). The same weak forms (Physics) and scenes
  /// as the serial DiscreteProblem, and the same start, wall values, rigid
  /// lift and norms (DiscreteProblemBase).
  ///
  /// The nonlinear strategies see the NonlinearProblem interface with its
  /// serial vectors: here such a vector holds the locally owned unknowns of
  /// this process (entry i is the i-th locally owned dof; p4est numbers
  /// them contiguously), so that their element-wise updates stay local and
  /// the norms, which the strategies take from the problem, are reduced
  /// over all processes (every process then takes the same decisions).
  template <int dim>
  class DistributedProblem
    : private MeshHolder<dealii::parallel::distributed::Triangulation<dim>>,
      public DiscreteProblemBase<dim>
  {
  public:
    using VectorType        = NonlinearProblem::VectorType;
    using DistributedVector = dealii::TrilinosWrappers::MPI::Vector;
    using DiscreteProblemBase<dim>::nonlocal;

    DistributedProblem(ProblemParameters  &parameters,
                       const Physics<dim> &physics,
                       const Scene<dim>   &scene,
                       MPI_Comm            communicator);

    /// Mesh, dofs, constraints, sparsity.
    void setup();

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
    bool   all_finite(const VectorType &v) const override;
    double max_over_processes(double x) const override;
    bool   verbose() const override
    {
      return this->params.solver.verbose && rank == 0;
    }

    /// GMRES iterations of all linear solves so far (Linear solver = gmres).
    unsigned int krylov_iterations() const { return linear_iterations; }

    /// omega relative to the reference wall (the iterate plus its lift) and
    /// ln g, with the ghost entries of this process (for post-processing:
    /// point values, profiles, VTU, the refinement indicator).
    DistributedVector ghosted_solution() const;
    /// The iterate itself (without the lift), with ghost entries, and the
    /// lift it is written on (null without one): what the residual is
    /// assembled from (wall loads).
    DistributedVector        ghosted_iterate() const;
    const DistributedVector *ghosted_rigid_lift() const
    {
      return this->use_rigid_lift ? &ghosted_lift : nullptr;
    }

    /// Refine and coarsen the marked cells (Mesh refinement), carrying the
    /// current iterate over (parallel::distributed::SolutionTransfer).
    void refine_marked_cells();

    dealii::parallel::distributed::Triangulation<dim> &mesh()
    {
      return triangulation;
    }
    const dealii::IndexSet &owned_dofs() const { return this->locally_owned; }
    const dealii::IndexSet &relevant_dofs() const { return locally_relevant; }
    MPI_Comm communicator() const { return mpi_communicator; }

  protected:
    void interpolate(const dealii::Function<dim, double> &f,
                     VectorType &u) const override;
    void distribute_hanging_nodes(VectorType &u) const override;
    typename DiscreteProblemBase<dim>::RelevantValues
           relevant_values(const VectorType &owned) const override;
    double sum_over_processes(double x) const override;
    std::pair<double, double> initial_shear_rate_integrals() const override;
    void                      lift_changed() override;

  private:
    using MeshHolder<
      dealii::parallel::distributed::Triangulation<dim>>::triangulation;
    using Base = DiscreteProblemBase<dim>;
    using Base::constraints;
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

    void setup_dofs();
    /// Local view <-> Trilinos vector (owned entries), and with ghosts.
    void to_distributed(const VectorType &local, DistributedVector &v) const;
    void to_local(const DistributedVector &v, VectorType &local) const;
    /// @p v must share the map of ghosted_u (be a copy of it): the import
    /// is the one made in setup_dofs (making one costs collective set-up).
    void to_ghosted(const VectorType &local, DistributedVector &v) const;
    /// AffineConstraints::distribute on this process's entries of @p u
    /// (same arithmetic), with the ghost values of the masters from the
    /// kept import instead of an import set up at each call.
    void distribute_constraints(const dealii::AffineConstraints<double> &c,
                                VectorType &u) const;
    /// Residual (and Jacobian) into system_rhs (and system_matrix).
    void assemble(const VectorType &u, Frozen frozen,
                  const VectorType *frozen_stress, bool with_matrix) const;

    MPI_Comm     mpi_communicator;
    unsigned int rank;

    dealii::IndexSet locally_relevant;

    mutable dealii::TrilinosWrappers::SparseMatrix system_matrix;
    mutable DistributedVector                      system_rhs;
    mutable DistributedVector                      ghosted_u, ghosted_frozen;
    /// The lift with ghost entries (what Physics::assemble reads).
    DistributedVector                              ghosted_lift;
    /// owned entries -> owned and ghost entries (the maps of system_rhs and
    /// ghosted_u; every ghosted vector here is a copy of ghosted_u)
    std::unique_ptr<Epetra_Import> ghost_import;
    mutable DistributedVector      scratch_owned, scratch_ghosted;
    unsigned int linear_iterations = 0;
    /// Direct solver package = mumps: its analysis is kept while the
    /// sparsity pattern is (until the mesh changes).
    std::unique_ptr<MumpsSolver> mumps;
  };
} // namespace granulo::fem

#endif
