// Plane shear: a layer 0 <= y <= H between a rough bottom wall (id 0) and a
// rough top plate (id 1), 1D cartesian.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <granulo/fem/scene.h>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    class PlaneShear : public Scene<dim>
    {
    public:
      using Scene<dim>::Scene;
      using Scene<dim>::params;

      void make_grid(Triangulation<dim> &triangulation) const override
      {
        const auto &g = params.geometry;
        const auto &d = params.discretization;
        triangulation.clear();
        // Cells grow from the bottom, where the pressure is highest.
        const std::vector<double> steps =
          graded_steps(0., g.height, d.n_cells, d.mesh_grading);
        if constexpr (dim == 1)
          GridGenerator::subdivided_hyper_rectangle(triangulation, {steps},
                                                    Point<dim>(0.),
                                                    Point<dim>(g.height),
                                                    true);
        else
          Assert(false, ExcNotImplemented());
      }

      std::vector<std::pair<std::string, unsigned int>> walls() const override
      {
        return {{"bottom", 0}, {"top", 1}};
      }

      double prescribed_velocity(const unsigned int id) const override
      {
        const auto &bc = params.boundary;
        return id == 0 ? bc.bottom_wall_velocity : bc.top_wall_velocity;
      }

      // The bottom, where the pressure is highest and the flow slowest.
      unsigned int reference_wall() const override { return 0; }

      typename Scene<dim>::Gap gap() const override
      {
        Point<dim> centre;
        centre[dim - 1] = 0.5 * params.geometry.height;
        return {dim - 1, 0., params.geometry.height, 0, 1, centre};
      }
    };
  } // namespace

  template <int dim>
  std::unique_ptr<Scene<dim>> make_plane_shear(const ProblemParameters &p)
  {
    return std::make_unique<PlaneShear<dim>>(p);
  }

  template std::unique_ptr<Scene<1>> make_plane_shear(const ProblemParameters &);
  template std::unique_ptr<Scene<2>> make_plane_shear(const ProblemParameters &);
} // namespace granulo::fem
