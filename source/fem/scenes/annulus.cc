// Annular cell between an inner and an outer cylinder. 1D: the radial gap
// R_in <= r <= R_out; 2D: the meridional (r, z) rectangle with bottom z = 0
// and top z = H. Boundary ids: 0 inner, 1 outer, 2 bottom, 3 top. In 2D
// the bottom is a rough wall (or traction free) and the top a free surface
// or a rough plate; each wall has its own angular velocity.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <granulo/fem/scene.h>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    class Annulus : public Scene<dim>
    {
    public:
      using Scene<dim>::Scene;
      using Scene<dim>::params;

      void make_grid(Triangulation<dim> &triangulation) const override
      {
        const auto &g = params.geometry;
        const auto &d = params.discretization;
        triangulation.clear();
        // Cells grow geometrically from the inner wall, where the shear
        // band sits and can be far thinner than a grain.
        const std::vector<double> steps =
          graded_steps(g.inner_radius, g.outer_radius, d.n_cells,
                       d.mesh_grading);
        if constexpr (dim == 1)
          GridGenerator::subdivided_hyper_rectangle(triangulation, {steps},
                                                    Point<dim>(g.inner_radius),
                                                    Point<dim>(g.outer_radius),
                                                    true);
        else
          GridGenerator::subdivided_hyper_rectangle(
            triangulation,
            {steps, graded_steps(0., g.height, d.n_cells_along_z,
                                 d.mesh_grading_z)},
            Point<dim>(g.inner_radius, 0.),
            Point<dim>(g.outer_radius, g.height), true);
      }

      std::vector<std::pair<std::string, unsigned int>> walls() const override
      {
        std::vector<std::pair<std::string, unsigned int>> w = {{"inner", 0},
                                                               {"outer", 1}};
        if (dim == 2 && params.boundary.rough_bottom)
          w.emplace_back("bottom", 2);
        if (dim == 2 && params.boundary.top_plate)
          w.emplace_back("top", 3);
        return w;
      }

      double prescribed_velocity(const unsigned int id) const override
      {
        const auto &bc = params.boundary;
        switch (id)
          {
            case 0:
              return bc.inner_wall_angular_velocity;
            case 1:
              return bc.outer_wall_angular_velocity;
            case 2:
              return bc.bottom_angular_velocity;
            default:
              return bc.top_plate_angular_velocity;
          }
      }

      double wall_speed(const unsigned int id, const Point<dim> &p) const override
      {
        if (id < 2)
          return prescribed_velocity(id);
        return this->plate_speed_next_to_cylinders(p[0], prescribed_velocity(id));
      }

      unsigned int reference_wall() const override { return 1; }

      typename Scene<dim>::Gap gap() const override { return this->radial_gap(); }
    };
  } // namespace

  template <int dim>
  std::unique_ptr<Scene<dim>> make_annulus(const ProblemParameters &p)
  {
    return std::make_unique<Annulus<dim>>(p);
  }

  template std::unique_ptr<Scene<1>> make_annulus(const ProblemParameters &);
  template std::unique_ptr<Scene<2>> make_annulus(const ProblemParameters &);
} // namespace granulo::fem
