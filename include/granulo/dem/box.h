#ifndef GRANULO_DEM_BOX_H
#define GRANULO_DEM_BOX_H

#include <granulo/dem/vec3.h>

#include <array>

namespace granulo::dem
{
  /// Simulation box: periodic or open in each direction; optionally
  /// Lees–Edwards in y (flow along x, gradient along y): the periodic image
  /// above (y + L_y) is shifted by shear_offset in x and moves with
  /// shear_rate * L_y along x.
  struct Box
  {
    Vec3                lo;
    Vec3                length;
    std::array<bool, 3> periodic{{false, false, false}};
    bool                lees_edwards = false;
    double              shear_rate   = 0;
    /// Not wrapped between neighbour-list builds, so that the image shifts
    /// stored in the list stay continuous in time.
    double shear_offset = 0;

    double shear_velocity() const { return shear_rate * length.y; }
    double volume() const { return length.x * length.y * length.z; }
  };

  /// Offset of periodic image @p code, added to the partner's position and
  /// velocity. Codes enumerate nx in [-2,2] (x can need two boxes when the
  /// Lees–Edwards offset is added), ny and nz in [-1,1].
  struct ImageShift
  {
    Vec3 position;
    Vec3 velocity;
  };

  constexpr int image_code(int nx, int ny, int nz)
  {
    return (nx + 2) * 9 + (ny + 1) * 3 + (nz + 1);
  }
  constexpr int zero_image = image_code(0, 0, 0);
  constexpr int n_image_codes = 45;

  using ImageTable = std::array<ImageShift, n_image_codes>;

  inline ImageTable make_image_table(const Box &box)
  {
    ImageTable t{};
    for (int nx = -2; nx <= 2; ++nx)
      for (int ny = -1; ny <= 1; ++ny)
        for (int nz = -1; nz <= 1; ++nz)
          {
            auto &s      = t[image_code(nx, ny, nz)];
            s.position.x = nx * box.length.x;
            s.position.y = ny * box.length.y;
            s.position.z = nz * box.length.z;
            if (box.lees_edwards)
              {
                s.position.x += ny * box.shear_offset;
                s.velocity.x = ny * box.shear_velocity();
              }
          }
    return t;
  }
} // namespace granulo::dem

#endif
