#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/fem/commands.h>
#include <granulo/fit/fits.h>

namespace granulo::fem
{
  // declared with the other finite-element commands in granulo/fem/commands.h
  core::Command make_fit_command()
  {
    core::Command c;
    c.name    = "fit";
    c.summary = "calibration: mu(I)/phi(I), A and xi from profiles or DEM fields, shear-band widths";
    c.declare_parameters = [](dealii::ParameterHandler &prm) {
      fem::ProblemParameters::declare_parameters(prm);
      fit::FitParameters::declare_parameters(prm);
    };
    c.run = [](dealii::ParameterHandler &prm, const std::string &prm_file) {
      using namespace granulo::fit;
      fem::ProblemParameters scene;
      scene.parse_parameters(prm, prm_file);
      FitParameters fit;
      fit.parse_parameters(prm, prm_file);
      return run_fit(
        fit, scene.output_directory,
        [&]() {
          switch (fit.type)
            {
              case FitParameters::Type::profile:
                return fit_profile(scene, fit);
              case FitParameters::Type::local_rheology:
                return fit_local_rheology(scene.rheology, fit);
              case FitParameters::Type::dem_fields:
                return fit_dem_fields(scene, fit);
              case FitParameters::Type::shear_band:
              default:
                return fit_shear_band(scene, fit);
            }
        },
        [&](const std::map<std::string, double> &entries, const std::string &file) {
          write_solve_parameters(prm, entries, file);
        });
    };
    return c;
  }
} // namespace granulo::fem
