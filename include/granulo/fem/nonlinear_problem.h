#ifndef GRANULO_FEM_NONLINEAR_PROBLEM_H
#define GRANULO_FEM_NONLINEAR_PROBLEM_H

#include <deal.II/lac/vector.h>

#include <cmath>
#include <utility>

namespace granulo::fem
{
  /// Which unknowns a linearised step keeps fixed (Picard half-steps and the
  /// frozen-stress sub-solves of the continuation predictor and the 1D
  /// shooting).
  enum class Frozen
  {
    none,        ///< monolithic step in (omega, ln g)
    omega,       ///< omega fixed: a step of ln g only
    log_fluidity ///< ln g fixed: a step of omega only
  };

  /// What the nonlinear strategies (Newton with line search, continuation,
  /// Picard, the 1D shooting) see of a discretised steady problem: assemble
  /// a residual and its Jacobian, solve a linearised step, measure a
  /// residual, and move along the continuation path (non-local amplitude,
  /// wall speeds, yield-stress regularisation). The strategies never touch
  /// a mesh or a quadrature; the physics never decides how to iterate.
  ///
  /// Vectors are deal.II serial vectors. A distributed implementation
  /// (DistributedProblem) gives each process's vectors its locally owned
  /// unknowns: element-wise updates stay local, and every norm or decision
  /// taken from vector entries goes through the problem (residual_norm,
  /// merit, all_finite, max_over_processes), which reduces over processes.
  class NonlinearProblem
  {
  public:
    using VectorType = dealii::Vector<double>;

    virtual ~NonlinearProblem() = default;

    /// The current iterate (Dirichlet values applied).
    virtual VectorType       &solution()       = 0;
    virtual const VectorType &solution() const = 0;
    /// Non-local model: unknowns (omega, ln g); local model: omega only.
    virtual bool nonlocal() const = 0;
    /// Whether unknown @p i is a value of ln g.
    virtual bool is_log_fluidity(unsigned int i) const = 0;

    /// Residual R(u) with the homogeneous constraints of an update that keeps
    /// @p frozen fixed (constrained rows are 0). With @p frozen_stress the
    /// stress ratio in the fluidity equation is that of the given state
    /// (mu frozen, the fluidity equation linear in g).
    virtual void assemble_residual(const VectorType &u,
                                   Frozen            frozen,
                                   VectorType       &residual,
                                   const VectorType *frozen_stress =
                                     nullptr) const = 0;
    /// The same and the exact Jacobian, kept for solve_linearised; the
    /// Jacobian diagonal of the unconstrained rows is recorded for the
    /// scaled norms when @p record_diagonal.
    virtual void assemble_jacobian(const VectorType &u,
                                   Frozen            frozen,
                                   VectorType       &residual,
                                   const VectorType *frozen_stress = nullptr,
                                   bool record_diagonal = true) = 0;
    /// delta = J^-1 residual with the last assembled Jacobian (constraints
    /// of @p frozen distributed); false if J is singular.
    virtual bool solve_linearised(Frozen            frozen,
                                  const VectorType &residual,
                                  VectorType       &delta) = 0;

    /// Convergence measure: largest Jacobi-scaled correction, omega relative
    /// to its local value (see the Tolerance parameter).
    virtual double residual_norm(const VectorType &residual,
                                 const VectorType &u) const = 0;
    /// residual_norm of the omega unknowns and of the ln g unknowns apart
    /// (verbose output: which equation holds Newton back).
    virtual std::pair<double, double>
    residual_norms_by_field(const VectorType &residual,
                            const VectorType &u) const
    {
      return {residual_norm(residual, u), 0.};
    }
    /// Globalisation merit: root mean square of the Jacobi-scaled residual,
    /// omega relative to the wall speed.
    virtual double merit(const VectorType &residual) const = 0;
    /// Whether every entry of @p v is finite, on every process (a
    /// distributed problem's vectors hold this process's unknowns only).
    virtual bool all_finite(const VectorType &v) const
    {
      for (const double x : v)
        if (!std::isfinite(x))
          return false;
      return true;
    }
    /// The largest of @p x over all processes (serial: @p x itself), for
    /// decisions taken from entries of the vectors.
    virtual double max_over_processes(const double x) const { return x; }
    /// Linear solves (factorisations) so far: the cost measure.
    virtual unsigned int linear_solves() const = 0;

    /// Continuation path. The non-local amplitude A:
    virtual double amplitude() const            = 0;
    virtual void   set_amplitude(double A)      = 0;
    /// Factor on every prescribed wall speed (1 = the requested problem).
    virtual double speed_factor() const = 0;
    /// Set the factor alone (the iterate is not touched).
    virtual void set_speed_factor(double factor) = 0;
    /// Set the factor, scaling omega and g of the current iterate by
    /// @p ratio (keeps the stress field), and reapply the wall values.
    virtual void rescale_speeds(double new_factor, double ratio) = 0;
    /// The uniform initial guess at the current speed factor.
    virtual void set_initial_guess() = 0;
    /// The initial guess with ln g from the local rheology at the shear
    /// rate of its omega (DiscreteProblemBase: 2D non-local model); false,
    /// and nothing done, where there is none.
    virtual bool set_local_initial_guess() { return false; }
    /// Wall-speed scale (for the merit) of the current iterate; settable
    /// so a restart can restore it.
    virtual double velocity_scale() const          = 0;
    virtual void   set_velocity_scale(double scale) = 0;
    /// Mean inertial number of the straight initial profile.
    virtual double initial_inertial_number() const = 0;
    /// Gap (or layer thickness) across the shear band [m].
    virtual double gap() const = 0;
    /// Local model: inertial number of the yield-stress regularisation.
    virtual void set_local_regularisation(double I_reg) = 0;

    /// Change how the iterate is represented, not what it is: a problem
    /// that writes omega as a lift plus the unknown (DiscreteProblem in 2D:
    /// each omega value relative to the nearest rigid wall speed, so that
    /// both a region at rest and one turning with a wall keep relative
    /// accuracy in their creeping tails) moves the split to the current
    /// iterate. Newton calls it before every iteration. No-op by default.
    virtual void recentre() {}
    /// Copies of the iterate that survive recentre(): what save() wrote,
    /// restore() makes the iterate again.
    virtual void save(VectorType &state) const { state = solution(); }
    virtual void restore(const VectorType &state) { solution() = state; }

    /// Solver settings every strategy reads.
    virtual bool line_search() const = 0;
    /// Newton: re-solve omega at each line-search trial fluidity.
    virtual bool solve_omega_in_line_search() const { return false; }
    /// Whether the fluidity rows are tested with psi / g (their Riccati form
    /// in ln g, not linear in g at frozen stress) instead of psi (linear in
    /// g: what the fluidity predictor of the continuation relies on).
    virtual bool logarithmic_fluidity_rows() const { return false; }
    virtual bool verbose() const     = 0;
  };
} // namespace granulo::fem

#endif
