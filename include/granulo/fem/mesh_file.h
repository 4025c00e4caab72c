#ifndef GRANULO_FEM_MESH_FILE_H
#define GRANULO_FEM_MESH_FILE_H

#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
  template <int dim, int spacedim>
  class Triangulation;
} // namespace dealii

namespace granulo::fem
{
  struct ProblemParameters;

  /// Subsection "Boundary conditions/Mesh file" (Geometry/Type = mesh file):
  /// the condition of every physical tag on the boundary of the Gmsh mesh,
  /// named as the mesh names it (Physical Curve("inner") = ...; a tag
  /// without a name by its number).
  struct MeshFileParameters
  {
    /// Rough walls: tag and angular velocity [rad/s], in the order listed.
    std::vector<std::pair<std::string, double>> walls;
    /// Traction-free boundaries with zero fluidity flux (free surface,
    /// symmetry axis).
    std::vector<std::string> traction_free;
    /// Tag along which profile.csv is sampled ("": the top of the mesh).
    std::string profile_boundary;
    /// Wall whose speed is subtracted from the unknown ("": the first wall
    /// at rest, else the first wall).
    std::string reference_wall;

    /// Filled by read_mesh_file_boundaries: the boundary id of each wall
    /// (same order as walls), of the profile and reference boundaries.
    std::vector<unsigned int> wall_ids;
    unsigned int              profile_id   = 0;
    unsigned int              reference_id = 0;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm,
                          const std::string        &filename);
  };

  /// Read Geometry/Mesh file of @p p into @p triangulation: a Gmsh .msh
  /// (format 2 or 4, ASCII) of quadrilaterals. Throws core::InputError
  /// naming @p prm_file, the entry and the mesh file when the file is
  /// unreadable or malformed or holds other cells than quadrilaterals.
  void read_mesh_file(const ProblemParameters        &p,
                      const std::string              &prm_file,
                      dealii::Triangulation<2, 2>    &triangulation);

  /// Read and check the mesh of @p p and complete @p p from it: the
  /// boundary ids of the conditions (MeshFileParameters), the extent of the
  /// cell (Geometry/Inner radius, Outer radius, Height: the mesh's
  /// bounding box, whose bottom must be at z = 0) and whether the top is a
  /// wall. Refused with core::InputError: a boundary without a physical
  /// tag, a tag without a condition or with two, a condition naming a tag
  /// the mesh does not have, no wall at all, a mesh reaching r < 0, a grain
  /// larger than the cell.
  void complete_from_mesh_file(ProblemParameters &p, const std::string &prm_file);
} // namespace granulo::fem

#endif
