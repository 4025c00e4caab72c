// granulo compare: what the 1D report (compare_command.cc) and the 2D
// report (compare_2d.cc) share. Private to source/fit.
#ifndef GRANULO_FIT_COMPARE_H
#define GRANULO_FIT_COMPARE_H

#include <granulo/fem/problem_parameters.h>
#include <granulo/fem/solve_report.h>
#include <granulo/fit/fits.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::fem
{
  template <int dim>
  class SteadySolver;
}

namespace granulo::fit::compare
{
  /// Subsection Compare.
  struct Settings
  {
    std::string   prm_file;
    std::string   data_entry; ///< as written; empty: no data file
    double        band_floor = 1e-3;
    double        plot_floor = 1e-12;
    FitParameters data_reading; ///< how the data file is read (section Compare)
  };

  /// One model's converged solve.
  template <int dim>
  struct ModelRun
  {
    std::unique_ptr<fem::SteadySolver<dim>> solver;
    fem::SolveReport                        report;
    ModelRun();
    ModelRun(ModelRun &&) noexcept;
    ~ModelRun();
  };

  /// The scene with Rheology/Model = @p model, solved quietly; a solve that
  /// does not converge throws SolveError (nothing is written).
  template <int dim>
  ModelRun<dim> run_model(fem::ProblemParameters     p,
                          fem::Rheology::Model       model,
                          const std::string         &prm_file);

  /// The data file of Compare/Data file, read (positions checked against
  /// the cell); empty when there is none.
  VelocityData read_data(const Settings &s, const fem::ProblemParameters &scene);

  /// lambda of thesis Eq. 4.1, v = v_wall exp(-distance/lambda), fitted in
  /// ln v to the points @p used: {"lambda", "ci95", "lambda_over_d",
  /// "points", "holds_to_distance" (NaN, null in a file, when already the
  /// first point is off), "holds_points", "rms_ln_misfit"}, or {"lambda": null,
  /// "why"} when it cannot be fitted.
  nlohmann::json band_fit(const std::vector<double> &distance,
                          const std::vector<double> &v,
                          const std::vector<bool>   &used,
                          double                     v_wall,
                          double                     lambda_start,
                          double                     grain_diameter,
                          const std::string         &context);

  std::string fmt(double v, int digits = 4);

  /// The 2D (r, z) report: both models along the radial lines of granulo
  /// solve's profile files (compare_2d.cc).
  int run_2d(const Settings               &s,
             const fem::ProblemParameters &scene,
             dealii::ParameterHandler     &prm);
} // namespace granulo::fit::compare

#endif
