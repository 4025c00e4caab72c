#ifndef GRANULO_FEM_STRESS_LEVEL_SHOOTING_H
#define GRANULO_FEM_STRESS_LEVEL_SHOOTING_H

#include <granulo/fem/discrete_problem.h>

namespace granulo::fem
{
  /// 1D non-local start: the stress is statically determinate, mu = mu_w x
  /// a known shape, and the wall stress ratio mu_w is found by a secant
  /// iteration on the wall speed that the fluidity solved for it implies;
  /// omega is then integrated from the wall at rest. Sets the problem's
  /// solution. False if it does not apply (2D, prescribed wall fluidity) or
  /// does not converge; @p evaluations: wall-speed evaluations spent.
  template <int dim>
  bool shoot_stress_level(DiscreteProblem<dim> &problem, unsigned int &evaluations);
} // namespace granulo::fem

#endif
