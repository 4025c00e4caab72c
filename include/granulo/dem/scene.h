#ifndef GRANULO_DEM_SCENE_H
#define GRANULO_DEM_SCENE_H

#include <granulo/dem/run_parameters.h>
#include <granulo/dem/simulation.h>

#include <array>
#include <limits>
#include <utility>
#include <vector>

namespace granulo::dem
{
  /// Where and along which directions the profiles are binned. Components
  /// are reported in the local basis (flow, gradient, neutral): for a slab
  /// (x, y, z) with gradient y and flow x; for the annulus (theta, r, z).
  struct ProfileGeometry
  {
    bool   cylindrical   = false;
    int    gradient_axis = 1;
    int    flow_axis     = 0;
    double axis_x = 0, axis_y = 0;
    /// Lees–Edwards box (periodic along the gradient): the image of a bin
    /// one period L higher moves faster by lees_edwards_rate * L along the
    /// flow. Zero otherwise.
    double lees_edwards_rate = 0;
    /// Bins along z as well (an (r, z) grid, the bottom-driven annulus):
    /// bin k = k_z * n_r + k_r.
    unsigned int n_z_bins = 1;
  };

  /// A ready-to-run simulation and what the driver needs to measure it.
  struct Scene
  {
    SceneType       type = SceneType::simple_shear;
    Simulation      sim;
    ProfileGeometry geometry;
    double          mean_diameter = 0;
    /// Spheres of larger radius form the large species of the per-species
    /// profiles (midway between the small and large radius; infinite for a
    /// single species).
    double          large_radius  = std::numeric_limits<double>::infinity();
    double          density       = 0;
    int bottom_wall = -1, top_wall = -1, inner_wall = -1, outer_wall = -1;
    /// annular-bottom: the top plate is wall groups top_wall ..
    /// top_wall + n_top_rings - 1 (rings from the inside out), ring k
    /// pressing on the annulus top_ring_radii[k] .. top_ring_radii[k + 1]
    /// (from the inner to the outer cylinder surface).
    int                 n_top_rings = 1;
    std::vector<double> top_ring_radii;
    /// annular, fixed outer wall: the radius at which its servo stops.
    double outer_radius_final = 0;
    /// Fixed profile bounds along the gradient (LAMMPS scenes).
    double fixed_lo = 0, fixed_hi = 0;
    /// Lengths of the periodic directions spanning each bin.
    double bin_span = 0;
    /// Normal axis of each wall group in the local basis: 1 along the
    /// gradient (y, r; the default for every wall when empty), 2 along z
    /// (the plates of the bottom-driven annulus).
    std::vector<int> wall_normal_axis;
    /// annular-bottom: the fill height at solid fraction 0.6 (nominal
    /// shear rate Omega R_mid / height).
    double fill_height = 0;
    /// LAMMPS dumps: per-atom stress*volume (xx yy zz xy xz yz, LAMMPS sign)
    /// used instead of contact forces, when the dump has it.
    const std::vector<std::array<double, 6>> *atom_stress = nullptr;
    /// LAMMPS dumps: contacts from a local dump (particle indices, force on
    /// i), used instead of the neighbour list when has_dump_contacts.
    struct IndexedContact
    {
      std::uint32_t i, j;
      Vec3          force_on_i;
    };
    bool                        has_dump_contacts = false;
    std::vector<IndexedContact> dump_contacts;
  };

  /// Build the scene of @p prm, validating it (InputError naming the file
  /// and entry): contact time resolved by the step, box at least two
  /// interaction ranges wide, no initial overlap beyond the tolerance.
  Scene build_scene(const RunParameters &prm);

  /// Profile range along the gradient at the current time (between the
  /// wall surfaces next to walls).
  std::pair<double, double> profile_bounds(const Scene &scene);
  /// Profile range along z of a 2D (r, z) grid: from the bottom plate's
  /// surface to the top plate's.
  std::pair<double, double> profile_z_bounds(const Scene &scene);
  /// Whether wall group @p group is (a ring of) the top plate.
  bool is_top_wall(const Scene &scene, int group);
  /// Radial range a plate presses on: a top ring its own part of the
  /// annulus, any other plate the whole annulus between the cylinders.
  std::pair<double, double> plate_span(const Scene &scene, int group);

  /// Nominal shear strain and shear rate of the scene.
  double scene_strain(const Scene &scene);
  double scene_shear_rate(const Scene &scene);

  /// Scene-specific controls applied between steps (the annular fixed
  /// wall stops its servo once it has reached its radius).
  void update_scene_controls(Scene &scene);
} // namespace granulo::dem

#endif
