#ifndef GRANULO_FEM_DISTRIBUTED_POSTPROCESSING_H
#define GRANULO_FEM_DISTRIBUTED_POSTPROCESSING_H

#include <deal.II/base/point.h>

#include <granulo/fem/physics.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granulo::fem
{
  template <int dim>
  class DistributedProblem;
}

/// The post-processing of postprocessing.h on a distributed mesh. Every
/// function is collective (all processes call it, in the same order) and
/// returns the same result on every process.
namespace granulo::fem::distributed_postprocessing
{
  /// Torque on each wall (2 pi x the sum of its reactions), keyed by name.
  template <int dim>
  std::map<std::string, double>
  wall_loads(const DistributedProblem<dim> &problem);

  /// Derived fields at a point, from the process that owns it.
  template <int dim>
  PointValues point_values(const DistributedProblem<dim> &problem,
                           const dealii::Point<dim>      &p);
  /// The same at many points at once (one ghost exchange, one search
  /// structure, one reduction): empty where a point lies outside the mesh.
  template <int dim>
  std::vector<std::optional<PointValues>>
  point_values(const DistributedProblem<dim>        &problem,
               const std::vector<dealii::Point<dim>> &points);

  /// Along the scene's profile boundary (the top), gathered from all
  /// processes and ordered by r.
  template <int dim>
  std::vector<PointValues> profile(const DistributedProblem<dim> &problem);

  /// solution.vtu (one file, MPI-IO) and, from process 0, solution.pvd in
  /// @p directory (which every process names).
  template <int dim>
  void write_vtu(const DistributedProblem<dim> &problem,
                 const std::string             &directory);
} // namespace granulo::fem::distributed_postprocessing

#endif
