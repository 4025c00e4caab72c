#ifndef GRANULO_FIT_FITS_H
#define GRANULO_FIT_FITS_H

#include <granulo/fem/problem_parameters.h>
#include <granulo/fit/data_table.h>
#include <granulo/fit/fit_report.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::fit
{
  /// Subsection "Fit" of `granulo fit`.
  struct FitParameters
  {
    enum class Type
    {
      profile,
      local_rheology,
      dem_fields,
      shear_band
    };
    enum class Misfit
    {
      automatic,
      log_velocity,
      velocity
    };
    /// Rows of a profile without a position, speed or speed error (nan).
    enum class MissingValues
    {
      skip_at_ends, ///< leading and trailing such rows left out, others refused
      skip,         ///< every such row left out
      refuse        ///< any such row refused
    };
    /// profile, Dimension = 2: the radial line of the 2D solution that the
    /// data are compared with (the lines of granulo solve's profile files).
    enum class ProfileLine
    {
      surface,   ///< z = H: the top boundary (profile.csv)
      bottom,    ///< z = min(d, H/2) (profile_bottom.csv)
      mid_height ///< z = H/2 (profile_mid_height.csv)
    };
    Type                     type = Type::profile;
    std::string              data_file; ///< resolved against the prm folder
    std::vector<std::string> parameters; ///< empty: the type's default
    Misfit                   misfit               = Misfit::automatic;
    double                   velocity_floor       = 1e-8;
    double                   minimum_displacement = 1.;
    MissingValues            missing_values       = MissingValues::skip_at_ends;
    ProfileLine              profile_line         = ProfileLine::surface;
    unsigned int             max_forward_solves   = 100;
    double                   signal_to_noise      = 2.;
    double                   relative_fluidity_error = 1e-3;
    double                   agreement_tolerance  = 0.25;
    bool                     plot                 = true;
    /// profile: a forward solve near the best parameters so far (relative
    /// step <= 1e-3) starts from the solution there (false: every solve
    /// from the solver's own start).
    bool                     warm_start           = true;
    std::string              prm_file;
    /// The subsection of the entries that messages name: Fit, or Compare
    /// when granulo compare reads its data file.
    std::string              section = "Fit";

    /// For deal.II's or granulo's own parameter reader
    /// (source/fit/fit_parameters.templates.h).
    template <typename Handler>
    static void declare_parameters(Handler &prm);
    template <typename Handler>
    void parse_parameters(Handler &prm, const std::string &filename);
    /// "FILE: Fit/Parameters" for messages.
    std::string parameters_entry() const { return prm_file + ": Fit/Parameters"; }
  };

  /// A measured velocity profile v(x) read from a data file by header names
  /// (r / v_theta / v_theta_err, or y / v_x / v_x_err), checked: positions
  /// strictly increasing inside the cell, one sign of velocity (beyond the
  /// floor). Rows with a non-finite position, speed or speed error are left
  /// out (n_missing) or refused as FitParameters::missing_values says.
  /// Points below the floor or, when the file has a `displacement`
  /// column (mean grain diameters), whose grains moved less than the minimum
  /// displacement (or have no displacement), are kept but marked unused.
  struct VelocityData
  {
    std::string         position_name, velocity_name;
    std::vector<double> x, v, err; ///< err = 0 without an error column
    std::vector<bool>   used;
    bool                has_errors = false;
    double              v_max = 0, sign = 1;
    unsigned int        n_below_floor = 0, n_small_displacement = 0;
    unsigned int        n_missing = 0; ///< rows left out: nan position, speed or error
    std::string         file;
    std::vector<std::string> where; ///< FILE:LINE of each point
  };

  VelocityData read_velocity_profile(const FitParameters           &fit,
                                     const fem::ProblemParameters  &scene);

  /// Exponential shear band v = v_0 exp(-(x - x_0)/lambda) fitted in ln v.
  struct ShearBandResult
  {
    LeastSquaresResult ls;
    double             lambda, ci95_low, ci95_high;
    /// The fit holds (every point from the first within the agreement
    /// tolerance, in ratio, or within two standard errors) on [x_first,
    /// x_holds]: the first n_holds fitted points. If already the first
    /// point is off, n_holds = 0 and x_holds is NaN (it holds nowhere).
    double             x_first, x_holds;
    unsigned int       n_used, n_holds = 0;
  };
  ShearBandResult fit_exponential_band(const std::vector<double> &x,
                                       const std::vector<double> &v,
                                       const std::vector<double> &err,
                                       const std::vector<bool>   &used,
                                       double v0, double x0, double lambda_start,
                                       double tolerance, const std::string &context);

  FitOutcome fit_profile(const fem::ProblemParameters &scene, const FitParameters &fit);
  /// @p start: the law and the start values (subsection Rheology).
  FitOutcome fit_local_rheology(const fem::Rheology &start, const FitParameters &fit);
  /// The frame of `granulo fit` in either executable: the header line,
  /// @p fit_data (one of the fits below), the outputs in @p output_directory
  /// (staged, committed when complete) and the summary lines. Returns the
  /// exit code.
  int run_fit(const FitParameters               &fit,
              const std::string                 &output_directory,
              const std::function<FitOutcome()> &fit_data,
              const SolveParametersWriter       &write_solve_parameters);

  /// `granulo fit` without deal.II, in the granulo executable: if the
  /// parameter file (with @p args: FILE.prm and the overrides) asks for a
  /// fit that needs no finite-element solver (Type = local rheology) and
  /// sets only entries of its subsections (Fit, Material, Rheology,
  /// Output), runs it and returns the exit code. Otherwise, and whenever
  /// reading the file fails, returns nothing: granulo-fem then runs the
  /// command and gives the message of record.
  std::optional<int> run_fit_without_dealii(const std::vector<std::string> &args);

  FitOutcome fit_dem_fields(const fem::ProblemParameters &scene, const FitParameters &fit);
  FitOutcome fit_shear_band(const fem::ProblemParameters &scene, const FitParameters &fit);
} // namespace granulo::fit

#endif
