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

#include <granulo/fem/nonlinear_problem.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/scene.h>

#include <memory>
#include <vector>

namespace granulo::fem
{
  /// The discretised steady problem on a distributed mesh (MPI, Dimension
  /// = 2): a p4est triangulation (parallel::distributed::Triangulation),
  /// Trilinos matrix and vectors through deal.II's wrappers, and a parallel
  /// linear solver (Amesos direct, or GMRES with ML's algebraic multigrid
  /// or ILU; Parallel subsection). The same weak forms (Physics) and scenes
  /// as the serial DiscreteProblem.
  ///
  /// The nonlinear strategies see the NonlinearProblem interface with its
  /// serial vectors: here such a vector holds the locally owned unknowns of
  /// this process (entry i is the i-th locally owned dof; p4est numbers
  /// them contiguously), so that their element-wise updates stay local and
  /// the norms, which the strategies take from the problem, are reduced
  /// over all processes (every process then takes the same decisions).
  template <int dim>
  class DistributedProblem : public NonlinearProblem
  {
  public:
    using DistributedVector = dealii::TrilinosWrappers::MPI::Vector;

    DistributedProblem(ProblemParameters  &parameters,
                       const Physics<dim> &physics,
                       const Scene<dim>   &scene,
                       MPI_Comm            communicator);

    /// Mesh, dofs, constraints, sparsity.
    void setup();

    // NonlinearProblem
    VectorType       &solution() override { return current; }
    const VectorType &solution() const override { return current; }
    bool              nonlocal() const override { return physics.nonlocal(); }
    bool              is_log_fluidity(const unsigned int i) const override
    {
      return !is_h_dof.empty() && is_h_dof[i];
    }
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
    double residual_norm(const VectorType &residual,
                         const VectorType &u) const override;
    double merit(const VectorType &residual) const override;
    bool   all_finite(const VectorType &v) const override;
    double max_over_processes(double x) const override;
    unsigned int linear_solves() const override { return n_linear_solves; }
    double amplitude() const override { return params.rheology.A; }
    void   set_amplitude(const double A) override { params.rheology.A = A; }
    double speed_factor() const override { return velocity_factor; }
    void   set_speed_factor(const double f) override { velocity_factor = f; }
    void   rescale_speeds(double new_factor, double ratio) override;
    void   set_initial_guess() override;
    double velocity_scale() const override { return wall_speed_scale; }
    void   set_velocity_scale(const double s) override { wall_speed_scale = s; }
    double initial_inertial_number() const override { return initial_I; }
    double gap() const override;
    void   set_local_regularisation(const double I_reg) override
    {
      params.rheology.local_regularisation = I_reg;
    }
    bool line_search() const override { return params.solver.line_search; }
    bool verbose() const override { return params.solver.verbose && rank == 0; }

    void reset_linear_solves() { n_linear_solves = 0; }
    /// GMRES iterations of all linear solves so far (Linear solver = gmres).
    unsigned int krylov_iterations() const { return linear_iterations; }

    /// Speed of the reference wall, subtracted from the unknown.
    double rigid_velocity() const;

    /// The current iterate with the ghost entries of this process (for
    /// post-processing: point values, profiles, VTU, wall loads).
    DistributedVector ghosted_solution() const;

    /// Refine and coarsen the marked cells (Mesh refinement), carrying the
    /// current iterate over (parallel::distributed::SolutionTransfer).
    void refine_marked_cells();

    const ProblemParameters &parameters() const { return params; }
    const Physics<dim>      &physics_of() const { return physics; }
    const Scene<dim>        &scene_of() const { return scene; }
    const dealii::DoFHandler<dim> &dofs() const { return dof_handler; }
    const dealii::FESystem<dim>   &fe() const { return *finite_element; }
    dealii::parallel::distributed::Triangulation<dim> &mesh()
    {
      return triangulation;
    }
    const dealii::IndexSet &owned_dofs() const { return locally_owned; }
    const dealii::IndexSet &relevant_dofs() const { return locally_relevant; }
    /// Hanging-node constraints (of the locally relevant dofs).
    const dealii::AffineConstraints<double> &iterate_constraints() const
    {
      return hanging_node_constraints;
    }
    MPI_Comm communicator() const { return mpi_communicator; }

  private:
    void setup_dofs();
    const dealii::AffineConstraints<double> &constraints(Frozen frozen) const;
    /// Dirichlet value of the unknown on wall @p boundary_id.
    double wall_velocity(unsigned int boundary_id) const;
    /// Set the wall values of @p u, then the hanging nodes.
    void apply_boundary_values(VectorType &u) const;
    /// 2D initial guess, as the serial DiscreteProblem's: omega of a fluid
    /// of viscosity P/g at uniform g, g = g_loc at its mean shear rate.
    void newtonian_initial_guess();
    /// Local view <-> Trilinos vector (owned entries), and with ghosts.
    void to_distributed(const VectorType &local, DistributedVector &v) const;
    void to_local(const DistributedVector &v, VectorType &local) const;
    void to_ghosted(const VectorType &local, DistributedVector &v) const;
    /// Residual (and Jacobian) into system_rhs (and system_matrix).
    void assemble(const VectorType &u, Frozen frozen,
                  const VectorType *frozen_stress, bool with_matrix) const;

    ProblemParameters  &params;
    const Physics<dim> &physics;
    const Scene<dim>   &scene;
    MPI_Comm            mpi_communicator;
    unsigned int        rank;

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    std::unique_ptr<dealii::FESystem<dim>>            finite_element;
    dealii::DoFHandler<dim>                           dof_handler;
    dealii::IndexSet                                  locally_owned;
    dealii::IndexSet                                  locally_relevant;

    dealii::AffineConstraints<double>              hanging_node_constraints;
    dealii::AffineConstraints<double>              update_constraints;
    std::vector<dealii::AffineConstraints<double>> frozen_constraints;

    mutable dealii::TrilinosWrappers::SparseMatrix system_matrix;
    mutable DistributedVector                      system_rhs;
    mutable DistributedVector                      ghosted_u, ghosted_frozen;
    VectorType                                     current;
    VectorType                                     jacobian_diagonal;
    std::vector<bool>                              is_h_dof;
    double       wall_speed_scale = 1.;
    double       velocity_factor  = 1.;
    double       initial_I        = 1e-3;
    unsigned int n_linear_solves  = 0;
    unsigned int linear_iterations = 0;
  };
} // namespace granulo::fem

#endif
