// The registration of the scenes: Geometry/Type -> scene. A new scene is a
// new file in this folder and one line here.

#include <granulo/fem/scene.h>

#include <cmath>
#include <stdexcept>

namespace granulo::fem
{
  template <int dim>
  std::unique_ptr<Scene<dim>> make_annulus(const ProblemParameters &);
  template <int dim>
  std::unique_ptr<Scene<dim>> make_plane_shear(const ProblemParameters &);
  template <int dim>
  std::unique_ptr<Scene<dim>> make_split_bottom(const ProblemParameters &);
  template <int dim>
  std::unique_ptr<Scene<dim>> make_mesh_file(const ProblemParameters &);

  template <int dim>
  std::unique_ptr<Scene<dim>> make_scene(const ProblemParameters &p)
  {
    using Type = GeometryParameters::Type;
    switch (p.geometry.type)
      {
        case Type::annulus:
          return make_annulus<dim>(p);
        case Type::plane_shear:
          return make_plane_shear<dim>(p);
        case Type::split_bottom:
          return make_split_bottom<dim>(p);
        case Type::mesh_file:
          return make_mesh_file<dim>(p);
        default:
          throw std::logic_error("Geometry/Type: scene not available");
      }
  }

  std::vector<double> graded_steps(const double       a,
                                   const double       b,
                                   const unsigned int n,
                                   const double       grading)
  {
    std::vector<double> steps(n, (b - a) / n);
    if (n > 1 && grading != 1.)
      {
        const double q   = std::pow(grading, 1. / (n - 1));
        double       sum = 0;
        for (unsigned int i = 0; i < n; ++i)
          sum += (steps[i] = std::pow(q, i));
        for (auto &h : steps)
          h *= (b - a) / sum;
      }
    return steps;
  }

  template std::unique_ptr<Scene<1>> make_scene(const ProblemParameters &);
  template std::unique_ptr<Scene<2>> make_scene(const ProblemParameters &);
} // namespace granulo::fem
