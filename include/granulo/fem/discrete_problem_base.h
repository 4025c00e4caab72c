#ifndef GRANULO_FEM_DISCRETE_PROBLEM_BASE_H
#define GRANULO_FEM_DISCRETE_PROBLEM_BASE_H

#include <deal.II/base/index_set.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/nonlinear_problem.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/scene.h>

#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace dealii
{
  template <int dim, typename number>
  class Function;
}

namespace granulo::fem
{
  /// Holds the mesh of a problem as a base class listed before
  /// DiscreteProblemBase, so that it is made before and destroyed after the
  /// DoFHandler that the base holds (base-from-member).
  template <typename MeshType>
  struct MeshHolder
  {
    template <typename... Args>
    explicit MeshHolder(Args &&...args)
      : triangulation(std::forward<Args>(args)...)
    {}
    MeshType triangulation;
  };

  /// What the serial DiscreteProblem and the distributed DistributedProblem
  /// share, written once: the iterate (this process's owned unknowns) and
  /// how it is started and represented. That is the wall values, the
  /// initial guess (straight profile, then in 2D the Newtonian flow at
  /// uniform g), the rescaling of the continuation in wall speed, the rigid
  /// lift of omega in 2D (recentre, save, restore) and the scaled norms of
  /// the strategies. A start strategy built here works on both.
  ///
  /// The two implementations differ in the mesh, the linear algebra and
  /// the communication; they fill the protected members in their setup and
  /// provide the hooks below (interpolation into the owned unknowns, the
  /// hanging-node distribution, reading locally relevant values, sums over
  /// processes, the shear-rate integrals of the initial guess).
  template <int dim>
  class DiscreteProblemBase : public NonlinearProblem
  {
  public:
    DiscreteProblemBase(ProblemParameters  &parameters,
                        const Physics<dim> &physics,
                        const Scene<dim>   &scene);

    // NonlinearProblem: what is the same on one process and on many
    VectorType       &solution() override { return current; }
    const VectorType &solution() const override { return current; }
    bool              nonlocal() const override { return physics.nonlocal(); }
    bool              is_log_fluidity(const unsigned int i) const override
    {
      return !is_h_dof.empty() && is_h_dof[i];
    }
    double residual_norm(const VectorType &residual,
                         const VectorType &u) const override;
    std::pair<double, double>
           residual_norms_by_field(const VectorType &residual,
                                   const VectorType &u) const override;
    double merit(const VectorType &residual) const override;
    unsigned int linear_solves() const override { return n_linear_solves; }
    double amplitude() const override { return params.rheology.A; }
    void   set_amplitude(const double A) override { params.rheology.A = A; }
    double speed_factor() const override { return velocity_factor; }
    void   set_speed_factor(double f) override;
    void   rescale_speeds(double new_factor, double ratio) override;
    void   set_initial_guess() override;
    bool   set_local_initial_guess() override;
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
    bool solve_omega_in_line_search() const override
    {
      return nonlocal() && params.solver.solves_omega_in_line_search(dim);
    }
    bool logarithmic_fluidity_rows() const override
    {
      return params.discretization.logarithmic_fluidity_rows(dim);
    }

    void reset_linear_solves() { n_linear_solves = 0; }

    /// Dirichlet value of the unknown on wall @p boundary_id:
    /// (prescribed - reference wall speed) x speed factor.
    double wall_velocity(unsigned int boundary_id) const;
    /// Speed of the reference wall, subtracted from the unknown.
    double rigid_velocity() const;
    /// Set the wall values of @p u (owned unknowns), then the hanging nodes.
    void apply_boundary_values(VectorType &u) const;

    /// Whether omega is written as a piecewise-constant lift plus the
    /// unknown (2D; see recentre).
    bool uses_rigid_lift() const { return use_rigid_lift; }
    /// The lift of the owned unknowns (0 on ln g; all 0 without a lift).
    const VectorType &owned_lift() const { return lift; }
    /// The iterate with the lift added (owned unknowns): omega relative to
    /// the reference wall, and ln g.
    VectorType relative_solution() const;

    /// Constraints of an update that keeps @p frozen fixed.
    const dealii::AffineConstraints<double> &constraints(Frozen frozen) const;
    /// Constraints every iterate satisfies: the hanging nodes of a refined
    /// mesh (empty on a mesh without them).
    const dealii::AffineConstraints<double> &iterate_constraints() const
    {
      return hanging_node_constraints;
    }

    const ProblemParameters       &parameters() const { return params; }
    const Physics<dim>            &physics_of() const { return physics; }
    const Scene<dim>              &scene_of() const { return scene; }
    const dealii::DoFHandler<dim> &dofs() const { return dof_handler; }
    const dealii::FESystem<dim>   &fe() const { return *finite_element; }

