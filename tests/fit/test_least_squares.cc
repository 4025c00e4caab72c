// The least-squares driver (Eigen's Levenberg-Marquardt) on problems with
// closed-form answers: its evaluation log (what a profile fit prints on
// stderr, one line per forward solve).

#include <granulo/fit/least_squares.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

using namespace granulo;

namespace
{
  /// y_i = a t_i with a = 2 exactly, t_i = 1 .. 10, a fitted in ln a from 0.5:
  /// the least-squares a is sum t y / sum t^2 = 2 (zero residual).
  fit::LeastSquaresProblem proportional(std::vector<double> &t, std::vector<double> &y)
  {
    for (int i = 1; i <= 10; ++i)
      {
        t.push_back(i);
        y.push_back(2. * i);
      }
    fit::LeastSquaresProblem p;
    p.names       = {"a"};
    p.start       = {0.5};
    p.log_scale   = {true};
    p.lower       = {1e-3};
    p.upper       = {1e3};
    p.n_residuals = t.size();
    p.residuals   = [&t, &y](const std::vector<double> &a, std::vector<double> &r) {
      for (std::size_t i = 0; i < t.size(); ++i)
        r[i] = a[0] * t[i] - y[i];
      return true;
    };
    return p;
  }
} // namespace

// Every evaluation is reported once, numbered 1, 2, ... in order, with the
// values the residuals were evaluated at and their sum of squares
// (recomputed here from the values); the first is the start, the last the
// optimum (the fresh Jacobian for the intervals), and the count is the
// result's evaluation count.
TEST(LeastSquares, EvaluationLog)
{
  std::vector<double>               t, y;
  auto                              problem = proportional(t, y);
  std::vector<fit::EvaluationRecord> log;
  problem.on_evaluation = [&](const fit::EvaluationRecord &e) { log.push_back(e); };
  const auto result     = fit::solve_least_squares(problem, "test");
  ASSERT_TRUE(result.converged) << result.status;
  EXPECT_NEAR(result.values[0], 2., 1e-8);
  ASSERT_EQ(log.size(), result.evaluations);
  ASSERT_GE(log.size(), 5u);
  for (std::size_t k = 0; k < log.size(); ++k)
    {
      EXPECT_EQ(log[k].number, k + 1);
      EXPECT_TRUE(log[k].ok);
      ASSERT_EQ(log[k].values.size(), 1u);
      double s = 0;
      for (std::size_t i = 0; i < t.size(); ++i)
        s += std::pow(log[k].values[0] * t[i] - y[i], 2);
      EXPECT_NEAR(log[k].misfit, s, 1e-12 * (1. + s)) << k;
    }
  EXPECT_EQ(log.front().purpose, "start");
  EXPECT_DOUBLE_EQ(log.front().values[0], 0.5);
  EXPECT_EQ(log.back().purpose, "optimum");
  EXPECT_NEAR(log.back().values[0], 2., 1e-8);
  EXPECT_EQ(log[log.size() - 2].purpose, "optimum column 1");
  // a Jacobian is its base point and one shifted point per parameter
  for (std::size_t k = 0; k + 1 < log.size(); ++k)
    {
      if (log[k].purpose == "Jacobian")
        {
          EXPECT_EQ(log[k + 1].purpose, "Jacobian column 1");
        }
    }
}

// A failed evaluation is reported as failed (no misfit) and counts.
TEST(LeastSquares, EvaluationLogReportsFailures)
{
  std::vector<double> t, y;
  auto                problem = proportional(t, y);
  const auto          model   = problem.residuals;
  // the model fails above a = 1.5: the optimum a = 2 is out of reach
  problem.residuals = [model](const std::vector<double> &a, std::vector<double> &r) {
    return a[0] <= 1.5 && model(a, r);
  };
  problem.max_evaluations = 30;
  unsigned int failed = 0, n = 0;
  problem.on_evaluation   = [&](const fit::EvaluationRecord &e) {
    ++n;
    EXPECT_EQ(e.ok, e.values[0] <= 1.5) << e.values[0];
    failed += !e.ok;
  };
  const auto result = fit::solve_least_squares(problem, "test");
  EXPECT_EQ(n, result.evaluations);
  EXPECT_GT(failed, 0u);
}

