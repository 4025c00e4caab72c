// Split-bottom cell (Fenistein - van Hecke), 2D meridional plane
// R_in <= r <= R_out, 0 <= z <= H: the bottom is split at R_s into an inner
// disc (boundary id 2) and an outer ring (id 4), each with its own angular
// velocity, between the inner (0) and outer (1) cylinders; the top (3) is a
// free surface or a rough plate. The speed jump at the split is a smooth
// ramp of Junction ramp width centred on R_s (the discontinuity would make
// the stress singular there); a vertex line of the mesh runs through R_s,
// and Mesh grading grades the cells away from it on both sides.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <granulo/fem/scene.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    class SplitBottom : public Scene<dim>
    {
    public:
      using Scene<dim>::Scene;
      using Scene<dim>::params;

      void make_grid(Triangulation<dim> &triangulation) const override
      {
        if constexpr (dim == 1)
          throw std::logic_error("split bottom needs Dimension = 2");
        else
          {
            const auto &g = params.geometry;
            const auto &d = params.discretization;
            triangulation.clear();
            // A vertex line runs through R_s; the cells on either side
            // grow geometrically away from it by the ratio Mesh grading
            // (largest / smallest on each side; 1: equal widths), finest
            // at the junction of disc and ring, where the shear band is
            // born and the speed ramps over Junction ramp width.
            const unsigned int n_inner = std::max<unsigned int>(
              1, std::lround(d.n_cells * (g.split_radius - g.inner_radius) /
                             (g.outer_radius - g.inner_radius)));
            const unsigned int n_outer =
              std::max<unsigned int>(1, d.n_cells > n_inner ? d.n_cells - n_inner : 1);
            std::vector<double> steps = graded_steps(
              g.inner_radius, g.split_radius, n_inner, d.mesh_grading);
            std::reverse(steps.begin(), steps.end());
            for (const double h : graded_steps(g.split_radius, g.outer_radius,
                                               n_outer, d.mesh_grading))
              steps.push_back(h);
            GridGenerator::subdivided_hyper_rectangle(
              triangulation,
              {steps, graded_steps(0., g.height, d.n_cells_along_z,
                                   d.mesh_grading_z)},
              Point<dim>(g.inner_radius, 0.),
              Point<dim>(g.outer_radius, g.height), true);
            for (const auto &cell : triangulation.active_cell_iterators())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    cell->face(f)->boundary_id() == 2 &&
                    cell->face(f)->center()[0] > g.split_radius)
                  cell->face(f)->set_boundary_id(4);
          }
      }

      std::vector<std::pair<std::string, unsigned int>> walls() const override
      {
        std::vector<std::pair<std::string, unsigned int>> w = {
          {"inner", 0}, {"outer", 1}, {"bottom disc", 2}, {"bottom ring", 4}};
        if (params.boundary.top_plate)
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
            case 4:
              return bc.outer_ring_angular_velocity;
            default:
              return bc.top_plate_angular_velocity;
          }
      }

      double wall_speed(const unsigned int id, const Point<dim> &p) const override
      {
        const double r = p[0];
        if (id == 2 || id == 4)
          {
            // one continuous profile along the whole bottom
            const double disc = prescribed_velocity(2);
            const double ring = prescribed_velocity(4);
            const double w    = this->ramp_width();
            const double Rs   = params.geometry.split_radius;
            const double bottom =
              w > 0 ? disc + (ring - disc) *
                               this->smooth_step((r - Rs) / w + 0.5) :
                      (r < Rs ? disc : ring);
            return this->plate_speed_next_to_cylinders(r, bottom);
          }
        if (id == 3)
          return this->plate_speed_next_to_cylinders(r, prescribed_velocity(3));
        return prescribed_velocity(id);
      }

      // The inner cylinder: at rest in the Fenistein - van Hecke cell.
      unsigned int reference_wall() const override { return 0; }

      typename Scene<dim>::Gap gap() const override { return this->radial_gap(); }
    };
  } // namespace

  template <int dim>
  std::unique_ptr<Scene<dim>> make_split_bottom(const ProblemParameters &p)
  {
    return std::make_unique<SplitBottom<dim>>(p);
  }

  template std::unique_ptr<Scene<1>> make_split_bottom(const ProblemParameters &);
  template std::unique_ptr<Scene<2>> make_split_bottom(const ProblemParameters &);
} // namespace granulo::fem
