// Type = shear band: v_theta(r) = Omega R_in exp(-(r - R_in)/lambda)
// (thesis Eq. 4.1) fitted in ln v.

#include <granulo/core/input_error.h>
#include <granulo/fit/fits.h>

#include <cmath>
#include <sstream>

namespace granulo::fit
{
  ShearBandResult fit_exponential_band(const std::vector<double> &x,
                                       const std::vector<double> &v,
                                       const std::vector<double> &err,
                                       const std::vector<bool>   &used,
                                       const double v0, const double x0,
                                       const double lambda_start, const double tolerance,
                                       const std::string &context)
  {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (used[i] && v[i] * v0 > 0)
        idx.push_back(i);
    // residual ln(v_model / v_data) / sigma_ln, sigma_ln = err/|v| or 1
    auto sigma = [&](const std::size_t i) {
      return err[i] > 0 ? err[i] / std::abs(v[i]) : 1.;
    };
    LeastSquaresProblem problem;
    problem.names       = {"Shear band width"};
    problem.start       = {lambda_start};
    problem.log_scale   = {true};
    problem.lower       = {1e-12};
    problem.upper       = {1e12};
    problem.n_residuals = idx.size();
    problem.residuals   = [&](const std::vector<double> &p, std::vector<double> &r) {
      for (std::size_t k = 0; k < idx.size(); ++k)
        {
          const std::size_t i = idx[k];
          r[k] = (std::log(std::abs(v0)) - (x[i] - x0) / p[0] - std::log(std::abs(v[i]))) / sigma(i);
        }
      return true;
    };
    ShearBandResult res;
    res.ls = solve_least_squares(problem, context);
    if (!res.ls.converged)
      throw core::SolveError(context + ": the shear-band fit did not converge (" +
                             res.ls.status + ")");
    res.lambda    = res.ls.values[0];
    res.ci95_low  = res.ls.parameters[0].ci95_low;
    res.ci95_high = res.ls.parameters[0].ci95_high;
    res.n_used    = idx.size();
    res.x_first   = x[idx.front()];
    res.x_holds   = std::nan("");
    for (const std::size_t i : idx)
      {
        const double model = std::abs(v0) * std::exp(-(x[i] - x0) / res.lambda);
        const double dev   = std::abs(std::abs(v[i]) / model - 1.);
        const double two_sigma =
          err[i] > 0 ? 2. * err[i] / std::abs(v[i]) : 0.;
        if (dev > std::max(tolerance, two_sigma))
          break;
        res.x_holds = x[i];
        ++res.n_holds;
      }
    return res;
  }

  FitOutcome fit_shear_band(const fem::ProblemParameters &scene, const FitParameters &fit)
  {
    if (scene.coordinate_system != fem::CoordinateSystem::axisymmetric ||
        scene.geometry.type == fem::GeometryParameters::Type::plane_shear)
      throw core::InputError(fit.prm_file + ": Coordinate system: shear-band fits "
                             "(v = Omega R_in exp(-(r - R_in)/lambda)) need the "
                             "axisymmetric annulus");
    for (const auto &n : fit.parameters)
      if (n != "Shear band width")
        throw core::InputError(fit.parameters_entry() + ": '" + n +
                               "' names no parameter of the shear-band model "
                               "(Shear band width)");
    if (scene.boundary.outer_wall_angular_velocity != 0)
      throw core::InputError(fit.prm_file + ": Boundary conditions/Outer wall angular "
                             "velocity: the shear-band fit takes the outer wall at rest");
    const VelocityData data  = read_velocity_profile(fit, scene);
    const double       R_in  = scene.geometry.inner_radius;
    const double       v0    = scene.boundary.inner_wall_angular_velocity * R_in;
    if (v0 == 0 || v0 * data.sign < 0)
      throw core::InputError(fit.prm_file + ": Boundary conditions/Inner wall angular "
                             "velocity: must be non-zero and of the sign of the data's v_theta");
    const ShearBandResult band = fit_exponential_band(
      data.x, data.v, data.err, data.used, v0, R_in,
      0.1 * (scene.geometry.outer_radius - R_in), fit.agreement_tolerance, data.file);

    FitOutcome out;
    out.fits.push_back(band.ls);
    for (std::size_t i = 0; i < data.x.size(); ++i)
      {
        const double m = v0 * std::exp(-(data.x[i] - R_in) / band.lambda);
        out.points.push_back({"v_theta", data.x[i], data.v[i], data.err[i], m,
                              std::log(m / data.v[i]), data.used[i] && data.v[i] * v0 > 0});
      }
    const double r_end = scene.geometry.outer_radius;
    for (int k = 0; k <= 200; ++k)
      {
        const double r = R_in + (r_end - R_in) * k / 200.;
        out.curve.emplace_back("v_theta", r, v0 * std::exp(-(r - R_in) / band.lambda));
      }
    out.panels.push_back({"v_theta", "r [m]", "v_theta [m/s]", "ln(model / data)", false, true});
    out.extra["type"]      = "shear band";
    out.extra["data_file"] = data.file;
    out.extra["model"]     = "v_theta = Omega R_in exp(-(r - R_in)/lambda), Omega R_in = " +
                         std::to_string(v0) + " m/s";
    out.extra["misfit_definition"] =
      data.has_errors ? "sum of (ln(v_model/v_data) / (err/|v_data|))^2" :
                        "sum of ln(v_model/v_data)^2 (equal weights)";
    out.extra["lambda_over_d"] = band.lambda / scene.material.grain_diameter;
    // "to" is null when already the first point is off: the fit holds
    // nowhere, not at the first point.
    out.extra["fit_holds"] = {{"from", band.x_first},
                              {"to", band.n_holds > 0 ? nlohmann::json(band.x_holds) : nlohmann::json()},
                              {"points", band.n_holds},
                              {"criterion", "every point from the first within " +
                                              std::to_string(fit.agreement_tolerance) +
                                              " relative deviation or two standard errors "
                                              "(to = null, points = 0: the first point is off)"}};
    out.extra["left_out_below_velocity_floor"] = data.n_below_floor;
    out.extra["left_out_small_displacement"]   = data.n_small_displacement;
    out.extra["left_out_missing_values"]       = data.n_missing;
    std::ostringstream t;
    t << "shear band: lambda = " << band.lambda * 1e3 << " mm [" << band.ci95_low * 1e3 << ", "
      << band.ci95_high * 1e3 << "], ";
    if (band.n_holds > 0)
      t << "holds on r in [" << band.x_first << ", " << band.x_holds << "] m";
    else
      t << "holds nowhere (the first point, r = " << band.x_first << " m, is off)";
    out.title = t.str();
    return out;
  }
} // namespace granulo::fit
