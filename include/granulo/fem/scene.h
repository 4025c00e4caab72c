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

    /// Speed of wall @p boundary_id at @p p: the prescribed one, except
    /// along the junction ramps (see Boundary conditions/Junction ramp
    /// width).
    virtual double wall_speed(const unsigned int        boundary_id,
                              const dealii::Point<dim> &p) const
    {
      (void)p;
      return prescribed_velocity(boundary_id);
    }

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
    /// Ramp width [m].
    double ramp_width() const
    {
      return params.boundary.junction_ramp_width *
             params.material.grain_diameter;
    }
    /// 3x^2 - 2x^3 on [0, 1], 0 below, 1 above.
    static double smooth_step(const double x)
    {
      if (x <= 0)
        return 0.;
      if (x >= 1)
        return 1.;
      return x * x * (3. - 2. * x);
    }
    /// Speed @p plate of a bottom or top plate at radius @p r, blended
    /// into the inner and outer cylinders' speeds over the ramp width next
    /// to each cylinder.
    double plate_speed_next_to_cylinders(const double r, double plate) const
    {
      const double w  = ramp_width();
      const auto  &g  = params.geometry;
      const auto  &bc = params.boundary;
      if (w > 0)
        {
          plate = bc.inner_wall_angular_velocity +
                  (plate - bc.inner_wall_angular_velocity) *
                    smooth_step((r - g.inner_radius) / w);
          plate = bc.outer_wall_angular_velocity +
                  (plate - bc.outer_wall_angular_velocity) *
                    smooth_step((g.outer_radius - r) / w);
        }
      return plate;
    }

    /// The gap of an annular cell: along r from the inner (wall 0) to the
    /// outer cylinder (wall 1), centred at mid-gap and, in 2D, mid-height.
    Gap radial_gap() const
    {
      const auto        &g = params.geometry;
      dealii::Point<dim> centre;
      centre[0] = 0.5 * (g.inner_radius + g.outer_radius);
      if (dim == 2)
        centre[1] = 0.5 * g.height;
      return {0, g.inner_radius, g.outer_radius, 0, 1, centre};
    }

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
