#ifndef GRANULO_DEM_SNAPSHOT_H
#define GRANULO_DEM_SNAPSHOT_H

#include <granulo/dem/particles.h>

#include <string>
#include <utility>
#include <vector>

namespace granulo::dem
{
  /// Particles as VTK PolyData (.vtp, ASCII, readable by ParaView): points
  /// with radius, velocity, angular velocity, id, type and wall flag.
  void write_vtp(const std::string &file, const Particles &particles);

  /// ParaView collection of snapshots: (time, file name relative to the pvd).
  void write_pvd(const std::string &file,
                 const std::vector<std::pair<double, std::string>> &snapshots);
} // namespace granulo::dem

#endif
