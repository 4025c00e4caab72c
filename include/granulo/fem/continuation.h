#ifndef GRANULO_FEM_CONTINUATION_H
#define GRANULO_FEM_CONTINUATION_H

#include <granulo/fem/nonlinear_problem.h>
#include <granulo/fem/problem_parameters.h>
#include <granulo/fem/solve_report.h>

namespace granulo::fem
{
  /// Continuation from an easy problem to the requested one, with Newton
  /// at every stage.
  namespace continuation
  {
    /// Non-local model: continuation in the non-local amplitude (from
    /// 0.08 gap/d down to @p A_target) and in the wall speeds (from a mean
    /// inertial number in [1e-3, 3e-3]), with the fluidity predictor at
    /// every stage; a step mainly in A whose prediction raises the residual is
    /// shortened at once if @p shorten_on_rejection; see the .cc. @p solver: tolerance and iteration budget
    /// of all stages together; the stages before the last converge to
    /// @p stage_tolerance only.
    SolveReport solve_nonlocal(NonlinearProblem                &problem,
                               const NonlinearSolverParameters &solver,
                               double                           A_target,
                               double                           grain_diameter,
                               bool   shorten_on_rejection = true,
                               double stage_tolerance      = 1e-6);

    /// Local model: continuation in the yield-stress regularisation I_reg
    /// from 1e-2 down to @p target by factors of 10.
    SolveReport solve_local(NonlinearProblem                &problem,
                            const NonlinearSolverParameters &solver,
                            double                           target);
  } // namespace continuation
} // namespace granulo::fem

#endif
