#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/commands.h>
#include <granulo/fit/fits.h>

#include <iomanip>
#include <iostream>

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
      dealii::Timer          timer;
      using namespace granulo::fit;
      fem::ProblemParameters scene;
      scene.parse_parameters(prm, prm_file);
      FitParameters fit;
      fit.parse_parameters(prm, prm_file);
      core::StagedOutputDirectory output(scene.output_directory);
      static const char *type_names[] = {"profile", "local rheology", "dem fields", "shear band"};
      std::cout << "granulo fit " << prm_file << ": " << type_names[int(fit.type)] << " fit of "
                << fit.data_file << std::endl;
      FitOutcome outcome;
      switch (fit.type)
        {
          case FitParameters::Type::profile:
            outcome = fit_profile(scene, fit);
            break;
          case FitParameters::Type::local_rheology:
            outcome = fit_local_rheology(scene, fit);
            break;
          case FitParameters::Type::dem_fields:
            outcome = fit_dem_fields(scene, fit);
            break;
          case FitParameters::Type::shear_band:
            outcome = fit_shear_band(scene, fit);
            break;
        }
      outcome.plot = fit.plot;
      write_fit_outputs(outcome, prm, timer.wall_time(), output);
      output.commit();
      for (const auto &f : outcome.fits)
        for (const auto &q : f.parameters)
          std::cout << "  " << q.name << " = " << std::setprecision(6) << q.value
                    << "  (95 %: " << q.ci95_low << " .. " << q.ci95_high << ")" << std::endl;
      std::cout << "  " << outcome.forward_solves << " forward solves, "
                << std::setprecision(3) << timer.wall_time() << " s; results in "
                << output.target() << std::endl;
      return 0;
    };
    return c;
  }
} // namespace granulo::fem
