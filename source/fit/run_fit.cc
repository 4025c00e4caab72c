// The frame of `granulo fit` that both executables share: granulo-fem
// (every fit type) and granulo itself (the fits that need no deal.II).

#include <granulo/core/output_directory.h>
#include <granulo/fit/fits.h>

#include <chrono>
#include <iomanip>
#include <iostream>

namespace granulo::fit
{
  int run_fit(const FitParameters                &fit,
              const std::string                  &output_directory,
              const std::function<FitOutcome()>  &fit_data,
              const SolveParametersWriter        &write_solve_parameters)
  {
    const auto start = std::chrono::steady_clock::now();
    auto       seconds = [&]() {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    core::StagedOutputDirectory output(output_directory);
    static const char *type_names[] = {"profile", "local rheology", "dem fields", "shear band"};
    std::cout << "granulo fit " << fit.prm_file << ": " << type_names[int(fit.type)] << " fit of "
              << fit.data_file << std::endl;
    FitOutcome outcome = fit_data();
    outcome.plot       = fit.plot;
    write_fit_outputs(outcome, write_solve_parameters, seconds(), output);
    output.commit();
    for (const auto &f : outcome.fits)
      for (const auto &q : f.parameters)
        std::cout << "  " << q.name << " = " << std::setprecision(6) << q.value
                  << "  (95 %: " << q.ci95_low << " .. " << q.ci95_high << ")" << std::endl;
    std::cout << "  " << outcome.forward_solves << " forward solves, " << std::setprecision(3)
              << seconds() << " s; results in " << output.target() << std::endl;
    return 0;
  }
} // namespace granulo::fit
