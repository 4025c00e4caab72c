#ifndef GRANULO_FEM_SCENE_H
#define GRANULO_FEM_SCENE_H

#include <deal.II/base/point.h>

#include <granulo/fem/problem_parameters.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class Triangulation;
}

namespace granulo::fem
{
  /// A scene: the geometry and its mesh, the names of its boundaries, which
  /// of them are walls (velocity prescribed) and how fast each moves.
  /// Boundaries that are not walls are traction free with zero fluidity
  /// flux. Adding a scene is one file in source/fem/scenes/ and one line in
  /// make_scene (source/fem/scenes/registry.cc).
  template <int dim>
  class Scene
  {
  public:
    explicit Scene(const ProblemParameters &parameters)
      : params(parameters)
    {}
    virtual ~Scene() = default;

    /// The mesh, with boundary ids as walls() names them.
    virtual void make_grid(dealii::Triangulation<dim, dim> &triangulation) const = 0;

    /// Wall names with their boundary ids (velocity prescribed).
    virtual std::vector<std::pair<std::string, unsigned int>> walls() const = 0;

    /// Prescribed speed of wall @p boundary_id (angular velocity [rad/s]
    /// axisymmetric, v_x [m/s] cartesian).
    virtual double prescribed_velocity(unsigned int boundary_id) const = 0;

    /// The wall far from the shear band whose speed is subtracted from the
    /// unknown, so that creeping tails tend to 0 and keep relative accuracy.
    virtual unsigned int reference_wall() const = 0;

    /// The straight initial profile runs along coordinate @p axis from
    /// @p start (wall @p start_wall) to @p end (wall @p end_wall); @p centre
    /// is where its mean shear rate and pressure are taken.
    struct Gap
    {
      unsigned int      axis;
      double            start, end;
      unsigned int      start_wall, end_wall;
      dealii::Point<dim> centre;
    };
    virtual Gap gap() const = 0;

    /// 2D: boundary id along which profile.csv is sampled (the top).
    virtual unsigned int profile_boundary() const { return 3; }

  protected:
    const ProblemParameters &params;
  };

  /// The scene Geometry/Type names.
  template <int dim>
  std::unique_ptr<Scene<dim>> make_scene(const ProblemParameters &parameters);

  /// Cell sizes of @p n cells over [a, b] growing geometrically by a
  /// constant factor, largest / smallest = @p grading (1: uniform).
  std::vector<double> graded_steps(double a, double b, unsigned int n,
                                   double grading);
} // namespace granulo::fem

#endif