  protected:
    /// Reads the locally relevant entries (owned and ghost) of a vector of
    /// owned unknowns, by global dof index.
    using RelevantValues =
      std::function<double(dealii::types::global_dof_index)>;

    /// Hooks of the implementations.
    /// @p f interpolated into the owned unknowns @p u.
    virtual void interpolate(const dealii::Function<dim, double> &f,
                             VectorType &u) const = 0;
    /// Hanging nodes of @p u (owned unknowns) set from their masters.
    virtual void distribute_hanging_nodes(VectorType &u) const = 0;
    /// Locally relevant values of @p owned (a distributed problem fetches
    /// the ghosts; collective).
    virtual RelevantValues relevant_values(const VectorType &owned) const = 0;
    /// Sum of @p x over all processes.
    virtual double sum_over_processes(double x) const = 0;
    /// Integrals over this process's cells of s r|grad omega| dV and dV
    /// for the iterate (the mean shear rate of the initial guess); use
    /// shear_rate_integrals().
    virtual std::pair<double, double> initial_shear_rate_integrals() const = 0;
    /// Called whenever the lift has changed (a distributed problem updates
    /// the ghosted copy it assembles with).
    virtual void lift_changed() {}

    /// The integrals of initial_shear_rate_integrals() for @p u (a vector
    /// with all locally relevant entries, omega relative to the reference
    /// wall), over the locally owned cells.
    template <typename VectorTypeWithGhosts>
    std::pair<double, double>
    shear_rate_integrals(const VectorTypeWithGhosts &u) const;

    /// The part of setup after the dofs, the constraints and the owned
    /// index set are made: the h-dof flags, the iterate, the lift, the
    /// diagonal of the scaled norms (all of size of the owned unknowns).
    void setup_owned_vectors(const std::vector<bool> &owned_is_h_dof);
    /// Index of global dof @p i among the owned unknowns.
    std::size_t local_index(const dealii::types::global_dof_index i) const
    {
      return i - first_owned;
    }

    ProblemParameters  &params;
    const Physics<dim> &physics;
    const Scene<dim>   &scene;

    std::unique_ptr<dealii::FESystem<dim>> finite_element;
    dealii::DoFHandler<dim>                dof_handler;
    /// This process's unknowns (all of them on one process): contiguous.
    dealii::IndexSet                       locally_owned;
    dealii::types::global_dof_index        first_owned = 0;

    /// Hanging nodes of a refined mesh.
    dealii::AffineConstraints<double> hanging_node_constraints;
    /// Homogeneous constraints of Newton updates (hanging nodes, then
    /// Dirichlet walls).
    dealii::AffineConstraints<double> update_constraints;
    /// The same plus the frozen component of a Picard half-step.
    std::vector<dealii::AffineConstraints<double>> frozen_constraints;

    VectorType        current;
    VectorType        jacobian_diagonal;
    /// true for the owned dofs of h = ln g (empty in the local model).
    std::vector<bool> is_h_dof;
    double            wall_speed_scale = 1.;
    /// Continuation: factor on every prescribed wall speed (1 at the end).
    double            velocity_factor = 1.;
    /// Mean inertial number of the straight initial profile.
    double            initial_I = 1e-3;
    /// Linear solves (factorisations) so far: the cost measure.
    unsigned int      n_linear_solves = 0;

    /// 2D: omega = lift + unknown, the lift of each omega dof one of the
    /// rigid speeds (every wall's prescribed speed relative to the
    /// reference wall, 0 first) times the speed factor: the one nearest to
    /// the dof's omega at the last recentre(). A region turning rigidly
    /// with a wall that is not the reference then has a small unknown, and
    /// its velocity differences (which set mu where g is tiny) are not lost
    /// below the round-off of the wall speed.
    bool                       use_rigid_lift = dim == 2;
    std::vector<double>        rigid_speeds;
    std::vector<unsigned char> lift_index;
    VectorType                 lift;
    /// lift = speed factor x rigid_speeds[lift_index] on the omega dofs,
    /// hanging nodes following their masters.
    void update_lift();
    /// After a mesh change: the iterate from the unknown and the lift of
    /// the old mesh, each interpolated to the new one (owned entries).
    /// Where the interpolated lift is one of the rigid speeds (every old
    /// dof around had that lift) the unknown is kept as it is, so that the
    /// small velocity differences of a region turning with a wall survive
    /// the transfer; transferring omega itself (lift + unknown) rounds them
    /// to the wall speed's last digits.
    void adopt_transferred_iterate(const VectorType &unknown,
                                   const VectorType &transferred_lift);

  private:
    /// 2D initial guess: omega of a fluid of viscosity P/g at uniform g,
    /// g = g_loc at the mean shear rate of that flow.
    void newtonian_initial_guess();
  };
} // namespace granulo::fem

#endif
