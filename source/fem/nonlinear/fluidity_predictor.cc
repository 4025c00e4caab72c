#include <granulo/fem/fluidity_predictor.h>
#include <granulo/fem/newton.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace granulo::fem::fluidity_predictor
{
  using VectorType = NonlinearProblem::VectorType;

  bool predict(NonlinearProblem &problem,
               const double      tolerance,
               double           &start_norm)
  {
    // When A or the wall speeds change, ln g in the creeping tail has to
    // move by decades, and Newton moves it by O(1) per iteration there: the
    // momentum equation is linearised in 1/g = exp(-h). But with mu frozen,
    // g - xi^2(mu) lap g = g_loc(mu) is linear in g, and a Newton
    // correction -delta of h = ln g is a relative correction of g:
    // h += ln(1 - delta) converges in a few steps however many decades the
    // creeping tail has to move (clipped at a factor 1e-4 per step where
    // the linearisation would make g negative).
    VectorType        &solution      = problem.solution();
    VectorType         start;
    problem.save(start);
    const unsigned int solves_before = problem.linear_solves();
    VectorType         residual(solution.size());
    problem.assemble_jacobian(solution, Frozen::none, residual);
    start_norm = problem.residual_norm(residual, solution);
    if (start_norm < tolerance)
      return true;
    double norm;
    // omega at the current g (linear: a step that cannot lower the residual
    // means it is already solved)
    newton::step(problem, Frozen::log_fluidity, 0., norm);
    // An accepted prediction takes 2-4 corrections; one that needs more is
    // nearly always discarded, so the work spent on it is capped (wide gap:
    // 265 -> 204 linear solves, same iterations).
    solve_fluidity_at_frozen_stress(problem, VectorType(solution), 6);
    // omega again, at the predicted g: the stress ratio follows.
    if (problem.all_finite(solution))
      {
        newton::step(problem, Frozen::log_fluidity, 0., norm);
        if (problem.all_finite(solution))
          {
            problem.assemble_jacobian(solution, Frozen::none, residual);
            const double predicted_norm =
              problem.residual_norm(residual, solution);
            const bool better = predicted_norm < start_norm;
            if (problem.verbose())
              std::cout << "  fluidity predictor: residual " << std::scientific
                        << std::setprecision(3) << start_norm << " -> "
                        << predicted_norm << (better ? "" : ", discarded")
                        << " (" << problem.linear_solves() - solves_before
                        << " linear solves)" << std::endl;
            if (better)
              return true;
          }
      }
    problem.restore(start);
    return false;
  }

  unsigned int solve_fluidity_at_frozen_stress(NonlinearProblem  &problem,
                                               const VectorType  &frozen,
                                               const unsigned int max_corrections)
  {
    VectorType  &solution = problem.solution();
    VectorType   residual(solution.size()), delta(solution.size());
    unsigned int k = 0;
    while (k < max_corrections)
      {
        problem.assemble_jacobian(solution, Frozen::omega, residual, &frozen,
                                  false);
        if (!problem.solve_linearised(Frozen::omega, residual, delta))
          break;
        ++k;
        double change = 0;
        for (unsigned int i = 0; i < solution.size(); ++i)
          if (problem.is_log_fluidity(i) && delta[i] != 0)
            {
              const double dh = std::log(std::max(1. - delta[i], 1e-4));
              solution[i] += dh;
              change = std::max(change, std::abs(dh));
            }
        if (problem.max_over_processes(change) < 1e-2)
          break;
      }
    return k;
  }

  bool solve_velocity_at_fixed_fluidity(NonlinearProblem &problem)
  {
    VectorType &solution = problem.solution();
    VectorType  residual(solution.size()), delta(solution.size());
    problem.assemble_jacobian(solution, Frozen::log_fluidity, residual, nullptr,
                              false);
    if (!problem.solve_linearised(Frozen::log_fluidity, residual, delta))
      return false;
    solution -= delta;
    return problem.all_finite(solution);
  }
} // namespace granulo::fem::fluidity_predictor
