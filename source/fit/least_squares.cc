#include <granulo/core/input_error.h>
#include <granulo/fit/least_squares.h>

#include <boost/math/distributions/students_t.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granulo::fit
{
  namespace
  {
    /// Eigen functor over the fit variables x (ln p or p).
    struct Functor : Eigen::DenseFunctor<double>
    {
      Functor(const LeastSquaresProblem &problem)
        : Eigen::DenseFunctor<double>(problem.names.size(), problem.n_residuals)
        , problem(problem)
      {}

      std::vector<double> natural(const InputType &x) const
      {
        std::vector<double> p(x.size());
        for (Eigen::Index k = 0; k < x.size(); ++k)
          {
            const double v = problem.log_scale[k] ? std::exp(x[k]) : x[k];
            p[k] = std::clamp(v, problem.lower[k], problem.upper[k]);
          }
        return p;
      }

      /// false if the model failed at x (fvec is then a bad value).
      /// @p purpose: why the optimiser asked (EvaluationRecord::purpose).
      bool evaluate(const InputType &x, ValueType &fvec, const std::string &purpose)
      {
        ++evaluations;
        std::vector<double> r(problem.n_residuals);
        const auto          p  = natural(x);
        const bool          ok = problem.residuals(p, r) && all_finite(r);
        if (problem.on_evaluation)
          {
            EvaluationRecord e;
            e.number  = evaluations;
            e.purpose = purpose;
            e.values  = p;
            e.ok      = ok;
            if (ok)
              for (const double v : r)
                e.misfit += v * v;
            problem.on_evaluation(e);
          }
        fvec.resize(problem.n_residuals);
        if (!ok)
          {
            // A failed evaluation looks like a step that made things much
            // worse, so LM shortens it.
            const double level =
              10. * std::max(1., last_good_norm) / std::sqrt(double(problem.n_residuals));
            fvec.setConstant(level);
            return false;
          }
        for (unsigned int i = 0; i < problem.n_residuals; ++i)
          fvec[i] = r[i];
        last_good_norm = fvec.norm();
        return true;
      }

      int operator()(const InputType &x, ValueType &fvec)
      {
        if (evaluations >= problem.max_evaluations)
          return -1;
        evaluate(x, fvec, evaluations == 0 ? "start" : "step");
        return 0;
      }

      int df(const InputType &x, JacobianType &fjac)
      {
        if (evaluations + x.size() + 1 > problem.max_evaluations)
          return -1;
        ValueType f0, f1;
        evaluate(x, f0, "Jacobian");
        fjac.resize(problem.n_residuals, x.size());
        for (Eigen::Index k = 0; k < x.size(); ++k)
          {
            InputType    xk = x;
            const double h  = problem.difference_step * std::max(1., std::abs(x[k]));
            xk[k] += h;
            evaluate(xk, f1, "Jacobian column " + std::to_string(k + 1));
            fjac.col(k) = (f1 - f0) / h;
          }
        return x.size() + 1;
      }

      static bool all_finite(const std::vector<double> &r)
      {
        for (const double v : r)
          if (!std::isfinite(v))
            return false;
        return true;
      }

      const LeastSquaresProblem &problem;
      unsigned int               evaluations    = 0;
      double                     last_good_norm = 1.;
    };

    // Eigen's LevenbergMarquardt keeps its trust radius (MINPACK's delta)
    // private and offers no setter, and LevenbergMarquardt::minimizeOneStep
    // doubles it after every step that went as predicted. To bound every
    // step, solve_least_squares lowers it between steps, through a pointer
    // to the member taken in an explicit instantiation (where access
    // checking does not apply, [temp.spec.general]): the standard idiom for
    // a private member of a library class, and a compile error, not a
    // silent change, should Eigen rename it.
    using LM = Eigen::LevenbergMarquardt<Functor>;
    struct TrustRadius
    {
      using type = LM::RealScalar LM::*;
      friend type member(TrustRadius);
    };
    template <typename Tag, typename Tag::type pointer>
    struct ExposeMember
    {
      friend typename Tag::type member(Tag) { return pointer; }
    };
    template struct ExposeMember<TrustRadius, &LM::m_delta>;

    /// MINPACK's lmpar accepts a step whose scaled length is within 10 % of
    /// the trust radius: the radius that keeps every step within @p bound.
    double radius_for_step_bound(const double bound) { return bound / 1.1; }

    std::string status_name(const Eigen::LevenbergMarquardtSpace::Status s)
    {
      using namespace Eigen::LevenbergMarquardtSpace;
      switch (s)
        {
          case RelativeReductionTooSmall:
            return "relative reduction of the misfit below tolerance";
          case RelativeErrorTooSmall:
            return "relative change of the parameters below tolerance";
          case RelativeErrorAndReductionTooSmall:
            return "relative change of misfit and parameters below tolerance";
          case CosinusTooSmall:
            return "residuals orthogonal to the Jacobian";
          case TooManyFunctionEvaluation:
          case UserAsked:
            return "evaluation budget exhausted";
          case FtolTooSmall:
          case XtolTooSmall:
          case GtolTooSmall:
            return "tolerance too small, no further improvement possible";
          default:
            return "improper input";
        }
    }
  } // namespace

  LeastSquaresResult solve_least_squares(const LeastSquaresProblem &problem,
                                         const std::string         &context)
  {
    const unsigned int n = problem.names.size();
    if (problem.n_residuals <= n)
      throw core::InputError(context + ": " + std::to_string(problem.n_residuals) +
                             " data points are too few to fit " + std::to_string(n) +
                             " parameter(s) with an interval (need at least " +
                             std::to_string(n + 1) + ")");
    Functor         functor(problem);
    Eigen::VectorXd x(n);
    for (unsigned int k = 0; k < n; ++k)
      x[k] = problem.log_scale[k] ? std::log(problem.start[k]) : problem.start[k];

    LM lm(functor);
    if (problem.step_bound > 0)
      {
        // MINPACK's first trust radius is factor |D x0|: D in natural units
        // (1 per e-fold, 1 per |start|), and the factor that makes it the
        // bound's radius; later radii are capped after every step (below)
        lm.setExternalScaling(true);
        lm.diag().resize(n);
        for (unsigned int k = 0; k < n; ++k)
          lm.diag()[k] = problem.log_scale[k] ? 1. : 1. / std::max(std::abs(problem.start[k]), 1e-12);
        const double scaled_start = lm.diag().cwiseProduct(x).stableNorm();
        const double radius       = radius_for_step_bound(problem.step_bound);
        lm.setFactor(scaled_start > 0 ? radius / scaled_start : radius);
      }
    lm.setMaxfev(problem.max_evaluations);
    lm.setXtol(1e-6);
    lm.setFtol(1e-8);
    using namespace Eigen::LevenbergMarquardtSpace;
    // lm.minimize(x), one accepted step at a time, with the statistical
    // stop of problem.step_tolerance_in_standard_errors
    auto status         = lm.minimizeInit(x);
    bool within_errors  = false;
    if (status != ImproperInputParameters)
      do
        {
          const Eigen::VectorXd before = x;
          status                       = lm.minimizeOneStep(x);
          // the next step within the bound too: minimizeOneStep set the
          // radius to twice this step if it went as predicted
          if (problem.step_bound > 0)
            {
              double &radius = lm.*member(TrustRadius());
              radius         = std::min(radius, radius_for_step_bound(problem.step_bound));
            }
          if (status == Running && problem.step_tolerance_in_standard_errors > 0 &&
              lm.lm_param() == 0. && problem.n_residuals > n)
            {
              const Eigen::MatrixXd JTJ = lm.jacobian().transpose() * lm.jacobian();
              Eigen::FullPivLU<Eigen::MatrixXd> lu(JTJ);
              if (lu.isInvertible())
                {
                  const Eigen::MatrixXd C =
                    lm.fvec().squaredNorm() / (problem.n_residuals - n) * lu.inverse();
                  within_errors = true;
                  for (unsigned int k = 0; k < n; ++k)
                    within_errors = within_errors &&
                                    std::abs(x[k] - before[k]) <=
                                      problem.step_tolerance_in_standard_errors *
                                        std::sqrt(std::max(0., C(k, k)));
                }
            }
        }
      while (status == Running && !within_errors);

    LeastSquaresResult result;
    std::ostringstream within;
    within << "the last Gauss-Newton step moved every parameter by less than "
           << problem.step_tolerance_in_standard_errors << " of its standard error";
    result.status    = within_errors ? within.str() : status_name(status);
    result.converged = within_errors || status == RelativeReductionTooSmall ||
                       status == RelativeErrorTooSmall ||
                       status == RelativeErrorAndReductionTooSmall ||
                       status == CosinusTooSmall || status == FtolTooSmall ||
                       status == XtolTooSmall || status == GtolTooSmall;

    // Fresh residuals and Jacobian at the optimum for the covariance.
    Eigen::MatrixXd J;
    Eigen::VectorXd f;
    bool            ok = true;
    if (result.converged)
      {
        // the optimum is evaluated last, so that a caller's model state
        // (e.g. a forward solver) is that of the optimum afterwards
        Functor                         final_functor(problem);
        final_functor.evaluations = functor.evaluations; // the numbering goes on
        std::vector<Functor::ValueType> shifted(n);
        std::vector<double>             steps(n);
        for (unsigned int k = 0; ok && k < n; ++k)
          {
            Eigen::VectorXd xk = x;
            steps[k]           = problem.difference_step * std::max(1., std::abs(x[k]));
            xk[k] += steps[k];
            ok = final_functor.evaluate(xk, shifted[k], "optimum column " + std::to_string(k + 1));
          }
        {
          Functor::ValueType f0;
          ok = ok && final_functor.evaluate(x, f0, "optimum");
          f  = f0;
        }
        J.resize(problem.n_residuals, n);
        for (unsigned int k = 0; ok && k < n; ++k)
          J.col(k) = (shifted[k] - f) / steps[k];
        functor.evaluations = final_functor.evaluations;
        if (!ok)
          {
            result.converged = false;
            result.status    = "the model failed next to the optimum";
          }
      }
    result.evaluations = functor.evaluations;
    const auto p       = functor.natural(x);
    result.values      = p;
    if (!result.converged)
      return result;

    result.residuals.assign(f.data(), f.data() + f.size());
    result.misfit             = f.squaredNorm();
    result.degrees_of_freedom = problem.n_residuals - n;
    result.reduced_chi2       = result.misfit / result.degrees_of_freedom;
    const Eigen::MatrixXd JTJ = J.transpose() * J;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(JTJ);
    if (!lu.isInvertible())
      {
        result.converged = false;
        result.status    = "the data do not determine every parameter (singular Jacobian)";
        return result;
      }
    const Eigen::MatrixXd C = result.reduced_chi2 * lu.inverse();
    result.covariance.assign(n * n, 0.);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        result.covariance[i * n + j] = C(i, j);
    const boost::math::students_t t(result.degrees_of_freedom);
    result.t_quantile = boost::math::quantile(t, 0.975);
    for (unsigned int k = 0; k < n; ++k)
      {
        FittedParameter q;
        q.name           = problem.names[k];
        q.value          = p[k];
        q.log_scale      = problem.log_scale[k];
        q.standard_error = std::sqrt(std::max(0., C(k, k)));
        const double w   = result.t_quantile * q.standard_error;
        if (q.log_scale)
          {
            q.ci95_low  = std::exp(x[k] - w);
            q.ci95_high = std::exp(x[k] + w);
          }
        else
          {
            q.ci95_low  = x[k] - w;
            q.ci95_high = x[k] + w;
          }
        result.parameters.push_back(q);
      }
    return result;
  }

  std::pair<double, double> derived_interval(const LeastSquaresResult &result,
                                             const double              value,
                                             const std::vector<double> &gradient,
                                             const bool                log_q)
  {
    const std::size_t n   = gradient.size();
    double            var = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        var += gradient[i] * result.covariance[i * n + j] * gradient[j];
    const double w = result.t_quantile * std::sqrt(std::max(0., var));
    if (log_q)
      return {value * std::exp(-w), value * std::exp(w)};
    return {value - w, value + w};
  }
} // namespace granulo::fit
