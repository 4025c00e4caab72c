#ifndef GRANULO_FIT_FIT_REPORT_H
#define GRANULO_FIT_FIT_REPORT_H

#include <granulo/fit/least_squares.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::core
{
  class StagedOutputDirectory;
}

namespace granulo::fit
{
  /// One data point of a fit, as written to fit.csv.
  struct FitPoint
  {
    std::string quantity; ///< what is fitted: v_theta, mu, phi, xi_over_d...
    double      x, data, error, model, residual;
    bool        used; ///< in the misfit (false: left out, see fit.json)
  };

  /// One panel pair (data + curve above, residuals below) of fit.png.
  struct PlotPanel
  {
    std::string quantity, xlabel, ylabel, residual_label;
    bool        logx = false, logy = false;
  };

  /// Everything a fit produces; written by write_fit_outputs.
  struct FitOutcome
  {
    std::vector<LeastSquaresResult> fits; ///< one per independent fit
    std::vector<FitPoint>           points;
    /// The fitted model on a fine grid: (quantity, x, model).
    std::vector<std::tuple<std::string, double, double>> curve;
    std::vector<PlotPanel>          panels;
    std::string                     title;
    nlohmann::json                  extra; ///< type-specific entries of fit.json
    /// "Section/Entry" -> value to set in parameters.prm.
    std::map<std::string, double>   fitted_entries;
    /// Further files (name -> content), e.g. the Table 2.1 layout.
    std::map<std::string, std::string> extra_files;
    unsigned int                    forward_solves = 0;
    bool                            plot           = true;
  };

  /// Writes parameters.prm: (fitted "Section/Entry" -> value, file).
  using SolveParametersWriter =
    std::function<void(const std::map<std::string, double> &, const std::string &)>;

  /// Write fit.json, fit.csv, fit_curve.csv, parameters.prm (by
  /// @p write_solve_parameters) and fit.png (by the plot script; if python3
  /// or matplotlib is missing or fails, a one-line warning and "plot" in
  /// fit.json say so).
  void write_fit_outputs(const FitOutcome               &outcome,
                         const SolveParametersWriter    &write_solve_parameters,
                         double                          wall_time_s,
                         core::StagedOutputDirectory    &output);

  /// A value as parameters.prm writes it (10 significant digits).
  std::string format_entry_value(double v);

  /// parameters.prm of `granulo solve`: every entry of @p prm that the
  /// solve command knows (the Fit and Compare subsections dropped), with
  /// @p entries ("Section/Entry" -> value) set (solve_parameters.cc, in
  /// granulo-fem).
  void write_solve_parameters(dealii::ParameterHandler            &prm,
                              const std::map<std::string, double> &entries,
                              const std::string                   &file);

  /// Run the plot script on @p folder (it reads folder/.plot.json, which
  /// is written from @p spec and removed afterwards). Returns "" on success
  /// or why no plot was made.
  std::string run_plot_script(const std::string &folder, const nlohmann::json &spec);
} // namespace granulo::fit

#endif
