#ifndef GRANULO_FEM_PHYSICS_H
#define GRANULO_FEM_PHYSICS_H

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <granulo/fem/problem_parameters.h>

namespace dealii
{
  template <int dim, int spacedim>
  class DoFHandler;
  template <int dim, int spacedim>
  class FiniteElement;
  template <typename number>
  class AffineConstraints;
  template <int dim, typename number>
  class Function;
} // namespace dealii

namespace granulo::fem
{
  /// Fields derived from the solution at one point (SI units).
  struct PointValues
  {
    double coordinate; ///< r (axisymmetric) or y (cartesian); 1D only
    double omega;      ///< angular velocity, or v_x in cartesian scenes
    double velocity;   ///< v_theta = r omega, or v_x
    double g;          ///< fluidity gamma_dot / mu
    /// stress ratio of the fluidity source: in 2D the cell stress ratio
    /// (cell_stress_ratio.h), that the equations use; else mu_pointwise
    double mu;
    double mu_pointwise; ///< gamma_dot / g = |tau| / P at the point
    double I;          ///< inertial number
    double P;          ///< pressure
    double gamma_dot;  ///< equivalent shear rate
    double phi;        ///< packing fraction phi(I)
  };

  /// Component of omega (or v_x) and of h = ln g in the finite element.
  constexpr unsigned int omega_component = 0;
  constexpr unsigned int h_component     = 1;

  /// The physics of the steady problem, in one place: the r-weight, the
  /// pressure field, the residual and exact Jacobian of the weak forms
  /// (DESIGN section 2) with g = exp(h),
  ///   R_omega(w)  = int (P/g) s^2 grad(omega).grad(w) dV,
  ///   R_h(psi)    = int g grad(h).grad(psi) + (g - g_loc(mu, P)) psi / xi^2 dV,
  /// s = r (axisymmetric) or 1, dV = s dx, mu = s |grad omega| / g;
  /// the local model has R_omega only, with the regularised viscosity
  /// eta(gamma_dot, P) of Rheology::local_viscosity in place of P/g; and the
  /// derived fields (mu, I, gamma_dot, phi) of post-processing.
  ///
  /// It holds a reference to the parameters, which the continuation moves
  /// (non-local amplitude, yield-stress regularisation).
  template <int dim>
  class Physics
  {
  public:
    explicit Physics(const ProblemParameters &parameters);

    /// The r-weight s of every integral: r (axisymmetric), 1 (cartesian).
    /// Cells, faces, residual, Jacobian, torques and output all use it.
    double radial_weight(const dealii::Point<dim> &p) const;

    /// P = max(P_top + phi rho_s g (H - z), P_floor) with gravity along the
    /// last coordinate (2D, 1D cartesian); P_top in 1D radial scenes.
    double pressure(const dealii::Point<dim> &p) const;
    /// P_top: the confining pressure, plus on a free surface under gravity
    /// (2D) the surcharge Free surface surcharge x phi rho_s g d.
    double top_pressure() const;
    /// The free-surface surcharge [Pa] (0 where it does not apply).
    double surcharge() const;

    bool nonlocal() const;

    /// Residual (into @p rhs) and, if @p matrix, the exact Jacobian of the
    /// weak forms at @p u. @p constraints: distributed with them if given,
    /// plain sums (for reactions and finite-difference tests) if not.
    /// @p frozen_stress: the stress ratio is that of this state (omega, h),
    /// the fluidity equation is then linear in g. Loops over locally owned
    /// cells only. Sets hit_jop_cap.
    /// @p rigid_lift (2D): omega is @p u plus this piecewise-constant lift
    /// (the rigid speeds of DiscreteProblem::recentre), for @p u and
    /// @p frozen_stress alike; its gradient is summed as differences from
    /// the cell's first value, so that it is exactly 0 where a cell rotates
    /// rigidly, whatever its speed.
    template <typename MatrixType, typename VectorType>
    void assemble(const dealii::DoFHandler<dim, dim>             &dof_handler,
                  const dealii::FiniteElement<dim, dim>          &fe,
                  const VectorType                               &u,
                  const dealii::AffineConstraints<double>        *constraints,
                  MatrixType                                     *matrix,
                  VectorType                                     &rhs,
                  const VectorType *frozen_stress = nullptr,
                  const VectorType *rigid_lift    = nullptr) const;

    /// Derived fields at a point from omega (absolute), grad omega and h;
    /// mu = mu_pointwise there (CellFields sets the cell stress ratio).
    PointValues derive(const dealii::Point<dim>     &x,
                       double                        omega,
                       const dealii::Tensor<1, dim> &grad_omega,
                       double                        h) const;

    /// mu = sqrt(a^2 + delta^2), a = s |grad omega| / g, g = exp(h): the
    /// pointwise stress ratio of the fluidity source; delta keeps d mu / d
    /// grad omega smooth where grad omega = 0 (rigid rotation); its effect
    /// on mu is below delta^2 / (2 mu) ~ 1e-24 wherever mu matters.
    static double stress_ratio(double                        s,
                               const dealii::Tensor<1, dim> &grad_omega,
                               double                        h);
    static constexpr double mu_smoothing = 1e-12;
    /// Width of the cell stress ratio (cell_stress_ratio.h) in e-folds, 0
    /// where it is not used (1D).
    double cell_stress_ratio_width() const;

    /// Whether the last assembly met the Jop cap just below mu_2.
    mutable bool hit_jop_cap = false;

    /// Test the fluidity equation with psi / g (its Riccati form in
    /// h = ln g) instead of psi.
    bool logarithmic_rows = false;

    /// Non-local model: body sources (f_omega, f_h) subtracted from the
    /// residual as int f_c phi dV (manufactured solutions); none if null.
    const dealii::Function<dim, double> *forcing = nullptr;

  private:
    const ProblemParameters &params;
  };
} // namespace granulo::fem

#endif
