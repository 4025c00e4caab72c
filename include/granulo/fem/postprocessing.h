#ifndef GRANULO_FEM_POSTPROCESSING_H
#define GRANULO_FEM_POSTPROCESSING_H

#include <granulo/fem/discrete_problem.h>

#include <map>
#include <string>
#include <vector>

namespace granulo::fem::postprocessing
{
  /// Torque exerted by each wall on the material (axisymmetric: 2 pi x the
  /// sum of the wall reactions of the discrete residual, N m per m of
  /// height in 1D, N m in 2D), or the wall shear stress (cartesian 1D, Pa);
  /// keyed by wall name.
  template <int dim>
  std::map<std::string, double> wall_loads(const DiscreteProblem<dim> &problem);

  /// Derived fields at a point.
  template <int dim>
  PointValues point_values(const DiscreteProblem<dim> &problem,
                           const dealii::Point<dim>   &p);

  /// 1D: values at degree+1 equally spaced points in every cell, ordered
  /// along the coordinate. 2D: along the scene's profile boundary (top).
  template <int dim>
  std::vector<PointValues> profile(const DiscreteProblem<dim> &problem);

  /// solution.vtu and solution.pvd in @p directory.
  template <int dim>
  void write_vtu(const DiscreteProblem<dim> &problem, const std::string &directory);
} // namespace granulo::fem::postprocessing

#endif
