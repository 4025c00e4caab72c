#ifndef GRANULO_DEM_COMMAND_H
#define GRANULO_DEM_COMMAND_H

#include <granulo/core/command.h>

namespace granulo::dem
{
  /// `granulo dem FILE.prm`: run a DEM scene (see --print-parameters dem).
  core::LightCommand make_dem_command();
} // namespace granulo::dem

#endif
