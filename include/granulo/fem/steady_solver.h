#ifndef GRANULO_FEM_STEADY_SOLVER_H
#define GRANULO_FEM_STEADY_SOLVER_H

#include <deal.II/base/point.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/problem_parameters.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granulo::fem
{
  /// Fields derived from the solution at one point (SI units).
  struct PointValues
  {
    double coordinate; ///< r (axisymmetric) or y (cartesian); 1D only
    double omega;      ///< angular velocity, or v_x in cartesian scenes
    double velocity;   ///< v_theta = r omega, or v_x
    double g;          ///< fluidity gamma_dot / mu
    double mu;         ///< stress ratio
    double I;          ///< inertial number
    double P;          ///< pressure
    double gamma_dot;  ///< equivalent shear rate
    double phi;        ///< packing fraction phi(I)
  };

  /// What a nonlinear solve did.
  struct SolveReport
  {
    bool                converged  = false;
    unsigned int        iterations = 0;
    std::vector<double> residual_history;
    std::vector<double> step_lengths;
    /// Local model: regularisation of each continuation stage.
    std::vector<double> continuation_stages;
    std::string         failure_reason;
    double              wall_time_s = 0;
    /// Sparse LU factorisations, all stages and predictors included.
    unsigned int        linear_solves = 0;
    /// Whether the converged iteration started from the stress-level
    /// shooting state (false if Newton from it failed and the continuation
    /// took over),
    /// and how many wall-speed evaluations the shooting took.
    bool                from_shooting         = false;
    unsigned int        shooting_evaluations  = 0;
  };

  /// Steady solver for omega (or v_x) and, in the non-local model, the
  /// logarithm of the fluidity h = ln g.
  ///
  /// Working with h instead of g keeps g positive in every Newton iterate
  /// and gives the exponentially decaying creeping tails relative accuracy
  /// (ln g is nearly linear there). The weak forms are those of DESIGN
  /// section 2 with g = exp(h):
  ///   int (P/g) s^2 grad(omega).grad(w) dV = 0,
  ///   int g grad(h).grad(psi) + (g - g_loc(mu, P)) psi / xi^2 dV = 0,
  /// s = r (axisymmetric) or 1, dV = s dx, mu = s |grad omega| / g.
  /// The local model has omega only, with the regularised viscosity of
  /// Rheology::local_viscosity.
  template <int dim>
  class SteadySolver
  {
  public:
    explicit SteadySolver(const ProblemParameters &parameters);

    /// Mesh, dofs, constraints and initial guess.
    void setup();
    /// Nonlinear solve with the configured method; returns its report.
    SolveReport solve();

    /// Residual (with constraints of the Newton update applied) and,
    /// if @p jacobian is true, the exact Jacobian, at the current solution.
    void assemble(bool jacobian);

    /// The residual R(u) without constraints, for finite-difference tests
    /// and reaction (torque) computation.
    dealii::Vector<double> unconstrained_residual() const;
    /// The exact Jacobian without constraints (finite-difference tests).
    void unconstrained_jacobian(dealii::SparseMatrix<double> &J) const;

    /// Torque per unit height exerted by each wall on the material
    /// (axisymmetric: 2 pi sum of wall reactions, N m / m in 1D, N m in 2D),
    /// or wall shear stress (cartesian 1D, Pa); keyed by wall name.
    std::map<std::string, double> wall_loads() const;

    /// Derived fields at a point.
    PointValues point_values(const dealii::Point<dim> &p) const;

    /// 1D: values at degree+1 equally spaced points in every cell, ordered
    /// along the coordinate. 2D: along the top surface.
    std::vector<PointValues> profile() const;

    /// Names of the walls with their boundary ids.
    std::vector<std::pair<std::string, unsigned int>> walls() const;

    void write_vtu(const std::string &directory) const;

    unsigned int n_dofs() const { return dof_handler.n_dofs(); }
    bool nonlocal() const
    {
      return params.rheology.model == Rheology::Model::nonlocal;
    }

    dealii::Vector<double>       &solution_vector() { return solution; }
    const ProblemParameters            &parameters() const { return params; }

  private:
    void make_grid();
    void setup_system();
    void set_initial_guess();
    void apply_boundary_values(dealii::Vector<double> &u) const;
    double pressure(const dealii::Point<dim> &p) const;
    double radial_weight(const dealii::Point<dim> &p) const;
    /// Wall speed from the parameters.
    double prescribed_velocity(unsigned int boundary_id) const;
    /// Speed of the wall far from the shear band, subtracted from the unknown.
    double rigid_velocity() const;
    /// Dirichlet value of the unknown: (prescribed - rigid) x continuation
    /// factor.
    double wall_velocity(unsigned int boundary_id) const;
    bool   velocity_prescribed_on(unsigned int boundary_id) const;

    template <typename MatrixType>
    void assemble_system(const dealii::Vector<double>        &u,
                         const dealii::AffineConstraints<double> *constraints,
                         MatrixType                          *matrix,
                         dealii::Vector<double>              &rhs,
                         const dealii::Vector<double> *frozen_stress_ratio =
                           nullptr) const;

    /// Scaled residual: max_i |R_i| / (|J_ii| scale_i), see the
    /// Tolerance parameter.
    double scaled_residual_norm(const dealii::Vector<double> &R,
                                const dealii::Vector<double> &u) const;
    /// Root mean square of the Jacobi-scaled residual, omega relative to
    /// the wall speed: the merit function of the globalisation.
    double scaled_residual_rms(const dealii::Vector<double> &R) const;
    /// delta = system_matrix^-1 residual by sparse LU, constraints
    /// distributed; false if the matrix is singular.
    bool solve_linearised(const dealii::AffineConstraints<double> &constraints,
                          dealii::Vector<double>                  &delta);
    /// Assemble, and unless the scaled residual @p norm is already below
    /// @p tolerance, take one Newton step with backtracking; @p frozen_component >= 0 keeps
    /// that component fixed (Picard half-steps). Returns the step length, 0 if the
    /// residual is already below @p tolerance, -1 on failure.
    double newton_step(int frozen_component, double tolerance, double &norm);
    SolveReport solve_newton();
    /// Continuation predictor: omega at the current g, then g from the
    /// fluidity equation with mu frozen (linear in g), then omega again.
    /// Kept only if it lowers the scaled residual; returns false, leaving
    /// the solution unchanged, if not (true at once if the residual is
    /// already below @p tolerance). @p start_norm: the scaled residual
    /// before the prediction.
    bool predict_fluidity(double tolerance, double &start_norm);
    /// g from the fluidity equation with mu frozen at its value in
    /// @p frozen (omega and h of another state): relative corrections of g
    /// (at most a factor 1e-4 down per correction), at most
    /// @p max_corrections, until ln g changes by less than 1e-2. Returns
    /// the number of corrections.
    unsigned int solve_fluidity_at_frozen_stress(const dealii::Vector<double> &frozen,
                                                 unsigned int max_corrections);
    /// omega from the momentum equation at the current g (linear: one
    /// exact solve, no line search).
    bool solve_velocity_at_fixed_fluidity();
    /// Fields of @p state (and h of the current solution) at a quadrature
    /// point.
    struct QuadraturePointState
    {
      double s, grad_omega_norm, h_state, h_solution, JxW;
    };
    std::vector<QuadraturePointState>
    quadrature_point_states(const dealii::Vector<double> &state) const;
    /// 1D: the wall-speed difference int mu g / s dx that the stress ratio
    /// of @p frozen and the current g imply (gamma_dot = mu g).
    double implied_speed_difference(const dealii::Vector<double> &frozen) const;
    /// 1D: omega from gamma_dot = mu g, with mu from @p frozen and the
    /// current g, integrated from the wall at rest and scaled to the wall
    /// speeds.
    void integrate_velocity(const dealii::Vector<double> &frozen);
    /// Largest stress ratio s |grad omega| / g of @p state over the
    /// quadrature points.
    double largest_stress_ratio(const dealii::Vector<double> &state) const;
    /// 1D initial state by shooting on the stress level (see the .cc).
    /// False if it does not apply or does not converge; @p evaluations:
    /// wall-speed evaluations spent.
    bool shoot_stress_level(unsigned int &evaluations);
    SolveReport solve_nonlocal_newton();
    /// Newton iterations to @p tolerance. With @p give_up_when_stalled, a
    /// continuation stage stops as soon as the line search has cut the
    /// step below 1/64 in several iterations running (a step that is too
    /// long; the continuation then shortens it).
    SolveReport newton_iterations(double       tolerance,
                                  unsigned int max_iterations,
                                  bool         give_up_when_stalled = false);
    SolveReport solve_picard();
    SolveReport solve_local();

    ProblemParameters params;

    dealii::Triangulation<dim>           triangulation;
    std::unique_ptr<dealii::FESystem<dim>> fe;
    dealii::DoFHandler<dim>              dof_handler;

    /// Homogeneous constraints of Newton updates (Dirichlet walls).
    dealii::AffineConstraints<double> update_constraints;
    /// The same plus the frozen component of a Picard half-step.
    std::vector<dealii::AffineConstraints<double>> frozen_constraints;

    dealii::SparsityPattern      sparsity_pattern;
    dealii::SparseMatrix<double> system_matrix;
    dealii::Vector<double>       solution;
    dealii::Vector<double>       residual;
    dealii::Vector<double>       jacobian_diagonal;
    /// true for the dofs of h = ln g (empty in the local model).
    std::vector<bool>            is_h_dof;
    double                       velocity_scale = 1.;
    /// Continuation: factor on every prescribed wall speed (1 at the end).
    double                       velocity_factor = 1.;
    /// Mean inertial number of the straight initial profile.
    double                       initial_inertial_number = 1e-3;
    mutable bool                 hit_jop_cap    = false;
    /// Sparse LU factorisations so far (Newton steps, Picard half steps,
    /// predictor solves): the cost measure of the nonlinear methods.
    unsigned int                 linear_solves  = 0;
    /// Linear solves by banded LU (narrow band: 1D) instead of UMFPACK.
    bool                         banded         = false;
  };
} // namespace granulo::fem

#endif
