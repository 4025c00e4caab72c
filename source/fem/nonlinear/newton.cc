#include <granulo/fem/newton.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

namespace granulo::fem::newton
{
  double step(NonlinearProblem &problem,
              const Frozen      frozen,
              const double      tolerance,
              double           &norm,
              StepDiagnostics  *diagnostics)
  {
    using VectorType   = NonlinearProblem::VectorType;
    VectorType &solution = problem.solution();
    VectorType  residual(solution.size());
    problem.assemble_jacobian(solution, frozen, residual);
    norm = problem.residual_norm(residual, solution);
    if (diagnostics)
      {
        const auto fields = problem.residual_norms_by_field(residual, solution);
        diagnostics->omega_residual        = fields.first;
        diagnostics->log_fluidity_residual = fields.second;
      }
    if (norm < tolerance)
      return 0.;

    VectorType delta(solution.size());
    if (!problem.solve_linearised(frozen, residual, delta))
      return -1.;
    // largest corrections of omega and of ln g, over all processes
    double d[2] = {0., 0.};
    for (unsigned int i = 0; i < delta.size(); ++i)
      {
        const bool h = problem.is_log_fluidity(i);
        d[h] = std::max(d[h], std::abs(delta[i]));
      }
    const double largest_log_fluidity_step = problem.max_over_processes(d[1]);
    if (diagnostics)
      {
        diagnostics->omega_correction =
          problem.max_over_processes(d[0]) / problem.velocity_scale();
        diagnostics->log_fluidity_correction = largest_log_fluidity_step;
      }

    const double merit0 = problem.merit(residual);
    // Backtracking (Armijo) on the scaled residual; if no step length gives
    // a decrease, the one with the smallest residual is taken (a
    // non-monotone step, which lets the iteration move the yield point
    // across the kink of g_loc).
    VectorType trial(solution.size()), R_trial(solution.size()),
      scaled_delta(solution.size());
    double best_alpha = 0., best_norm = std::numeric_limits<double>::infinity();
    double alpha = 1.;
    // With the omega solve, a trial is (ln g - alpha d ln g, omega(ln g)):
    // the omega of the linearisation is wrong by far more than the step
    // where ln g changes by many e-folds (a creeping tail going rigid).
    // A step that changes ln g by less than 1 keeps the linearisation
    // good enough (and saves the extra solves).
    const bool project_omega = frozen == Frozen::none &&
                               problem.solve_omega_in_line_search() &&
                               largest_log_fluidity_step > 1.;
    VectorType best_trial;
    const timing::Scope line_search_scope("line search (incl. its assembly, solves)");
    for (unsigned int k = 0; k < 12; ++k, alpha *= 0.5)
      {
        scaled_delta.equ(alpha, delta);
        trial = solution;
        trial -= scaled_delta;
        if (!problem.all_finite(trial))
          continue;
        if (project_omega)
          {
            // the omega equation is linear in omega at fixed g: one step
            // with ln g frozen solves it
            const timing::Scope omega_scope("line search/omega solves (assembly, solve)");
            problem.assemble_jacobian(trial, Frozen::log_fluidity, R_trial,
                                      nullptr, false);
            VectorType d_omega(solution.size());
            if (!problem.solve_linearised(Frozen::log_fluidity, R_trial,
                                          d_omega))
              continue;
            trial -= d_omega;
            if (!problem.all_finite(trial))
              continue;
          }
        problem.assemble_residual(trial, frozen, R_trial);
        const double n = problem.merit(R_trial);
        if (n < best_norm)
          {
            best_norm  = n;
            best_alpha = alpha;
            if (project_omega)
              best_trial = trial;
          }
        // The root mean square merit reaches round-off while the relative
        // residual of small omega values can still fall: a step that
        // decreases either is accepted.
        if (!problem.line_search() || n <= (1. - 1e-4 * alpha) * merit0 ||
            problem.residual_norm(R_trial, trial) <=
              (1. - 1e-4 * alpha) * norm)
          {
            best_alpha = alpha;
            if (project_omega)
              best_trial = trial;
            break;
          }
      }
    if (best_alpha == 0.)
      return -1.;
    if (project_omega)
      {
        solution = best_trial;
        return best_alpha;
      }
    scaled_delta.equ(best_alpha, delta);
    solution -= scaled_delta;
    return best_alpha;
  }

  SolveReport iterate(NonlinearProblem  &problem,
                      const double       tolerance,
                      const unsigned int max_iterations,
                      const bool         give_up_when_stalled)
  {
    // Tiny line-search steps in a row: the iterate is stuck far from the
    // solution, and the remaining budget would be spent without progress.
    constexpr double       tiny_step        = 1. / 64;
    constexpr unsigned int stalled_in_a_row = 4;
    unsigned int           tiny_steps       = 0;
    SolveReport            report;
    double                 norm = 0;
    for (unsigned int it = 0;; ++it)
      {
        problem.recentre();
        // (diagnostics on every process: they are collective, verbose()
        // is true on one)
        StepDiagnostics diagnostics;
        const double    alpha =
          step(problem, Frozen::none, it < max_iterations ? tolerance : 1e300,
               norm, &diagnostics);
        report.residual_history.push_back(norm);
        if (problem.verbose())
          {
            std::cout << "  Newton iteration " << std::setw(2) << it
                      << ": residual " << std::scientific
                      << std::setprecision(3) << norm;
            if (problem.nonlocal())
              std::cout << " (omega " << diagnostics.omega_residual
                        << ", ln g " << diagnostics.log_fluidity_residual
                        << ")";
            if (alpha > 0)
              {
                std::cout << "  step " << std::defaultfloat << alpha;
                if (problem.nonlocal())
                  std::cout << std::scientific << std::setprecision(2)
                            << " of max |d omega|/v "
                            << diagnostics.omega_correction << ", |d ln g| "
                            << diagnostics.log_fluidity_correction;
              }
            std::cout << std::endl;
          }
        if (alpha <= 0)
          break;
        report.step_lengths.push_back(alpha);
        report.iterations = it + 1;
        tiny_steps        = alpha < tiny_step ? tiny_steps + 1 : 0;
        if (give_up_when_stalled && tiny_steps == stalled_in_a_row)
          {
            report.failure_reason =
              "Newton stalled: " + std::to_string(stalled_in_a_row) +
              " line-search steps below " + format_number(tiny_step) +
              " in a row (last residual " + format_number(norm) + ")";
            return report;
          }
      }
    report.converged = norm < tolerance;
    if (!report.converged)
      report.failure_reason = not_converged("Newton", "iterations", tolerance,
                                            max_iterations, norm);
    return report;
  }
} // namespace granulo::fem::newton
