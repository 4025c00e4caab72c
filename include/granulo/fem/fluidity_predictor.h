#ifndef GRANULO_FEM_FLUIDITY_PREDICTOR_H
#define GRANULO_FEM_FLUIDITY_PREDICTOR_H

#include <granulo/fem/nonlinear_problem.h>

namespace granulo::fem
{
  /// Sub-solves with part of the state frozen, used by the continuation's
  /// predictor and by the 1D stress-level shooting.
  namespace fluidity_predictor
  {
    /// Continuation predictor: omega at the current g, then g from the
    /// fluidity equation with mu frozen (linear in g), then omega again.
    /// Kept only if it lowers the residual norm; returns false, leaving
    /// the solution unchanged, if not (true at once if the residual is
    /// already below @p tolerance). @p start_norm: the residual norm
    /// before the prediction.
    bool predict(NonlinearProblem &problem, double tolerance, double &start_norm);

    /// g from the fluidity equation with mu frozen at its value in
    /// @p frozen (omega and h of another state): relative corrections of g
    /// (at most a factor 1e-4 down per correction), at most
    /// @p max_corrections, until ln g changes by less than 1e-2. Returns
    /// the number of corrections.
    unsigned int solve_fluidity_at_frozen_stress(
      NonlinearProblem                   &problem,
      const NonlinearProblem::VectorType &frozen,
      unsigned int                        max_corrections);

    /// omega from the momentum equation at the current g (linear: one
    /// exact solve, no line search).
    bool solve_velocity_at_fixed_fluidity(NonlinearProblem &problem);
  } // namespace fluidity_predictor
} // namespace granulo::fem

#endif
