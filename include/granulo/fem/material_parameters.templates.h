#ifndef GRANULO_FEM_MATERIAL_PARAMETERS_TEMPLATES_H
#define GRANULO_FEM_MATERIAL_PARAMETERS_TEMPLATES_H

// Subsection "Material", for either parameter reader (see
// granulo/core/patterns_of.h): instantiated for deal.II's in
// problem_parameters.cc and for granulo's own in the fit commands that
// start without deal.II.

#include <granulo/core/parameter_io.h>
#include <granulo/core/patterns_of.h>
#include <granulo/fem/problem_parameters.h>

namespace granulo::fem
{
  template <typename Handler>
  void MaterialParameters::declare_parameters(Handler &prm)
  {
    using P = core::PatternsOf<Handler>;
    prm.enter_subsection("Material");
    prm.declare_entry("Grain diameter", "0.002", P::Double(),
                      "Mean grain diameter d [m], > 0.");
    prm.declare_entry("Grain density", "2450", P::Double(),
                      "Grain material density rho_s [kg/m^3], > 0.");
    prm.declare_entry("Solid fraction", "0.62", P::Double(0., 1.),
                      "Solid fraction phi used in the lithostatic pressure "
                      "phi rho_s g (H - y) [-], 0 < phi <= 1.");
    prm.leave_subsection();
  }

  template <typename Handler>
  void MaterialParameters::parse_parameters(Handler &prm, const std::string &filename)
  {
    using core::require;
    prm.enter_subsection("Material");
    grain_diameter = prm.get_double("Grain diameter");
    grain_density  = prm.get_double("Grain density");
    solid_fraction = prm.get_double("Solid fraction");
    prm.leave_subsection();
    require(grain_diameter > 0, filename, "Material/Grain diameter",
            "must be > 0");
    require(grain_density > 0, filename, "Material/Grain density",
            "must be > 0");
    require(solid_fraction > 0, filename, "Material/Solid fraction",
            "must be > 0");
  }
} // namespace granulo::fem

#endif
