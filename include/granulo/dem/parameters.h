#ifndef GRANULO_DEM_PARAMETERS_H
#define GRANULO_DEM_PARAMETERS_H

#include <granulo/dem/run_parameters.h>

#include <string>

namespace granulo::core
{
  class ParameterHandler;
}

namespace granulo::dem
{
  /// Declare every DEM entry, with unit and range in its documentation.
  void declare_parameters(core::ParameterHandler &prm);

  /// Read the declared entries; InputError names @p prm_file and the entry
  /// for values that are valid for their pattern but not together.
  RunParameters parse_parameters(core::ParameterHandler &prm, const std::string &prm_file);
} // namespace granulo::dem

#endif
