// Type = dem fields: the cooperativity length from coarse-grained DEM
// fields, xi^2 = (g - g_loc(mu, P)) / lap g per bin, and a power law
// xi/d = A |mu - mu_s|^-nu = (A mu_s^-nu) (|mu - mu_s|/mu_s)^-nu.

#include <granulo/core/input_error.h>
#include <granulo/fit/fits.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace granulo::fit
{
  FitOutcome fit_dem_fields(const fem::ProblemParameters &scene, const FitParameters &fit)
  {
    const bool axisymmetric = scene.coordinate_system == fem::CoordinateSystem::axisymmetric &&
                              scene.geometry.type != fem::GeometryParameters::Type::plane_shear;
    const DataTable   t   = DataTable::read_csv(fit.data_file);
    const std::string pos = axisymmetric ? "r" : "y";
    require_increasing(t, pos);
    const auto       &x  = t.column(pos);
    // g, mu, P may be undefined (nan) in some bins of a DEM run as it
    // stands, e.g. where the bin next to a wall has no centred shear rate:
    // such bins, and their neighbours' Laplacians, are left out and counted
    const auto       &g  = t.raw_column("g");
    const auto       &mu = t.raw_column("mu");
    const auto       &P  = t.raw_column("P");
    const std::size_t n  = x.size();
    std::vector<double> g_err(n), mu_err(n, 0.);
    const bool          have_g_err = t.has("g_err") && [&] {
      for (const double e : t.raw_column("g_err"))
        if (e > 0)
          return true;
      return false;
    }();
    for (std::size_t i = 0; i < n; ++i)
      g_err[i] = have_g_err ? t.raw_column("g_err")[i] : fit.relative_fluidity_error * std::abs(g[i]);
    if (t.has("mu_err"))
      mu_err = t.raw_column("mu_err");
    std::vector<bool> defined(n);
    for (std::size_t i = 0; i < n; ++i)
      defined[i] = std::isfinite(g[i]) && std::isfinite(mu[i]) && std::isfinite(P[i]) &&
                   std::isfinite(g_err[i]) && std::isfinite(mu_err[i]);
    std::vector<bool> moved(n, true);
    const std::string disp = t.first_present({"displacement", "mean_displacement"});
    if (!disp.empty())
      for (std::size_t i = 0; i < n; ++i)
        {
          const double m = t.raw_column(disp)[i]; // in mean diameters
          moved[i]       = m >= fit.minimum_displacement;
          defined[i]     = defined[i] && std::isfinite(m);
        }

    fem::Rheology rh = scene.rheology;
    rh.d             = scene.material.grain_diameter;
    rh.rho_s         = scene.material.grain_density;
    const double d   = rh.d;

    struct Bin
    {
      std::size_t i;
      double      xi_over_d, sigma_ln, excess;
    };
    std::vector<Bin> bins;
    unsigned int n_edge = 0, n_noisy = 0, n_sign = 0, n_at_yield = 0, n_still = 0,
                 n_undefined = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        if (i == 0 || i + 1 == n)
          {
            ++n_edge; // no centred second difference
            continue;
          }
        if (!defined[i - 1] || !defined[i] || !defined[i + 1])
          {
            ++n_undefined;
            continue;
          }
        if (!moved[i])
          {
            ++n_still;
            continue;
          }
        // three-point weights of g'' and g' on the non-uniform bins
        const double h1 = x[i] - x[i - 1], h2 = x[i + 1] - x[i];
        double       w[3] = {2. / (h1 * (h1 + h2)), -2. / (h1 * h2), 2. / (h2 * (h1 + h2))};
        if (axisymmetric)
          {
            const double c = 1. / (x[i] * h1 * h2 * (h1 + h2));
            w[0] += -h2 * h2 * c;
            w[1] += (h2 * h2 - h1 * h1) * c;
            w[2] += h1 * h1 * c;
          }
        double lap = 0, var_lap = 0;
        for (int k = 0; k < 3; ++k)
          {
            lap += w[k] * g[i - 1 + k];
            var_lap += std::pow(w[k] * g_err[i - 1 + k], 2);
          }
        const auto   gl      = rh.local_fluidity(mu[i], P[i]);
        const double excess  = g[i] - gl.value;
        const double var_exc = g_err[i] * g_err[i] + std::pow(gl.derivative * mu_err[i], 2);
        if (std::abs(mu[i] - rh.mu_s) < 1e-12)
          {
            ++n_at_yield;
            continue;
          }
        if (std::abs(lap) < fit.signal_to_noise * std::sqrt(var_lap) ||
            std::abs(excess) < fit.signal_to_noise * std::sqrt(var_exc))
          {
            ++n_noisy;
            continue;
          }
        if (excess * lap <= 0)
          {
            ++n_sign;
            continue;
          }
        const double xi = std::sqrt(excess / lap);
        bins.push_back({i, xi / d,
                        0.5 * std::sqrt(var_exc / (excess * excess) + var_lap / (lap * lap)),
                        std::abs(mu[i] - rh.mu_s) / rh.mu_s});
      }
    if (bins.size() < 3)
      throw core::InputError(fit.data_file + ": only " + std::to_string(bins.size()) +
                             " bins give a well-conditioned xi^2 = (g - g_loc)/lap g (need 3; " +
                             std::to_string(n_noisy) + " below Fit/Signal to noise, " +
                             std::to_string(n_sign) + " with (g - g_loc)/lap g <= 0, " +
                             std::to_string(n_edge) + " at the ends, " +
                             std::to_string(n_still) + " moved too little, " +
                             std::to_string(n_undefined) + " next to a bin without g, mu or P)");

    std::vector<std::string> names = fit.parameters;
    if (names.empty())
      names = {"Nonlocal amplitude", "Cooperativity exponent"};
    bool fit_A = false, fit_nu = false;
    for (const auto &nm : names)
      {
        if (nm == "Nonlocal amplitude")
          fit_A = true;
        else if (nm == "Cooperativity exponent")
          fit_nu = true;
        else
          throw core::InputError(fit.parameters_entry() + ": '" + nm +
                                 "' names no parameter of the xi power law (Nonlocal "
                                 "amplitude, Cooperativity exponent)");
      }
    LeastSquaresProblem problem;
    if (fit_A)
      {
        problem.names.push_back("Nonlocal amplitude");
        problem.start.push_back(rh.A);
        problem.log_scale.push_back(true);
        problem.lower.push_back(1e-6);
        problem.upper.push_back(1e6);
      }
    if (fit_nu)
      {
        problem.names.push_back("Cooperativity exponent");
        problem.start.push_back(rh.nu);
        problem.log_scale.push_back(false);
        problem.lower.push_back(-5.);
        problem.upper.push_back(5.);
      }
    problem.n_residuals = bins.size();
    auto model = [&](const double A, const double nu, const Bin &b) {
      return A * std::pow(b.excess * rh.mu_s, -nu);
    };
    problem.residuals = [&](const std::vector<double> &p, std::vector<double> &r) {
      const double A  = fit_A ? p[0] : rh.A;
      const double nu = fit_nu ? p[fit_A ? 1 : 0] : rh.nu;
      for (std::size_t k = 0; k < bins.size(); ++k)
        r[k] = std::log(model(A, nu, bins[k]) / bins[k].xi_over_d) / bins[k].sigma_ln;
      return true;
    };
    const LeastSquaresResult ls = solve_least_squares(
      problem, fit.data_file + " (" + std::to_string(bins.size()) + " well-conditioned bins)");
    if (!ls.converged)
      throw core::SolveError(fit.prm_file + ": Fit: the xi power-law fit did not converge (" +
                             ls.status + "); no output written");
    const double A  = fit_A ? ls.values[0] : rh.A;
    const double nu = fit_nu ? ls.values[fit_A ? 1 : 0] : rh.nu;

    FitOutcome out;
    out.fits.push_back(ls);
    if (fit_A)
      out.fitted_entries["Rheology/Nonlocal amplitude"] = A;
    // the solver takes 0 < nu <= 2 (Rheology/Cooperativity exponent); a
    // power law outside it (xi growing with |mu - mu_s| in noisy fields)
    // is reported, but parameters.prm keeps the scene's exponent
    const bool nu_in_model_range = nu > 0 && nu <= 2;
    if (fit_nu && nu_in_model_range)
      out.fitted_entries["Rheology/Cooperativity exponent"] = nu;
    else if (fit_nu)
      {
        out.extra["parameters_prm"] = "the fitted exponent " + std::to_string(nu) +
                                      " is outside the model's range (0, 2]: parameters.prm "
                                      "keeps the scene's Cooperativity exponent";
        std::cerr << "granulo: warning: " << fit.data_file << ": the fitted exponent nu = " << nu
                  << " is outside (0, 2]; parameters.prm keeps the scene's value" << std::endl;
      }
    double xmin = 1e300, xmax = 0;
    for (const auto &b : bins)
      {
        const double m = model(A, nu, b);
        out.points.push_back({"xi_over_d", b.excess, b.xi_over_d, b.xi_over_d * b.sigma_ln, m,
                              std::log(m / b.xi_over_d), true});
        xmin = std::min(xmin, b.excess);
        xmax = std::max(xmax, b.excess);
      }
    for (int k = 0; k <= 100; ++k)
      {
        const double e = xmin / 2 * std::pow(4 * xmax / xmin, k / 100.);
        out.curve.emplace_back("xi_over_d", e, A * std::pow(e * rh.mu_s, -nu));
      }
    out.panels.push_back({"xi_over_d", "|mu - mu_s| / mu_s", "xi / d", "ln(model / data)", true, true});
    // prefactor c of xi/d = c (|mu - mu_s|/mu_s)^-nu: ln c = ln A - nu ln mu_s
    const double        c = A * std::pow(rh.mu_s, -nu);
    std::vector<double> grad;
    if (fit_A)
      grad.push_back(1.);
    if (fit_nu)
      grad.push_back(-std::log(rh.mu_s));
    const auto c_ci = derived_interval(ls, c, grad, true);
    out.extra["type"]      = "dem fields";
    out.extra["data_file"] = fit.data_file;
    out.extra["power_law"] = {
      {"form", "xi/d = prefactor (|mu - mu_s|/mu_s)^-exponent"},
      {"exponent", {{"value", nu}, {"ci95", fit_nu ? nlohmann::json{ls.parameters.back().ci95_low,
                                                                    ls.parameters.back().ci95_high} :
                                                     nlohmann::json{nu, nu}}}},
      {"prefactor", {{"value", c}, {"ci95", {c_ci.first, c_ci.second}}}},
      {"thesis", "nu = 0.49 +- 0.07, xi/d = 3.2 +- 0.4"}};
    out.extra["well_conditioned"] = {
      {"rule", "interior bin (centred 3-point lap g), grains moved >= Minimum displacement, "
               "|lap g| and |g - g_loc| both >= Signal to noise x their standard errors "
               "(from g_err, mu_err; g_err = Relative fluidity error x g without that column), "
               "and (g - g_loc)/lap g > 0"},
      {"bins_in_file", n}, {"used", bins.size()}, {"ends", n_edge},
      {"below_signal_to_noise", n_noisy}, {"negative_xi_squared", n_sign},
      {"at_yield", n_at_yield}, {"moved_too_little", n_still},
      {"undefined_g_mu_or_P_in_stencil", n_undefined}};
    out.extra["misfit_definition"] = "sum of (ln(xi_model/xi_data) / sigma_ln xi)^2, "
                                     "sigma_ln xi = 0.5 sqrt((s_exc/exc)^2 + (s_lap/lap)^2)";
    std::ostringstream title;
    title << "xi from DEM fields: xi/d = " << c << " (|mu - mu_s|/mu_s)^-" << nu << ", A = " << A
          << " (" << bins.size() << " bins)";
    out.title = title.str();
    return out;
  }
} // namespace granulo::fit
