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

  /// Consistency of the entries of a generated scene (simple-shear,
  /// plane-shear-gravity, annular) that can be checked before any sphere is
  /// placed: diameters, and the time step against the contact time.
  /// Throws InputError naming p.prm_file and the entry. (Checks that need
  /// the packing, such as the box against the neighbour stencil, are in
  /// build_scene.)
  void check_generated_scene(const RunParameters &p);
} // namespace granulo::dem

#endif
