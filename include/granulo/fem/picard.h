#ifndef GRANULO_FEM_PICARD_H
#define GRANULO_FEM_PICARD_H

#include <granulo/fem/nonlinear_problem.h>
#include <granulo/fem/problem_parameters.h>
#include <granulo/fem/solve_report.h>

namespace granulo::fem::picard
{
  /// The baseline: alternate an omega solve at fixed g and a Newton step
  /// (with line search) on the g equation at fixed omega, until the full
  /// residual norm is below the tolerance.
  SolveReport solve(NonlinearProblem &problem, const NonlinearSolverParameters &solver);
} // namespace granulo::fem::picard

#endif
