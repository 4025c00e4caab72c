#include <granulo/fem/continuation.h>
#include <granulo/fem/fluidity_predictor.h>
#include <granulo/fem/newton.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>

namespace granulo::fem::continuation
{
  using VectorType = NonlinearProblem::VectorType;

  SolveReport solve_nonlocal(NonlinearProblem                &problem,
                             const NonlinearSolverParameters &solver,
                             const double                     A_target,
                             const double                     grain_diameter,
                             const bool                       shorten_on_rejection,
                             const double                     stage_tolerance)
  {
    // Continuation along a path t in [0, 1] that starts from an easy
    // problem and ends at the requested one, both geometrically in t:
    // - the non-local amplitude A starts at A_start = 0.08 gap/d, where the
    //   cooperativity length is of the order of the gap and the fluidity is
    //   smooth and close to the uniform initial guess;
    // - the wall speeds start scaled so that the mean inertial number of the
    //   initial guess lies in [1e-3, 3e-3]: creeping flows (mu near mu_s,
    //   where g_loc and xi have their kinks) and near-mu_2 Jop flows are
    //   reached from a moderate flow.
    // When the speeds change by a factor rho, omega and g are both scaled
    // by rho: the stress ratio, hence the stress field, is kept, which is
    // exact where mu(I) is flat (creep) and a good predictor elsewhere.
    // The step in t adapts: it shrinks when a stage fails (restarted from
    // the last converged solution) and grows when a stage converges fast.
    const double gap     = problem.gap();
    double       A_start = std::max(A_target, 0.08 * gap / grain_diameter);
    const double initial_inertial_number = problem.initial_inertial_number();
    const double speed_start =
      std::clamp(initial_inertial_number, 1e-3, 3e-3) / initial_inertial_number;
    if (A_start == A_target && std::abs(std::log(speed_start)) < 1e-12)
      return newton::iterate(problem, solver.tolerance, solver.max_iterations);

    // First, where the path would start by raising the wall speeds (slow
    // walls: the initial guess's mean inertial number below 1e-3): Newton
    // at the requested A and speeds from ln g of the local rheology at the
    // Newtonian shear rate (set_local_initial_guess), if that start's
    // scaled residual is at most 4. On the split-bottom example 9
    // iterations on the start mesh against 17 for the two-stage
    // continuation from the uniform guess (and 20 for Newton from the
    // uniform guess at A): the continuation's first stage spends its steps
    // raising ln g by ~0.45 e-folds each towards g_loc in the sheared band,
    // which this start already has. The gates, measured: the start's
    // residual is 0.15 - 3.3 where Newton from it converges (fill heights
    // 30 - 68 mm, A = 0.3 - 5, walls at 1e-2 rad/s, the fixed 20 x 15
    // cell), 6.2 and 40 on the coarse cell at A = 0.1 (d = 1 mm) and at A =
    // 0.05, where it wanders (residual 411 after 150 iterations); at 1 and
    // 10 rad/s (speeds kept or lowered) it converges in 48 - 92 iterations
    // or stalls (54 iterations, then the continuation: 220 against 166).
    SolveReport total;
    if (solver.local_start && speed_start > 1. + 1e-12)
      {
        problem.set_speed_factor(1.);
        problem.set_amplitude(A_target);
        if (problem.set_local_initial_guess())
          {
            VectorType R(problem.solution().size());
            problem.assemble_jacobian(problem.solution(), Frozen::none, R);
            const double start_norm =
              problem.residual_norm(R, problem.solution());
            if (problem.verbose())
              std::cout << "  local start: A = " << std::defaultfloat
                        << std::setprecision(4) << A_target
                        << ", wall speeds x 1, residual " << std::scientific
                        << std::setprecision(3) << start_norm
                        << (start_norm > 4. ? ": not used" : "")
                        << std::endl;
            if (start_norm <= 4.)
              {
                SolveReport direct =
                  newton::iterate(problem, solver.tolerance,
                                  std::min(solver.max_iterations, 100u), true);
                append_stage(total, direct);
                if (direct.converged)
                  {
                    total.converged = true;
                    total.continuation_stages.push_back(A_target);
                    return total;
                  }
                if (problem.verbose())
                  std::cout << "  Newton from the local start failed ("
                            << direct.failure_reason
                            << "); continuation from the initial guess"
                            << std::endl;
              }
            problem.set_amplitude(A_target);
          }
      }

    auto set_amplitude = [&](const double t_new) {
      problem.set_amplitude(A_start * std::pow(A_target / A_start, t_new));
    };
    auto scale_speeds = [&](const double t_new, const double t_old) {
      const double ratio =
        std::pow(speed_start, 1. - t_new) / std::pow(speed_start, 1. - t_old);
      problem.rescale_speeds(std::pow(speed_start, 1. - t_new), ratio);
    };

    // The initial guess is remade at the starting speeds, so that its
    // uniform fluidity matches them.
    problem.set_speed_factor(speed_start);
    problem.set_initial_guess();
    problem.set_amplitude(A_start);
    VectorType initial_guess;
    problem.save(initial_guess);
    const double     start_velocity_scale = problem.velocity_scale();

    unsigned int   smoother_starts = 0;
    // The first step tries the whole path at once (from the converged
    // start, with the predictors this is often enough).
    double         t = 0., dt = 1.;
    VectorType     last_converged;
    bool           first = true;
    while (true)
      {
        const double t_next = first ? 0. : std::min(1., t + dt);
        problem.save(last_converged);
        const double A_before     = problem.amplitude();
        const double speed_before = problem.speed_factor();
        const bool   final        = t_next >= 1.;
        const double tolerance = final ? solver.tolerance : stage_tolerance;
        // The step in A first, at the old speeds, with the fluidity
        // predicted for it (predict_fluidity: mu frozen, which is right at
        // the speeds mu was computed for); then the speeds, with the
        // scaling predictor. The prediction is kept if it lowers the
        // residual. A step mainly in A whose prediction does not is taken
        // as too long and shortened at once: running Newton from there
        // costs a stage's worth of iterations to fail (unless the step is
        // short already: residual within 100x the stage tolerance).
        // With psi / g fluidity rows (2D's default) the predictor is not
        // tried: its relative corrections of g solve the rows tested with
        // psi, which are linear in g at frozen stress, and the Riccati rows
        // are not; in 136 verbose 2D runs (803 predictions: the split-
        // bottom example and its variants, annulus-2d, the coarse cells)
        // every prediction raised the residual (split-bottom example: 1.36
        // -> 1.2e4) and was discarded, after 4-8 linear solves. Skipping
        // it leaves every iterate as it was (split-bottom example 46 -> 38
        // linear solves, thesis cell 21 -> 13, the same iterations and
        // torques).
        const bool predict = !first && !problem.logarithmic_fluidity_rows();
        set_amplitude(t_next);
        if (problem.verbose())
          std::cout << "  continuation: A = " << std::defaultfloat
                    << std::setprecision(4) << problem.amplitude()
                    << ", wall speeds x "
                    << std::pow(speed_start, 1. - t_next) << std::endl;
        double     unpredicted_norm = 0;
        const bool prediction_rejected =
          predict &&
          !fluidity_predictor::predict(problem, tolerance, unpredicted_norm);
        scale_speeds(t_next, t);
        const bool amplitude_step =
          std::abs(std::log(problem.amplitude() / A_before)) >
          std::abs(std::log(problem.speed_factor() / speed_before));
        const bool skip_stage = shorten_on_rejection && prediction_rejected &&
                                amplitude_step &&
                                unpredicted_norm > 100 * tolerance;
        // Maximum iterations bounds the Newton iterations of all stages.
        const unsigned int remaining =
          solver.max_iterations > total.iterations ?
            solver.max_iterations - total.iterations :
            0;
        if (remaining == 0)
          {
            total.failure_reason =
              not_converged("Newton", "iterations (all continuation stages)",
                            solver.tolerance,
                            solver.max_iterations,
                            total.residual_history.empty() ?
                              std::numeric_limits<double>::infinity() :
                              total.residual_history.back());
            problem.set_amplitude(A_target);
            problem.set_speed_factor(1.);
            return total;
          }
        SolveReport stage;
        if (skip_stage)
          stage.failure_reason = "the fluidity predictor raised the residual";
        else
          // A long final step gets a stage's budget only: failing fast and
          // shortening it is cheaper than a full budget spent far from the
          // solution.
          stage = newton::iterate(problem, tolerance,
                                    std::min(remaining,
                                             final && t_next - t <= 0.3 ?
                                               solver.max_iterations :
                                               30u),
                                    true);
        append_stage(total, stage);
        if (stage.converged)
          {
            total.continuation_stages.push_back(problem.amplitude());
            if (final)
              {
                total.converged = true;
                return total;
              }
            if (!first && stage.iterations < 8)
              dt *= 1.5;
            t     = t_next;
            first = false;
            continue;
          }
        if (first && smoother_starts < 3)
          {
            // Start from an even smoother problem.
            ++smoother_starts;
            A_start *= 4.;
            problem.set_amplitude(A_start);
            problem.restore(initial_guess);
            problem.set_velocity_scale(start_velocity_scale);
            continue;
          }
        // Back to the last converged point, with a shorter step.
        problem.restore(last_converged);
        set_amplitude(t);
        scale_speeds(t, t_next);
        // scale_speeds rescaled last_converged once more: undo by restoring.
        problem.restore(last_converged);
        dt *= 0.5;
        if (first || dt < 1e-3)
          {
            total.failure_reason =
              stage.failure_reason + " (continuation stalled at A = " +
              format_number(problem.amplitude()) + ", wall speeds x " +
              format_number(problem.speed_factor()) + ")";
            problem.set_amplitude(A_target);
            problem.set_speed_factor(1.);
            return total;
          }
      }
  }

  SolveReport solve_local(NonlinearProblem                &problem,
                          const NonlinearSolverParameters &solver,
                          const double                     target)
  {
    // Continuation on the yield-stress regularisation: each stage starts
    // from the previous, much smoother, solution.
    std::vector<double> stages;
    for (double I_reg = 1e-2; I_reg > target * 1.0001; I_reg *= 0.1)
      stages.push_back(I_reg);
    stages.push_back(target);

    SolveReport total;
    for (const double I_reg : stages)
      {
        problem.set_local_regularisation(I_reg);
        if (problem.verbose())
          std::cout << "  local model, regularisation I_reg = "
                    << std::defaultfloat << I_reg << std::endl;
        SolveReport stage =
          newton::iterate(problem, solver.tolerance, solver.max_iterations);
        append_stage(total, stage);
        total.continuation_stages.push_back(I_reg);
        if (!stage.converged)
          {
            total.failure_reason = stage.failure_reason +
                                   " at regularisation I_reg = " +
                                   std::to_string(I_reg);
            return total;
          }
      }
    total.converged = true;
    return total;
  }

} // namespace granulo::fem::continuation
