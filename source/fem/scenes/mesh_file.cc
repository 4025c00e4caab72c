// Geometry/Type = mesh file: the meridional (r, z) plane of any
// axisymmetric cell, meshed with Gmsh (.msh, format 2 or 4, ASCII, as
// Debian's gmsh writes; quadrilaterals). Every boundary curve carries a
// physical tag; each tag is a rough wall with its own angular velocity or
// a traction-free boundary (Boundary conditions/Mesh file). The mesh is
// read and checked while the parameters are parsed, so that every
// inconsistency ends before any work is done or any output written.
//
// deal.II's own reader (GridIn::read_msh on a stream) gives each boundary
// face the number of its physical curve as boundary id (0 when it has
// none: Gmsh tags are positive); the names come from the file's
// $PhysicalNames section, which that reader skips.

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/mesh_file.h>
#include <granulo/fem/problem_parameters.h>
#include <granulo/fem/scene.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace granulo::fem
{
  using namespace dealii;
  using core::InputError;
  using core::require;

  void MeshFileParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    prm.enter_subsection("Mesh file");
    prm.declare_entry(
      "Walls", "",
      Patterns::Map(Patterns::Anything(), Patterns::Double(), 0, Patterns::Map::max_int_value,
                    ",", ":"),
      "Geometry/Type = mesh file: the rough (no-slip) walls, as 'tag: angular "
      "velocity [rad/s]' pairs separated by commas, e.g. 'inner: 1, outer: 0, "
      "bottom: 0'. A tag is the name of a physical curve of the mesh (or its "
      "number if it has no name). Where two walls of different speeds meet, "
      "Boundary conditions/Junction ramp width applies: at a corner the ramp "
      "lies on the wall listed later (a plate next to a cylinder), where they "
      "continue each other in a straight line (a split bottom) it is centred "
      "on the junction; with no ramp, the vertex takes the speed of the wall "
      "listed later.");
    prm.declare_entry(
      "Traction-free boundaries", "", Patterns::List(Patterns::Anything()),
      "Geometry/Type = mesh file: tags of the traction-free boundaries with "
      "zero fluidity flux (free surface, symmetry axis r = 0), separated by "
      "commas. Every tag on the boundary must be named here or in Walls, "
      "exactly once.");
    prm.declare_entry("Profile boundary", "", Patterns::Anything(),
                      "Geometry/Type = mesh file: the tag along which "
                      "profile.csv is sampled. Empty: the tag of the highest "
                      "boundary face (the top).");
    prm.declare_entry("Reference wall", "", Patterns::Anything(),
                      "Geometry/Type = mesh file: the wall whose speed is "
                      "subtracted from the unknown, so that creeping tails "
                      "keep their relative accuracy: a wall far from the "
                      "shear band. Empty: the first wall of Walls at rest, "
                      "else the first wall.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto a = s.find_first_not_of(" \t");
      if (a == std::string::npos)
        return "";
      const auto b = s.find_last_not_of(" \t");
      return s.substr(a, b - a + 1);
    }

    std::string fmt(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }
  } // namespace

  void MeshFileParameters::parse_parameters(ParameterHandler &prm, const std::string &filename)
  {
    prm.enter_subsection("Boundary conditions");
    prm.enter_subsection("Mesh file");
    const std::string wall_list = prm.get("Walls");
    traction_free.clear();
    for (const auto &t : Utilities::split_string_list(prm.get("Traction-free boundaries"), ','))
      traction_free.push_back(trim(t));
    profile_boundary = trim(prm.get("Profile boundary"));
    reference_wall   = trim(prm.get("Reference wall"));
    prm.leave_subsection();
    prm.leave_subsection();

    // Patterns::Map has checked the form; the order matters (junctions).
    walls.clear();
    for (const auto &pair : Utilities::split_string_list(wall_list, ','))
      {
        const auto colon = pair.rfind(':');
        const std::string tag = trim(pair.substr(0, colon));
        require(!tag.empty(), filename, "Boundary conditions/Mesh file/Walls",
                "'" + pair + "': expected 'tag: angular velocity'");
        walls.emplace_back(tag, Utilities::string_to_double(trim(pair.substr(colon + 1))));
      }
  }

  void read_mesh_file(const ProblemParameters &p,
                      const std::string       &prm_file,
                      Triangulation<2, 2>     &triangulation)
  {
    const std::string &file  = p.geometry.mesh_file;
    const std::string  entry = "Geometry/Mesh file";
    std::ifstream      in(file);
    require(static_cast<bool>(in), prm_file, entry, "cannot read '" + file + "'");
    triangulation.clear();
    try
      {
        GridIn<2> grid_in;
        grid_in.attach_triangulation(triangulation);
        grid_in.read_msh(in);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream s;
        e.print_info(s);
        triangulation.clear();
        throw InputError(prm_file + ": " + entry + ": '" + file +
                         "' is not a Gmsh mesh deal.II can read: " + core::one_line(s.str()));
      }
    catch (const std::exception &e)
      {
        triangulation.clear();
        throw InputError(prm_file + ": " + entry + ": '" + file +
                         "' is not a Gmsh mesh deal.II can read: " + e.what());
      }
    require(triangulation.n_active_cells() > 0, prm_file, entry,
            "'" + file + "' holds no 2D cell (is the surface a Physical Surface?)");
    require(triangulation.all_reference_cells_are_hyper_cube(), prm_file, entry,
            "'" + file + "' holds cells other than quadrilaterals; granulo's elements "
            "need quadrilaterals (Recombine Surface, or Mesh.RecombineAll = 1)");
  }

  namespace
  {
    /// The names of the physical curves (dimension 1) of a .msh file:
    /// tag -> name. deal.II's reader skips $PhysicalNames.
    std::map<unsigned int, std::string> physical_curve_names(const std::string &file,
                                                             const std::string &prm_file)
    {
      std::map<unsigned int, std::string> names;
      std::ifstream                       in(file);
      std::string                         line;
      while (std::getline(in, line))
        if (trim(line) == "$PhysicalNames")
          {
            long n = -1;
            if (std::getline(in, line))
              {
                std::istringstream s(line);
                s >> n;
              }
            require(n >= 0, prm_file, "Geometry/Mesh file",
                    "'" + file + "': malformed $PhysicalNames section");
            for (long i = 0; i < n && std::getline(in, line); ++i)
              {
                std::istringstream s(line);
                int                dimension = -1;
                long               tag       = -1;
                s >> dimension >> tag;
                const auto open  = line.find('"');
                const auto close = line.rfind('"');
                require(s && tag > 0 && open != std::string::npos && close > open,
                        prm_file, "Geometry/Mesh file",
                        "'" + file + "': malformed line in $PhysicalNames: " + line);
                if (dimension == 1)
                  names[static_cast<unsigned int>(tag)] = line.substr(open + 1, close - open - 1);
              }
            break;
          }
      return names;
    }
  } // namespace

  void complete_from_mesh_file(ProblemParameters &p, const std::string &prm_file)
  {
    const std::string &file  = p.geometry.mesh_file;
    const std::string  entry = "Boundary conditions/Mesh file";
    Triangulation<2>   triangulation;
    read_mesh_file(p, prm_file, triangulation);

    // Extent, and every tag on the boundary with its highest face.
    double r_min = std::numeric_limits<double>::max(), r_max = -r_min;
    double z_min = r_min, z_max = -r_min;
    for (const auto &v : triangulation.get_vertices())
      {
        r_min = std::min(r_min, v[0]);
        r_max = std::max(r_max, v[0]);
        z_min = std::min(z_min, v[1]);
        z_max = std::max(z_max, v[1]);
      }
    const double extent = std::max(r_max - r_min, z_max - z_min);
    std::map<unsigned int, double> highest_face; // boundary id -> z of its highest face centre
    std::set<unsigned int>         ids;
    for (const auto &face : triangulation.active_face_iterators())
      if (face->at_boundary())
        {
          const unsigned int id = face->boundary_id();
          if (id == 0)
            throw InputError(prm_file + ": Geometry/Mesh file: '" + file +
                             "': the boundary face at (r, z) = (" + fmt(face->center()[0]) +
                             ", " + fmt(face->center()[1]) +
                             ") m has no physical tag (give every boundary curve a Physical Curve)");
          ids.insert(id);
          const double z = face->center()[1];
          if (!highest_face.count(id) || z > highest_face[id])
            highest_face[id] = z;
        }
    require(r_min >= -1e-12 * extent, prm_file, "Geometry/Mesh file",
            "'" + file + "' reaches r = " + fmt(r_min) +
              " m < 0: the meridional plane of an axisymmetric cell lies at r >= 0");
    require(std::abs(z_min) <= 1e-12 * extent, prm_file, "Geometry/Mesh file",
            "'" + file + "': its lowest point is at z = " + fmt(z_min) +
              " m; granulo puts the bottom of the cell at z = 0 (translate the mesh)");

    // Tag names: the physical name, else the number.
    const auto                          names = physical_curve_names(file, prm_file);
    std::map<std::string, unsigned int> id_of;
    std::string                         known;
    for (const unsigned int id : ids)
      {
        const auto        it   = names.find(id);
        const std::string name = it != names.end() ? it->second : std::to_string(id);
        id_of[name]            = id;
        known += (known.empty() ? "" : ", ") + name;
      }
    auto &m          = p.mesh_boundaries;
    auto  lookup     = [&](const std::string &tag, const std::string &sub_entry) {
      const auto it = id_of.find(tag);
      if (it == id_of.end())
        throw InputError(prm_file + ": " + entry + "/" + sub_entry + ": '" + tag +
                         "' is not a physical tag on the boundary of '" + file + "' (tags: " +
                         known + ")");
      return it->second;
    };
    std::map<unsigned int, std::string> condition_of;
    auto assign = [&](const unsigned int id, const std::string &tag, const std::string &sub_entry) {
      const auto it = condition_of.find(id);
      if (it != condition_of.end())
        throw InputError(prm_file + ": " + entry + "/" + sub_entry + ": tag '" + tag +
                         "' already has a condition (in " + it->second + ")");
      condition_of[id] = sub_entry;
    };
    m.wall_ids.clear();
    for (const auto &[tag, speed] : m.walls)
      {
        const unsigned int id = lookup(tag, "Walls");
        assign(id, tag, "Walls");
        m.wall_ids.push_back(id);
      }
    for (const auto &tag : m.traction_free)
      if (!tag.empty())
        assign(lookup(tag, "Traction-free boundaries"), tag, "Traction-free boundaries");
    for (const auto &[name, id] : id_of)
      require(condition_of.count(id), prm_file, entry,
              "tag '" + name + "' of '" + file +
                "' has no condition: name it in Walls or Traction-free boundaries");
    require(!m.walls.empty(), prm_file, entry + "/Walls",
            "no wall: at least one boundary must be a rough wall");

    if (m.profile_boundary.empty())
      m.profile_id = std::max_element(highest_face.begin(), highest_face.end(),
                                      [](const auto &a, const auto &b) { return a.second < b.second; })
                       ->first;
    else
      m.profile_id = lookup(m.profile_boundary, "Profile boundary");

    if (m.reference_wall.empty())
      {
        m.reference_id = m.wall_ids.front();
        for (std::size_t i = 0; i < m.walls.size(); ++i)
          if (m.walls[i].second == 0)
            {
              m.reference_id = m.wall_ids[i];
              break;
            }
      }
    else
      {
        m.reference_id = lookup(m.reference_wall, "Reference wall");
        require(condition_of.at(m.reference_id) == "Walls", prm_file, entry + "/Reference wall",
                "'" + m.reference_wall + "' is not one of the Walls");
      }

    // The cell's extent, for the pressure (H = top of the mesh), the
    // initial guess and the outputs.
    auto &g        = p.geometry;
    g.inner_radius = r_min;
    g.outer_radius = r_max;
    g.height       = z_max;
    p.boundary.top_plate =
      std::find(m.wall_ids.begin(), m.wall_ids.end(), m.profile_id) != m.wall_ids.end();
    const double d = p.material.grain_diameter;
    require(d < std::min(r_max - r_min, z_max), prm_file, "Material/Grain diameter",
            "d = " + fmt(d) + " m does not fit in the mesh of '" + file + "' (" +
              fmt(r_max - r_min) + " m wide, " + fmt(z_max) + " m high)");
  }

  namespace
  {
    /// The scene of a mesh file: the mesh as read, walls as the parameters
    /// name them.
    template <int dim>
    class MeshFileScene : public Scene<dim>
    {
    public:
      using Scene<dim>::Scene;
      using Scene<dim>::params;

      void make_grid(Triangulation<dim> &triangulation) const override
      {
        if constexpr (dim == 1)
          throw std::logic_error("mesh file needs Dimension = 2");
        else
          {
            read_mesh_file(params, params.geometry.mesh_file, triangulation);
            find_junctions(triangulation);
          }
      }

      std::vector<std::pair<std::string, unsigned int>> walls() const override
      {
        const auto                                       &m = params.mesh_boundaries;
        std::vector<std::pair<std::string, unsigned int>> w;
        for (std::size_t i = 0; i < m.walls.size(); ++i)
          w.emplace_back(m.walls[i].first, m.wall_ids[i]);
        return w;
      }

      double prescribed_velocity(const unsigned int id) const override
      {
        return params.mesh_boundaries.walls[index_of(id)].second;
      }

      double wall_speed(const unsigned int id, const Point<dim> &p) const override
      {
        double       v = prescribed_velocity(id);
        const double w = this->ramp_width();
        if (w <= 0)
          return v;
        // Splits first, then corners (by the listing order of the other
        // wall), as the built-in scenes compose their ramps.
        for (const bool straight : {true, false})
          for (const auto &j : junctions)
            if (j.straight == straight && (j.first == id || j.second == id))
              {
                const unsigned int other = j.first == id ? j.second : j.first;
                const double       s     = p.distance(j.point) / w;
                const double       v_other = prescribed_velocity(other);
                if (straight)
                  v = v_other + (v - v_other) * this->smooth_step(s + 0.5);
                else if (index_of(id) > index_of(other))
                  v = v_other + (v - v_other) * this->smooth_step(s);
              }
        return v;
      }

      unsigned int reference_wall() const override
      {
        return params.mesh_boundaries.reference_id;
      }

      typename Scene<dim>::Gap gap() const override
      {
        // Along r, from the wall nearest the axis to the one farthest from
        // it (their mean radius), centred in the bounding box.
        const auto        &g = params.geometry;
        Point<dim>         centre;
        centre[0] = 0.5 * (g.inner_radius + g.outer_radius);
        if (dim == 2)
          centre[1] = 0.5 * g.height;
        return {0, g.inner_radius, g.outer_radius, innermost_wall, outermost_wall, centre};
      }

      unsigned int profile_boundary() const override
      {
        return params.mesh_boundaries.profile_id;
      }

    private:
      std::size_t index_of(const unsigned int id) const
      {
        const auto &ids = params.mesh_boundaries.wall_ids;
        return std::find(ids.begin(), ids.end(), id) - ids.begin();
      }

      /// Where two walls of different prescribed speeds meet.
      struct Junction
      {
        Point<dim>   point;
        unsigned int first, second;
        bool         straight; ///< the walls continue each other in a line
      };

      void find_junctions(const Triangulation<dim> &triangulation) const
      {
        const auto &ids = params.mesh_boundaries.wall_ids;
        // vertex -> (wall id, unit tangent of the face) of the wall faces at it
        std::map<unsigned int, std::vector<std::pair<unsigned int, Tensor<1, dim>>>> at_vertex;
        std::map<unsigned int, std::pair<double, unsigned int>> mean_r; // sum r, count
        for (const auto &face : triangulation.active_face_iterators())
          if (face->at_boundary() &&
              std::find(ids.begin(), ids.end(), face->boundary_id()) != ids.end())
            {
              Tensor<1, dim> t = face->vertex(1) - face->vertex(0);
              t /= t.norm();
              for (unsigned int v = 0; v < 2; ++v)
                at_vertex[face->vertex_index(v)].emplace_back(face->boundary_id(), t);
              auto &m = mean_r[face->boundary_id()];
              m.first += face->center()[0];
              ++m.second;
            }
        junctions.clear();
        for (const auto &[vertex, faces] : at_vertex)
          for (std::size_t a = 0; a < faces.size(); ++a)
            for (std::size_t b = a + 1; b < faces.size(); ++b)
              if (faces[a].first != faces[b].first &&
                  prescribed_velocity(faces[a].first) != prescribed_velocity(faces[b].first))
                {
                  const double cross = faces[a].second[0] * faces[b].second[1] -
                                       faces[a].second[1] * faces[b].second[0];
                  auto first = faces[a].first, second = faces[b].first;
                  if (index_of(first) > index_of(second))
                    std::swap(first, second);
                  const Junction j{triangulation.get_vertices()[vertex], first, second,
                                   std::abs(cross) < 1e-8};
                  if (std::none_of(junctions.begin(), junctions.end(), [&](const Junction &k) {
                        return k.first == j.first && k.second == j.second &&
                               k.point.distance(j.point) == 0;
                      }))
                    junctions.push_back(j);
                }
        // Corners in the listing order of the earlier wall.
        std::stable_sort(junctions.begin(), junctions.end(),
                         [&](const Junction &x, const Junction &y) {
                           return index_of(x.first) < index_of(y.first);
                         });
        double lowest = std::numeric_limits<double>::max(), highest = -lowest;
        for (const auto &[id, m] : mean_r)
          {
            const double r = m.first / m.second;
            if (r < lowest)
              lowest = r, innermost_wall = id;
            if (r > highest)
              highest = r, outermost_wall = id;
          }
      }

      mutable std::vector<Junction> junctions;
      mutable unsigned int          innermost_wall = 0, outermost_wall = 0;
    };
  } // namespace

  template <int dim>
  std::unique_ptr<Scene<dim>> make_mesh_file(const ProblemParameters &p)
  {
    return std::make_unique<MeshFileScene<dim>>(p);
  }

  template std::unique_ptr<Scene<1>> make_mesh_file(const ProblemParameters &);
  template std::unique_ptr<Scene<2>> make_mesh_file(const ProblemParameters &);
} // namespace granulo::fem
