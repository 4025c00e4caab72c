#ifndef GRANULO_DEM_LAMMPS_IO_H
#define GRANULO_DEM_LAMMPS_IO_H

#include <granulo/dem/box.h>
#include <granulo/dem/particles.h>

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace granulo::dem
{
  /// Read a LAMMPS data file written with atom_style sphere (columns
  /// id type diameter density x y z [ix iy iz]; optional Velocities section
  /// id vx vy vz wx wy wz). Atoms of @p frozen_type become wall group 0.
  /// Throws InputError naming the file and line on malformed input.
  void read_lammps_data(const std::string &file, Particles &particles, Box &box,
                        int frozen_type);
  /// The same from a stream; @p file names it in messages.
  void read_lammps_data(std::istream &in, const std::string &file, Particles &particles, Box &box,
                        int frozen_type);

  /// One frame of a LAMMPS text dump (dump custom).
  struct DumpFrame
  {
    long long timestep = 0;
    Box       box;
    Particles particles;
    /// Per-atom stress*volume (LAMMPS compute stress/atom, columns c_*[1-6]:
    /// xx yy zz xy xz yz), when present; empty otherwise.
    std::vector<std::array<double, 6>> atom_stress;
  };

  /// Read every frame of a dump with columns id type x y z vx vy vz and
  /// radius (or diameter); omegax/y/z, fx/fy/fz and a c_*[1..6] stress are
  /// used when present. Mass from @p density.
  std::vector<DumpFrame> read_lammps_dump(const std::string &file, double density,
                                          int frozen_type);
  std::vector<DumpFrame> read_lammps_dump(std::istream &in, const std::string &file,
                                          double density, int frozen_type);

  /// One contact of a LAMMPS local dump: atom ids and the force on I by J.
  struct DumpContact
  {
    std::int64_t id_i = 0, id_j = 0;
    Vec3         force_on_i;
  };
  struct ContactFrame
  {
    long long                timestep = 0;
    std::vector<DumpContact> contacts;
  };

  /// Read a LAMMPS `dump local` file whose first five ENTRIES columns are
  /// id_I id_J f_x f_y f_z (for instance `compute 1 all property/local
  /// patom1 patom2`, `compute 2 all pair/local fx fy fz`, `dump 1 all local
  /// N file c_1[1] c_1[2] c_2[1] c_2[2] c_2[3]`).
  std::vector<ContactFrame> read_lammps_contact_dump(const std::string &file);
  std::vector<ContactFrame> read_lammps_contact_dump(std::istream &in, const std::string &file);
} // namespace granulo::dem

#endif
