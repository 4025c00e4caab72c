#ifndef GRANULO_DEM_PARTICLES_H
#define GRANULO_DEM_PARTICLES_H

#include <granulo/dem/vec3.h>

#include <cstdint>
#include <vector>

namespace granulo::dem
{
  /// Index of the wall group of a particle that is integrated freely.
  constexpr int free_particle = -1;

  /// All spheres, mobile and frozen (wall) ones, stored as structure of
  /// arrays: the force kernel streams through positions and velocities only.
  /// Frozen particles have inv_mass = inv_inertia = 0, so that the effective
  /// mass of a contact with a wall is the mass of the mobile sphere.
  struct Particles
  {
    std::vector<Vec3>         position, velocity, omega, force, torque;
    std::vector<double>       radius, mass, inv_mass, inv_inertia;
    std::vector<std::int64_t> id;
    std::vector<int>          type;
    /// free_particle, or the index of the wall group that moves it.
    std::vector<int> wall_group;

    std::size_t size() const { return position.size(); }

    /// Append a sphere of the given diameter and density. Frozen spheres
    /// (wall_group >= 0) get infinite mass for the contact law.
    void add(const Vec3 &x, double diameter, double density, int type_,
             int wall_group_ = free_particle, const Vec3 &v = {});

    /// Reorder every array: new index k holds old index order[k].
    void permute(const std::vector<std::uint32_t> &order);

    bool is_free(std::size_t i) const { return wall_group[i] == free_particle; }
  };
} // namespace granulo::dem

#endif