// The step bound (LeastSquaresProblem::step_bound, in e-folds of a
// log-scale parameter), first step. From a = 0.5 the Gauss-Newton step in
// ln a of the proportional model is (2 - 0.5)/0.5 = 3 e-folds (to 0.5 e^3 =
// 10.04), and MINPACK's own first trust radius takes it whole; a bound of 1
// keeps the first step within one e-fold (MINPACK's lmpar puts it within
// 10 % of the radius, bound / 1.1: 0.82 - 1 e-fold), and the fit still
// reaches a = 2. (A profile fit in the 2D thesis cell went from A = 0.48 to
// the bound 1e-3 in its first step: a failed forward solve of 83 s.)
TEST(LeastSquares, InitialStepBound)
{
  for (const double bound : {0., 1.})
    {
      std::vector<double> t, y;
      auto                problem = proportional(t, y);
      problem.step_bound          = bound;
      std::vector<double> steps;
      problem.on_evaluation = [&](const fit::EvaluationRecord &e) {
        if (e.purpose == "step")
          steps.push_back(e.values[0]);
      };
      const auto result = fit::solve_least_squares(problem, "test");
      ASSERT_TRUE(result.converged) << result.status;
      EXPECT_NEAR(result.values[0], 2., 1e-8) << bound;
      ASSERT_FALSE(steps.empty());
      if (bound == 0.)
        EXPECT_NEAR(steps[0], 0.5 * std::exp(3.), 1e-5 * steps[0]) // (finite-difference Jacobian)
          << "MINPACK's own first step";
      else
        {
          EXPECT_LE(std::log(steps[0] / 0.5), 1. + 1e-9) << "the bounded first step " << steps[0];
          EXPECT_GE(std::log(steps[0] / 0.5), 0.8) << "the bounded first step " << steps[0];
        }
    }
}

// The step bound, every step. y_i = a t_i + b, t_i = 1 .. 10, with a = 200,
// b = 5 exactly; a fitted in ln a from 0.5 (6 e-folds away), b linearly
// from 1 (4 units of |start| away), a bounded to [1e-3, 300]. MINPACK
// doubles its trust radius after every step that goes as predicted, so
// with only the first step bounded the later ones grow: a = 0.5, 1.31,
// 9.5 (2 e-folds), then a trial of 4 e-folds, to 521 before the bound (the
// linearised step in ln a from a ~ 10 towards 200 is (200 - a)/a = 20
// e-folds), i.e. to the bound a = 300. With step_bound = 1 every trial
// step, measured from the point whose Jacobian it came from, is at most 1
// in the scaled norm sqrt(d ln a^2 + (d b / |b_start|)^2), no evaluation
// reaches a bound, and the fit still ends at the exact a, b. (With
// MINPACK's own radius the first step already clips at the bound and the
// fit fails there: a singular Jacobian.)
TEST(LeastSquares, EveryStepBound)
{
  std::vector<double> t, y;
  for (int i = 1; i <= 10; ++i)
    {
      t.push_back(i);
      y.push_back(200. * i + 5.);
    }
  for (const double bound : {0., 1.})
    {
      fit::LeastSquaresProblem p;
      p.names       = {"a", "b"};
      p.start       = {0.5, 1.};
      p.log_scale   = {true, false};
      p.lower       = {1e-3, -1e6};
      p.upper       = {300., 1e6};
      p.n_residuals = t.size();
      p.residuals   = [&](const std::vector<double> &q, std::vector<double> &r) {
        for (std::size_t i = 0; i < t.size(); ++i)
          r[i] = q[0] * t[i] + q[1] - y[i];
        return true;
      };
      p.max_evaluations = 400;
      p.step_bound      = bound;
      std::vector<double> base;
      double              longest = 0, largest_a = 0;
      unsigned int        steps   = 0;
      p.on_evaluation = [&](const fit::EvaluationRecord &e) {
        largest_a = std::max(largest_a, e.values[0]);
        if (e.purpose == "Jacobian")
          base = e.values;
        if (e.purpose != "step")
          return;
        ASSERT_EQ(base.size(), 2u);
        const double length = std::hypot(std::log(e.values[0] / base[0]), e.values[1] - base[1]);
        longest             = std::max(longest, length);
        ++steps;
      };
      const auto result = fit::solve_least_squares(p, "test");
      if (bound == 0.)
        {
          // MINPACK's own first step (to a = 1e4) clips at the bound, where
          // the Jacobian column of a is 0
          EXPECT_EQ(largest_a, 300.) << "MINPACK's own radius";
          continue;
        }
      ASSERT_TRUE(result.converged) << result.status;
      EXPECT_NEAR(result.values[0], 200., 1e-6 * 200.);
      EXPECT_NEAR(result.values[1], 5., 1e-4);
      EXPECT_LE(longest, bound * (1. + 1e-9)) << "every step within the bound";
      EXPECT_LT(largest_a, 300.) << "no evaluation at the bound";
      EXPECT_GE(steps, 6u) << "6 e-folds of a in steps of at most one";
    }
}

