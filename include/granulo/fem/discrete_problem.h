#ifndef GRANULO_FEM_DISCRETE_PROBLEM_H
#define GRANULO_FEM_DISCRETE_PROBLEM_H

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/nonlinear_problem.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/scene.h>

#include <memory>
#include <vector>

namespace granulo::fem
{
  /// The discretised steady problem of a scene: mesh, finite element
  /// (omega and, non-local, h = ln g), Dirichlet constraints of the walls,
  /// the Jacobian matrix and its linear solver, and the current iterate. It
  /// is what the nonlinear strategies drive (NonlinearProblem); the weak
  /// forms themselves are in Physics.
  template <int dim>
  class DiscreteProblem : public NonlinearProblem
  {
  public:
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
    /// Constraints every iterate satisfies: the hanging nodes of a refined
    /// mesh (empty on a mesh without them). The wall values are set by
    /// apply_boundary_values.
    const dealii::AffineConstraints<double> &iterate_constraints() const
    {
      return hanging_node_constraints;
    }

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
    unsigned int linear_solves() const override { return n_linear_solves; }
    double amplitude() const override { return params.rheology.A; }
    void   set_amplitude(const double A) override { params.rheology.A = A; }
    double speed_factor() const override { return velocity_factor; }
    void   set_speed_factor(const double f) override
    {
      velocity_factor = f;
      if (use_rigid_lift)
        update_lift();
    }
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
    void recentre() override;
    void save(VectorType &state) const override;
    void restore(const VectorType &state) override;
    bool line_search() const override { return params.solver.line_search; }
    bool verbose() const override { return params.solver.verbose; }

    void reset_linear_solves() { n_linear_solves = 0; }

    /// Dirichlet value of the unknown on wall @p boundary_id:
    /// (prescribed - reference wall speed) x speed factor.
    double wall_velocity(unsigned int boundary_id) const;
    /// Speed of the reference wall, subtracted from the unknown.
    double rigid_velocity() const;
    /// Set the wall values of @p u.
    void apply_boundary_values(VectorType &u) const;

    /// 2D: the piecewise-constant lift that omega is written on (see
    /// recentre); null in 1D, where the reference wall alone does it.
    const VectorType *rigid_lift() const
    {
      return use_rigid_lift ? &lift : nullptr;
    }
    /// The iterate with the lift added: omega relative to the reference
    /// wall (and ln g), for post-processing.
    VectorType relative_solution() const;

    /// Constraints of an update that keeps @p frozen fixed.
    const dealii::AffineConstraints<double> &constraints(Frozen frozen) const;

    const ProblemParameters            &parameters() const { return params; }
    const Physics<dim>                 &physics_of() const { return physics; }
    const Scene<dim>                   &scene_of() const { return scene; }
    const dealii::DoFHandler<dim>      &dofs() const { return dof_handler; }
    const dealii::FESystem<dim>        &fe() const { return *finite_element; }
    const dealii::SparsityPattern      &sparsity() const { return sparsity_pattern; }
    /// The last assembled Jacobian.
    dealii::SparseMatrix<double>       &matrix() { return system_matrix; }
    VectorType                         &residual_vector() { return residual; }

  private:
    /// 2D initial guess: omega of a fluid of viscosity P/g at uniform g,
    /// g = g_loc at the mean shear rate of that flow.
    void newtonian_initial_guess();

    ProblemParameters  &params;
    const Physics<dim> &physics;
    const Scene<dim>   &scene;

    dealii::Triangulation<dim>             triangulation;
    std::unique_ptr<dealii::FESystem<dim>> finite_element;
    dealii::DoFHandler<dim>                dof_handler;

    /// Dofs, constraints, sparsity and vectors on the current mesh.
    void setup_dofs();

    /// Hanging nodes of a refined mesh.
    dealii::AffineConstraints<double> hanging_node_constraints;
    /// Homogeneous constraints of Newton updates (hanging nodes, then
    /// Dirichlet walls).
    dealii::AffineConstraints<double> update_constraints;
    /// The same plus the frozen component of a Picard half-step.
    std::vector<dealii::AffineConstraints<double>> frozen_constraints;

    dealii::SparsityPattern      sparsity_pattern;
    dealii::SparseMatrix<double> system_matrix;
    VectorType                   current;
    VectorType                   residual;
    VectorType                   jacobian_diagonal;
    /// true for the dofs of h = ln g (empty in the local model).
    std::vector<bool>            is_h_dof;
    double                       wall_speed_scale = 1.;
    /// Continuation: factor on every prescribed wall speed (1 at the end).
    double                       velocity_factor = 1.;
    /// Mean inertial number of the straight initial profile.
    double                       initial_I = 1e-3;
    /// Sparse LU factorisations so far (Newton steps, Picard half steps,
    /// predictor solves): the cost measure of the nonlinear methods.
    unsigned int                 n_linear_solves = 0;
    /// Linear solves by banded LU (narrow band: 1D) instead of UMFPACK.
    bool                         banded = false;

    /// 2D: omega = lift + unknown, the lift of each omega dof one of the
    /// rigid speeds (every wall's prescribed speed relative to the
    /// reference wall, 0 first) times the speed factor: the one nearest to
    /// the dof's omega at the last recentre(). A region turning rigidly
    /// with a wall that is not the reference then has a small unknown, and
    /// its velocity differences (which set mu where g is tiny) are not lost
    /// below the round-off of the wall speed.
    bool                         use_rigid_lift = dim == 2;
    std::vector<double>          rigid_speeds;
    std::vector<unsigned char>   lift_index;
    VectorType                   lift;
    /// lift = speed factor x rigid_speeds[lift_index] on the omega dofs.
    void update_lift();
  };
} // namespace granulo::fem

#endif
