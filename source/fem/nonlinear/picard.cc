#include <granulo/fem/newton.h>
#include <granulo/fem/picard.h>

#include <iomanip>
#include <iostream>

namespace granulo::fem::picard
{
  SolveReport solve(NonlinearProblem &problem, const NonlinearSolverParameters &sp)
  {
    SolveReport                   report;
    NonlinearProblem::VectorType &solution = problem.solution();
    NonlinearProblem::VectorType  residual(solution.size());
    problem.assemble_jacobian(solution, Frozen::none, residual);
    double norm = problem.residual_norm(residual, solution);
    report.residual_history.push_back(norm);
    for (unsigned int it = 1; it <= sp.max_iterations && !(norm < sp.tolerance);
         ++it)
      {
        double inner;
        newton::step(problem, Frozen::log_fluidity, 0., inner); // omega at fixed g
        newton::step(problem, Frozen::omega, 0., inner);        // g at fixed omega
        problem.assemble_residual(solution, Frozen::none, residual);
        norm = problem.residual_norm(residual, solution);
        report.residual_history.push_back(norm);
        report.iterations = it;
        if (problem.verbose() && (it < 10 || it % 50 == 0))
          std::cout << "  Picard sweep " << std::setw(4) << it << ": residual "
                    << std::scientific << std::setprecision(3) << norm
                    << std::endl;
      }
    report.converged = norm < sp.tolerance;
    if (!report.converged)
      report.failure_reason = not_converged("Picard", "sweeps", sp.tolerance,
                                            sp.max_iterations, norm);
    return report;
  }
} // namespace granulo::fem::picard
