#ifndef GRANULO_FIT_LEAST_SQUARES_H
#define GRANULO_FIT_LEAST_SQUARES_H

#include <functional>
#include <string>
#include <vector>

namespace granulo::fit
{
  /// One evaluation of the residuals as the optimiser asked for it, for a
  /// progress log (LeastSquaresProblem::on_evaluation).
  struct EvaluationRecord
  {
    unsigned int        number = 0; ///< 1, 2, ... in the order of the calls
    /// start | step | Jacobian | Jacobian column K | optimum | optimum column K
    /// (Levenberg-Marquardt's first point, a trial step, the base point and
    /// the shifted points of a finite-difference Jacobian, and the fresh
    /// Jacobian at the optimum for the intervals)
    std::string         purpose;
    std::vector<double> values; ///< natural values
    bool                ok     = false;
    double              misfit = 0; ///< sum of squared residuals (if ok)
  };

  /// A weighted non-linear least-squares problem: minimise sum_i r_i(p)^2.
  /// Parameters marked log_scale are fitted in ln p (they must stay
  /// positive, and a multiplicative range such as A in [0.05, 5] is then a
  /// short distance from any start).
  struct LeastSquaresProblem
  {
    std::vector<std::string> names;
    std::vector<double>      start;     ///< natural values
    std::vector<bool>        log_scale; ///< fit in ln p
    /// Bounds of the natural values (the fit variable is clipped to them).
    std::vector<double>      lower, upper;
    unsigned int             n_residuals = 0;
    /// Weighted residuals at natural parameter values @p p; returns false
    /// if the model cannot be evaluated there (for instance a forward solve
    /// that fails): the optimiser then treats the point as a bad step.
    std::function<bool(const std::vector<double> &p, std::vector<double> &r)>
                 residuals;
    /// Budget of residual evaluations (Jacobian columns included).
    unsigned int max_evaluations = 200;
    /// Forward-difference step in the fit variable (ln p or p).
    double       difference_step = 1e-6;
    /// Largest step of Levenberg-Marquardt in the fit variables, the first
    /// and every later one, measured in e-folds (ln p) for log-scale
    /// parameters and in units of |start| for the others (the Euclidean
    /// norm over the parameters in these units; the scaling of the trust
    /// region is then fixed to them): the trust radius is kept at or below
    /// step_bound / 1.1 (MINPACK's lmpar accepts a step within 10 % of the
    /// radius). 0: MINPACK's own radius, 100 times the scaled start at
    /// first (the first step is then the whole Gauss-Newton step, however
    /// long, and clips at a bound) and twice the last step after every
    /// step that went as predicted, so that a run of good steps doubles it
    /// each time and a later step can again jump to a bound.
    double       step_bound = 0;
    /// Stop, converged, when an accepted Gauss-Newton step (one that the
    /// trust region did not shorten) moves every fit variable by less than
    /// this many of its standard errors (from the step's Jacobian and the
    /// new residuals); 0: MINPACK's tolerances only (relative misfit
    /// reduction 1e-8, relative step 1e-6). Where the model cannot fit the
    /// data (a large residual), Gauss-Newton converges linearly, each step
    /// overshooting the last, and those tolerances cost dozens of
    /// evaluations for digits far below the interval.
    double       step_tolerance_in_standard_errors = 0;
    /// Called after every evaluation of residuals (optional).
    std::function<void(const EvaluationRecord &)> on_evaluation;
  };

  /// One fitted parameter with its 95 % confidence interval.
  struct FittedParameter
  {
    std::string name;
    double      value;
    double      ci95_low, ci95_high;
    /// Standard error of the fit variable (of ln p for log-scale ones).
    double      standard_error;
    bool        log_scale;
  };

  struct LeastSquaresResult
  {
    bool                         converged = false;
    std::string                  status;
    std::vector<FittedParameter> parameters;
    std::vector<double>          values;    ///< natural values
    std::vector<double>          residuals; ///< at the optimum
    /// Covariance of the fit variables (ln p or p), row-major n x n.
    std::vector<double>          covariance;
    double                       misfit = 0;       ///< sum of squared residuals
    double                       reduced_chi2 = 0; ///< misfit / (n - p)
    unsigned int                 degrees_of_freedom = 0;
    double                       t_quantile = 0;   ///< Student t, 0.975, n - p
    unsigned int                 evaluations = 0;
  };

  /// Levenberg-Marquardt (Eigen's MINPACK port,
  /// unsupported/Eigen/LevenbergMarquardt) with a forward-difference
  /// Jacobian; then the covariance of the fit variables,
  /// C = s^2 (J^T J)^-1 with s^2 = misfit / (n - p) (the residual variance,
  /// so the intervals hold whether or not the data errors are to scale),
  /// from a fresh Jacobian at the optimum, and 95 % intervals
  /// value +- t_{0.975, n-p} sqrt(C_ii) (Boost.Math Student t), mapped
  /// through exp for log-scale parameters. Throws core::InputError if
  /// n_residuals <= number of parameters. The last evaluation of
  /// problem.residuals is at the optimum.
  LeastSquaresResult solve_least_squares(const LeastSquaresProblem &problem,
                                         const std::string         &context);

  /// 95 % interval of a derived quantity q whose ln (if @p log_q) or value
  /// has gradient @p gradient with respect to the fit variables: the delta
  /// method with the result's covariance and t quantile.
  std::pair<double, double> derived_interval(const LeastSquaresResult &result,
                                             double                    value,
                                             const std::vector<double> &gradient,
                                             bool                      log_q);
} // namespace granulo::fit

#endif