// A large-residual problem (the model cannot fit the data): r_i =
// exp(-a t_i) - 3 exp(-t_i^2), 60 points t in [0.05, 3], a fitted in ln a
// from a = 1. Gauss-Newton converges linearly there, each step overshooting
// the last by half (a rate of -0.48, measured), and MINPACK's tolerances
// take many evaluations. With step_tolerance_in_standard_errors = 0.01 the
// fit stops when a step is below 1 % of the standard error of ln a, within
// 1 % of it of the optimum that a golden-section search of the misfit (an
// independent method) finds, in fewer evaluations.
TEST(LeastSquares, StopsWithinOnePercentOfTheStandardError)
{
  std::vector<double> t;
  for (int i = 0; i < 60; ++i)
    t.push_back(0.05 + 2.95 * i / 59.);
  auto residuals = [&t](const double x, std::vector<double> &r) {
    for (std::size_t i = 0; i < t.size(); ++i)
      r[i] = std::exp(-t[i] * std::exp(x)) - 3. * std::exp(-t[i] * t[i]);
  };
  auto misfit = [&](const double x) {
    std::vector<double> r(t.size());
    residuals(x, r);
    double s = 0;
    for (const double v : r)
      s += v * v;
    return s;
  };
  // golden section on [-3, 1] (the misfit has one minimum there)
  double lo = -3., hi = 1.;
  const double g = (std::sqrt(5.) - 1.) / 2.;
  while (hi - lo > 1e-12)
    {
      const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
      (misfit(a) < misfit(b) ? hi : lo) = (misfit(a) < misfit(b) ? b : a);
    }
  const double x_opt = 0.5 * (lo + hi);
  // standard error of ln a at the optimum: s^2 / J^T J, J by central differences
  double       JTJ = 0;
  {
    std::vector<double> rp(t.size()), rm(t.size());
    residuals(x_opt + 1e-6, rp);
    residuals(x_opt - 1e-6, rm);
    for (std::size_t i = 0; i < t.size(); ++i)
      JTJ += std::pow((rp[i] - rm[i]) / 2e-6, 2);
  }
  const double sigma = std::sqrt(misfit(x_opt) / (t.size() - 1) / JTJ);
  ASSERT_GT(sigma, 0.);

  std::map<double, unsigned int> evaluations;
  for (const double tolerance : {0., 0.01})
    {
      fit::LeastSquaresProblem p;
      p.names       = {"a"};
      p.start       = {1.};
      p.log_scale   = {true};
      p.lower       = {1e-6};
      p.upper       = {1e6};
      p.n_residuals = t.size();
      p.residuals   = [&](const std::vector<double> &a, std::vector<double> &r) {
        residuals(std::log(a[0]), r);
        return true;
      };
      p.step_tolerance_in_standard_errors = tolerance;
      const auto result                   = fit::solve_least_squares(p, "test");
      ASSERT_TRUE(result.converged) << result.status;
      EXPECT_LE(std::abs(std::log(result.values[0]) - x_opt), 0.01 * sigma)
        << "tolerance " << tolerance << ": ln a = " << std::log(result.values[0])
        << ", optimum " << x_opt << ", sigma " << sigma;
      // the interval is the Jacobian's at the optimum either way
      EXPECT_NEAR(result.parameters[0].standard_error, sigma, 0.01 * sigma) << tolerance;
      if (tolerance > 0)
        {
          EXPECT_NE(result.status.find("less than 0.01 of its standard error"), std::string::npos)
            << result.status;
        }
      evaluations[tolerance] = result.evaluations;
    }
  EXPECT_LT(evaluations[0.01], evaluations[0.]);
}
