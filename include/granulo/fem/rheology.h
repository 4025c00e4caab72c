#ifndef GRANULO_FEM_RHEOLOGY_H
#define GRANULO_FEM_RHEOLOGY_H

#include <cmath>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::fem
{
  /// A value with its derivative with respect to the function's argument.
  struct ValueAndDerivative
  {
    double value;
    double derivative;
  };

  /// The local mu(I) law, the local fluidity and the cooperativity length of
  /// the non-local granular fluidity model (DESIGN section 2).
  ///
  /// Two places are not smooth and get a documented remedy:
  /// - |mu - mu_s| in 1/xi^2 is replaced by sqrt((mu - mu_s)^2 + eps^2) with
  ///   eps = "Stress ratio smoothing" (a relative change of 1/xi^2 below
  ///   (eps/|mu - mu_s|)^2 away from mu_s), so the Jacobian is continuous.
  /// - with the Jop law I(mu) diverges at mu_2; above mu_2 - delta (delta =
  ///   "Jop cap" (mu_2 - mu_s)) I(mu) continues linearly, which keeps Newton
  ///   iterates that overshoot mu_2 finite. A converged solution that reaches
  ///   the cap is flagged by the solver.
  /// The kink of g_loc at mu_s is kept: it is where the physics has it, and
  /// Newton converges through it.
  struct Rheology
  {
    enum class Model
    {
      local,
      nonlocal
    };
    enum class Law
    {
      jop,
      linear
    };

    Model  model = Model::nonlocal;
    Law    law   = Law::linear;
    double mu_s  = 0.3819;
    double mu_2  = 0.6435;
    double I_0   = 0.279;
    double b     = 0.9377;
    double A     = 0.48;
    double nu    = 0.5;
    double phi_max = 0.595;
    double phi_min = 0.557;
    double stress_ratio_smoothing = 1e-9;
    double jop_cap                = 1e-6;
    /// Local model only: inertial number below which the yield stress is
    /// regularised (stress ratio mu(I) I / sqrt(I^2 + I_reg^2)).
    double local_regularisation = 1e-8;

    /// Grain diameter and density, needed to make I dimensionless.
    double d     = 2e-3;
    double rho_s = 2450.;

    /// Subsection "Rheology", for deal.II's ParameterHandler or granulo's
    /// own core::ParameterHandler (rheology.templates.h).
    template <typename Handler>
    static void declare_parameters(Handler &prm);
    /// Reads subsection "Rheology"; @p filename is used in error messages.
    template <typename Handler>
    void parse_parameters(Handler &prm, const std::string &filename);

    /// Inverse of the time scale d / sqrt(P / rho_s).
    double inverse_time_scale(const double P) const
    {
      return std::sqrt(P / rho_s) / d;
    }

    /// mu(I) of the chosen law.
    double mu_of_I(const double I) const
    {
      if (law == Law::linear)
        return mu_s + b * I;
      return mu_s + (mu_2 - mu_s) * I / (I_0 + I);
    }

    /// d mu / d I.
    double dmu_dI(const double I) const
    {
      if (law == Law::linear)
        return b;
      return (mu_2 - mu_s) * I_0 / ((I_0 + I) * (I_0 + I));
    }

    /// I(mu) for mu > mu_s, zero below, with the Jop cap described above.
    ValueAndDerivative inertial_number(const double mu) const
    {
      if (mu <= mu_s)
        return {0., 0.};
      if (law == Law::linear)
        return {(mu - mu_s) / b, 1. / b};
      const double mu_cap = mu_2 - jop_cap * (mu_2 - mu_s);
      const double m      = std::min(mu, mu_cap);
      const double value  = I_0 * (m - mu_s) / (mu_2 - m);
      const double slope  = I_0 * (mu_2 - mu_s) / ((mu_2 - m) * (mu_2 - m));
      return {value + slope * (mu - m), slope};
    }

    /// g_loc(mu, P) = sqrt(P / (rho_s d^2)) I(mu) / mu, and d g_loc / d mu.
    ValueAndDerivative local_fluidity(const double mu, const double P) const
    {
      if (mu <= mu_s)
        return {0., 0.};
      const double               C = inverse_time_scale(P);
      const ValueAndDerivative   I = inertial_number(mu);
      return {C * I.value / mu, C * (I.derivative * mu - I.value) / (mu * mu)};
    }

    /// 1/xi^2 = |mu - mu_s|^(2 nu) / (A d)^2 (smoothed), and its derivative.
    ValueAndDerivative inverse_xi_squared(const double mu) const
    {
      const double x   = mu - mu_s;
      const double eps = stress_ratio_smoothing;
      const double s2  = x * x + eps * eps;
      const double Ad2 = A * d * A * d;
      const double v   = std::pow(s2, nu) / Ad2;
      return {v, 2. * nu * x * v / s2};
    }

    /// Packing fraction phi(I) = phi_max - (phi_max - phi_min) I.
    double packing_fraction(const double I) const
    {
      return phi_max - (phi_max - phi_min) * I;
    }

    /// Local model: effective viscosity eta = P mu_reg / gamma_dot with the
    /// regularised stress ratio mu_reg = mu(I) I / sqrt(I^2 + I_reg^2),
    /// written so that it is finite at gamma_dot = 0; returns eta and
    /// d eta / d gamma_dot.
    ValueAndDerivative local_viscosity(const double gamma_dot,
                                       const double P) const
    {
      const double C   = inverse_time_scale(P);
      const double I   = gamma_dot / C;
      const double r   = std::sqrt(I * I + local_regularisation *
                                             local_regularisation);
      const double mu  = mu_of_I(I);
      const double eta = P * mu / (C * r);
      // d/dI [mu(I)/r(I)] = mu'/r - mu I / r^3
      const double deta_dI = P / C * (dmu_dI(I) / r - mu * I / (r * r * r));
      return {eta, deta_dI / C};
    }

    std::string model_name() const
    {
      return model == Model::local ? "local" : "nonlocal";
    }
    std::string law_name() const
    {
      return law == Law::jop ? "jop" : "linear";
    }
  };
} // namespace granulo::fem

#endif
