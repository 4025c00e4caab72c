// Type = profile: the cooperativity amplitude A (and, when listed, the
// exponent, mu_s or the local-law parameters) fitted to a measured velocity
// profile with the steady solver of the scene as the forward model: the 1D
// solver, or the 2D one along a radial line of its solution (Fit/Profile).

#include <granulo/core/input_error.h>
#include <granulo/fem/output_files.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fit/fits.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <iomanip>
#include <sstream>

namespace granulo::fit
{
  namespace
  {
    /// A rheology entry a profile fit may adjust.
    struct ModelParameter
    {
      const char *name;
      double fem::Rheology::*field;
      bool                   log_scale;
      double                 lower, upper;
    };

    const ModelParameter model_parameters[] = {
      {"Nonlocal amplitude", &fem::Rheology::A, true, 1e-3, 1e2},
      {"Cooperativity exponent", &fem::Rheology::nu, false, 0.05, 2.},
      {"mu_s", &fem::Rheology::mu_s, false, 1e-3, 5.},
      {"b", &fem::Rheology::b, true, 1e-4, 1e3},
      {"mu_2", &fem::Rheology::mu_2, false, 1e-3, 10.},
      {"I_0", &fem::Rheology::I_0, true, 1e-5, 1e2}};

    bool applies(const ModelParameter &m, const fem::Rheology &r)
    {
      const std::string n = m.name;
      if ((n == "Nonlocal amplitude" || n == "Cooperativity exponent") &&
          r.model != fem::Rheology::Model::nonlocal)
        return false;
      if (n == "b")
        return r.law == fem::Rheology::Law::linear;
      if (n == "mu_2" || n == "I_0")
        return r.law == fem::Rheology::Law::jop;
      return true;
    }

    /// Where the data lie in the solution: 1D the whole gap; 2D the radial
    /// line z = const that Fit/Profile names.
    template <int dim>
    struct ProfileLine
    {
      std::string name; ///< surface, bottom, mid-height (2D)
      double      z = 0;

      dealii::Point<dim> at(const double x) const
      {
        dealii::Point<dim> p;
        p[0] = x;
        if constexpr (dim == 2)
          p[1] = z;
        return p;
      }
      /// "" (1D) or ", along the bottom line z = 0.002 m"
      std::string description() const
      {
        if (dim == 1)
          return "";
        std::ostringstream s;
        s << std::setprecision(6) << " along the " << name << " line z = " << z << " m";
        return s.str();
      }
    };

    template <int dim>
    ProfileLine<dim> profile_line(const fem::ProblemParameters &scene, const FitParameters &fit)
    {
      ProfileLine<dim> line;
      if constexpr (dim == 2)
        switch (fit.profile_line)
          {
            case FitParameters::ProfileLine::bottom:
              line = {"bottom", fem::output_files::bottom_profile_height(scene)};
              break;
            case FitParameters::ProfileLine::mid_height:
              line = {"mid-height", fem::output_files::mid_height_profile_height(scene)};
              break;
            case FitParameters::ProfileLine::surface:
            default:
              line = {"surface", scene.geometry.height};
          }
      return line;
    }

    template <int dim>
    FitOutcome fit_profile_with(const fem::ProblemParameters              &scene,
                                const FitParameters                       &fit,
                                const std::vector<const ModelParameter *> &chosen)
    {
      const VelocityData     data = read_velocity_profile(fit, scene);
      const ProfileLine<dim> line = profile_line<dim>(scene, fit);
      std::vector<std::size_t> fitted;
      double                   vmin = data.v_max;
      for (std::size_t i = 0; i < data.x.size(); ++i)
        if (data.used[i])
          {
            fitted.push_back(i);
            vmin = std::min(vmin, std::abs(data.v[i]));
          }
      const bool log_misfit =
        fit.misfit == FitParameters::Misfit::log_velocity ||
        (fit.misfit == FitParameters::Misfit::automatic && data.v_max > 10. * vmin);

      // weights: sigma of ln v is err / |v| (relative errors); without errors
      // every point has the same weight (the same relative error in ln v,
      // the largest speed as the error scale in v)
      std::vector<double> sigma(data.x.size());
      for (std::size_t i = 0; i < data.x.size(); ++i)
        sigma[i] = data.has_errors ? (log_misfit ? data.err[i] / std::abs(data.v[i]) : data.err[i]) :
                                     (log_misfit ? 1. : data.v_max);
      auto residual = [&](const std::size_t i, const double v_model) {
        if (log_misfit)
          return std::log(std::max(v_model * data.sign, 1e-300) / std::abs(data.v[i])) / sigma[i];
        return (v_model - data.v[i]) / sigma[i];
      };

      fem::ProblemParameters base = scene;
      base.solver.verbose         = false;
      unsigned int forward_solves = 0, warm_starts = 0, newton_iterations = 0;
      double       solve_time     = 0;
      auto with_values = [&](const std::vector<double> &p) {
        fem::Rheology r = base.rheology;
        for (std::size_t k = 0; k < chosen.size(); ++k)
          r.*(chosen[k]->field) = p[k];
        return r;
      };
      // One solver for every evaluation: mesh, dofs and sparsity are made
      // once, each solve after the first changes the rheology only. With
      // Warm start, an evaluation within a relative step of 1e-3 of the best
      // parameters so far (a finite-difference Jacobian column, or a short
      // Levenberg-Marquardt step near the optimum) starts from the solution
      // there: 1-2 Newton iterations instead of the ~7 shooting evaluations
      // and 2 Newton iterations of the solver's own start. Longer steps start
      // from the solver's own start: Newton from a neighbouring solution
      // needs 4-7 iterations at a 1-5 % change of A, and at small A (steep
      // creeping tails) it fails for any real step (bench/fit/README.md).
      // 2D: the solver's own start is Newton with continuation in A from
      // its initial guess (29 iterations on the coarse split-bottom cell of
      // prm/fit-split-bottom-xi.prm), and Newton from the best solution so
      // far converges for the steps Levenberg-Marquardt takes there: every
      // evaluation is warm-started (at most 10 iterations, then the own
      // start). That fit: 18 forward solves, 67 Newton iterations, 3.5 s CPU;
      // warm starts only within 1e-3: 99 iterations, 5.5 s; no warm start:
      // 330 iterations, 18.4 s (the same A to 1e-12).
      constexpr double warm_start_step =
        dim == 1 ? 1e-3 : std::numeric_limits<double>::infinity();
      constexpr unsigned int warm_start_iterations = dim == 1 ? 4 : 10;
      fem::SteadySolver<dim> solver(base);
      solver.setup();
      // the model on the profile line at data point i
      auto model_at = [&](const std::size_t i) { return solver.point_values(line.at(data.x[i])); };
      if constexpr (dim == 2)
        // every point on the line must lie in the mesh (a mesh file's cell
        // need not hold every radius at every height)
        for (std::size_t i = 0; i < data.x.size(); ++i)
          try
            {
              model_at(i);
            }
          catch (const dealii::ExceptionBase &)
            {
              std::ostringstream s;
              s << std::setprecision(10) << data.where[i] << ": " << data.position_name << " = "
                << data.x[i] << " at z = " << line.z << " m (Fit/Profile = " << line.name
                << ") lies outside the mesh";
              throw core::InputError(s.str());
            }
      bool                   have_solution = false;
      dealii::Vector<double> best_solution;
      std::vector<double>    best_values;
      double                 best_misfit = std::numeric_limits<double>::infinity();
      auto near_best = [&](const std::vector<double> &p) {
        for (std::size_t k = 0; k < p.size(); ++k)
          if (std::abs(p[k] - best_values[k]) > warm_start_step * std::abs(best_values[k]))
            return false;
        return true;
      };
      // the last forward solve, for the progress log
      struct LastSolve
      {
        bool        solved = false; ///< a forward solve was run
        bool        warm_tried = false, warm = false, converged = false;
        unsigned    iterations = 0;
        double      wall_time_s = 0;
        std::string note; ///< why not solved, or why it failed
      } last;
      auto forward = [&](const std::vector<double> &p) {
        ++forward_solves;
        const bool warm = fit.warm_start && have_solution && near_best(p);
        if (warm)
          solver.solution_vector() = best_solution;
        last            = LastSolve();
        last.solved     = true;
        last.warm_tried = warm;
        const fem::SolveReport report =
          solver.resolve(with_values(p),
                         warm ? fem::SteadySolver<dim>::Start::current_solution :
                                fem::SteadySolver<dim>::Start::configured,
                         warm_start_iterations);
        warm_starts += report.warm_start;
        newton_iterations += report.iterations;
        solve_time += report.wall_time_s;
        last.warm        = report.warm_start;
        last.converged   = report.converged;
        last.iterations  = report.iterations;
        last.wall_time_s = report.wall_time_s;
        if (!report.converged)
          last.note = report.failure_reason;
        return report.converged;
      };

      LeastSquaresProblem problem;
      for (const auto *m : chosen)
        {
          problem.names.push_back(m->name);
          problem.start.push_back(std::clamp(scene.rheology.*(m->field), m->lower, m->upper));
          problem.log_scale.push_back(m->log_scale);
          problem.lower.push_back(m->lower);
          problem.upper.push_back(m->upper);
        }
      problem.n_residuals     = fitted.size();
      problem.max_evaluations = fit.max_forward_solves;
      // Every step at most one e-fold of A (or |start| of a linear
      // parameter): MINPACK's own first trust radius let the Gauss-Newton
      // step of the 2D thesis cell go from A = 0.48 to the bound 1e-3 (a
      // failed forward solve of 200 Newton iterations, 83 s) before
      // shortening it, and its radius doubles after each step that goes as
      // predicted, so a later step could do the same.
      problem.step_bound = 1.;
      // Converged when a Gauss-Newton step moves every parameter by less
      // than 5 % of its standard error (the optimum is then within about
      // 3 % of it): in the 2D thesis cell (rms ln misfit ~2.4, the data are
      // not of the model's shape) Levenberg-Marquardt alternated about
      // A = 0.119 with a rate of about -0.85, in steps of 1-6 % of A
      // (0.02-0.12 standard errors of ln A, 0.46), the misfit falling by
      // 1e-5 relative per step, until the budget of 40 solves was spent
      // (P = 10 kPa, d_L/d_S = 2, validation/thesis-table-4.1); now it
      // stops after 29 at A = 0.118 (0.047 .. 0.295).
      problem.step_tolerance_in_standard_errors = 0.05;
      // the parameters of the solver's current solution (empty: failed)
      std::vector<double> solved_values;
      problem.residuals = [&](const std::vector<double> &p, std::vector<double> &r) {
        solved_values.clear();
        last = LastSolve();
        const auto rh = with_values(p);
        if (rh.law == fem::Rheology::Law::jop && rh.mu_2 <= rh.mu_s)
          {
            last.note = "not solved: mu_2 <= mu_s";
            return false;
          }
        try
          {
            if (!forward(p))
              return false;
          }
        catch (const std::exception &e)
          {
            last.converged = false;
            last.note      = std::string("the solve threw: ") + e.what();
            return false;
          }
        double misfit = 0;
        for (std::size_t k = 0; k < fitted.size(); ++k)
          {
            r[k] = residual(fitted[k], model_at(fitted[k]).velocity);
            misfit += r[k] * r[k];
          }
        if (!std::isfinite(misfit))
          return false;
        solved_values = p;
        if (misfit < best_misfit)
          {
            best_misfit   = misfit;
            best_solution = solver.solution_vector();
            best_values   = p;
            have_solution = true;
          }
        return true;
      };

      // The progress log on stderr: one line per evaluation (a long 2D fit
      // must show its progress, and a failed one which values it visited),
      // each line written at once (cerr is unbuffered).
      double logged_best = std::numeric_limits<double>::infinity();
      problem.on_evaluation = [&](const EvaluationRecord &e) {
        std::ostringstream s;
        if (e.number == 1)
          s << "granulo fit: profile fit of " << data.file << ", " << fitted.size()
            << " points" << line.description() << ", " << solver.n_dofs()
            << " unknowns; one line per forward solve: evaluation (why), parameters, "
               "start, Newton iterations, misfit (sum of squared residuals), wall time\n";
        s << "granulo fit: evaluation " << e.number << " (" << e.purpose << "):";
        for (std::size_t k = 0; k < chosen.size(); ++k)
          s << (k ? "," : "") << ' ' << chosen[k]->name << " = " << std::setprecision(9)
            << e.values[k];
        s << std::setprecision(4) << "; ";
        if (!last.solved)
          s << (last.note.empty() ? std::string("not solved") : last.note);
        else
          {
            s << (!last.warm_tried ? "own start" :
                  last.warm        ? "warm start" :
                                     "warm start failed (its iterations not counted), then own start");
            s << "; " << (last.converged ? "converged" : "NOT converged") << ", "
              << last.iterations << " Newton iterations";
            if (!last.converged && !last.note.empty())
              s << " (" << last.note << ")";
            s << "; ";
            if (e.ok)
              {
                s << "misfit " << std::setprecision(6) << e.misfit;
                if (e.misfit < logged_best)
                  s << " (best so far)";
                logged_best = std::min(logged_best, e.misfit);
              }
            else
              s << "no misfit";
            s << "; " << std::setprecision(3) << last.wall_time_s << " s";
          }
        s << '\n';
        std::cerr << s.str() << std::flush;
      };

      const LeastSquaresResult ls =
        solve_least_squares(problem, data.file + " (" + std::to_string(data.x.size()) +
                                       " points, " + std::to_string(fitted.size()) + " fitted)");
      if (!ls.converged)
        throw core::SolveError(fit.prm_file + ": Fit: the profile fit did not converge (" +
                               ls.status + ") after " + std::to_string(forward_solves) +
                               " forward solves (each on a line of the log above); no output "
                               "written");

      // the fitted model everywhere
      fem::ProblemParameters best = base;
      best.rheology               = with_values(ls.values);
      if (solved_values != ls.values)
        {
          const bool ok = forward(ls.values);
          std::ostringstream s;
          s << "granulo fit: forward solve " << forward_solves << " (at the fitted values): "
            << (ok ? "converged" : "NOT converged") << ", " << last.iterations
            << " Newton iterations; " << std::setprecision(3) << last.wall_time_s << " s\n";
          std::cerr << s.str() << std::flush;
          if (!ok)
            throw core::SolveError(fit.prm_file + ": Fit: the solve at the fitted values failed");
        }

      FitOutcome out;
      out.fits.push_back(ls);
      out.forward_solves = forward_solves;
      const std::string q = data.velocity_name;
      for (std::size_t i = 0; i < data.x.size(); ++i)
        {
          const double vm = model_at(i).velocity;
          out.points.push_back({q, data.x[i], data.v[i], data.err[i], vm,
                                log_misfit ? std::log(std::max(vm * data.sign, 1e-300) /
                                                      std::max(std::abs(data.v[i]), 1e-300)) :
                                             vm - data.v[i],
                                data.used[i]});
        }
      // the curve: 1D at the profile points; 2D on the line at the radii of
      // the top profile, as granulo solve's profile files
      for (const auto &pv : solver.profile())
        if constexpr (dim == 1)
          out.curve.emplace_back(q, pv.coordinate, pv.velocity);
        else
          try
            {
              const auto &g = scene.geometry;
              const double r = std::clamp(pv.coordinate, g.inner_radius, g.outer_radius);
              out.curve.emplace_back(q, r, solver.point_values(line.at(r)).velocity);
            }
          catch (const dealii::ExceptionBase &)
            {}
      out.panels.push_back({q, data.position_name + " [m]", q + " [m/s]",
                            log_misfit ? "ln(model / data)" : "model - data [m/s]",
                            false, log_misfit});
      for (std::size_t k = 0; k < chosen.size(); ++k)
        out.fitted_entries[std::string("Rheology/") + chosen[k]->name] = ls.values[k];

      // xi/d at mu = 1.1 mu_s: xi/d = A (0.1 mu_s)^-nu, interval by the delta
      // method in ln(xi/d) = ln A - nu ln(0.1 mu_s)
      const auto  &rh  = best.rheology;
      const double xid = rh.A * std::pow(0.1 * rh.mu_s, -rh.nu);
      std::vector<double> grad(chosen.size(), 0.);
      for (std::size_t k = 0; k < chosen.size(); ++k)
        {
          const std::string n = chosen[k]->name;
          if (n == "Nonlocal amplitude")
            grad[k] = 1.;
          else if (n == "Cooperativity exponent")
            grad[k] = -std::log(0.1 * rh.mu_s);
          else if (n == "mu_s")
            grad[k] = -rh.nu / rh.mu_s;
        }
      const auto xid_ci = derived_interval(ls, xid, grad, true);
      out.extra["xi_over_d_at_1.1_mu_s"] = {{"value", xid}, {"ci95", {xid_ci.first, xid_ci.second}},
                                            {"definition", "xi/d = A |mu - mu_s|^-nu at mu = 1.1 mu_s"}};
      out.extra["type"]     = "profile";
      out.extra["data_file"] = data.file;
      out.extra["misfit_definition"] =
        log_misfit ? (data.has_errors ?
                        "sum of (ln(v_model/v_data) / (err/|v_data|))^2: ln v, weighted by the relative errors" :
                        "sum of ln(v_model/v_data)^2: ln v, equal weights (the same relative error everywhere)") :
                     (data.has_errors ? "sum of ((v_model - v_data)/err)^2" :
                                        "sum of ((v_model - v_data)/v_max)^2");
      out.extra["points_in_file"]          = data.x.size() + data.n_missing;
      out.extra["left_out_below_velocity_floor"] = data.n_below_floor;
      out.extra["left_out_small_displacement"]   = data.n_small_displacement;
      out.extra["left_out_missing_values"]       = data.n_missing;
      out.extra["start"]                   = nlohmann::json::object();
      for (std::size_t k = 0; k < chosen.size(); ++k)
        out.extra["start"][chosen[k]->name] = problem.start[k];
      out.extra["forward_model"] =
        "granulo " + std::to_string(dim) + "D steady solver (" + best.rheology.model_name() + ", " +
        best.rheology.law_name() + " law, " + std::to_string(solver.n_cells()) + " cells, " +
        std::to_string(solver.n_dofs()) + " unknowns)" + line.description() +
        ", one solver for every evaluation" +
        (!fit.warm_start ? std::string(", each from its own start") :
         dim == 1        ? std::string(", warm-started from the solution at the best parameters so "
                                       "far within a relative step of 1e-3, else from its own start") :
                           std::string(", warm-started from the solution at the best parameters so "
                                       "far (Newton, at most 10 iterations), else from its own start"));
      if constexpr (dim == 2)
        out.extra["profile"] = {{"line", line.name}, {"z", line.z},
                                {"entry", "Fit/Profile"}};
      out.extra["forward_solve_statistics"] = {{"warm_starts", warm_starts},
                                               {"newton_iterations", newton_iterations},
                                               {"solve_time_s", solve_time}};
      out.extra["torques_at_fit"] = solver.wall_loads();
      std::ostringstream title;
      title << "profile fit: ";
      for (const auto &p : ls.parameters)
        title << p.name << " = " << p.value << " [" << p.ci95_low << ", " << p.ci95_high << "]  ";
      title << " xi/d(1.1 mu_s) = " << xid;
      if constexpr (dim == 2)
        title << "  (2D, " << line.name << ", z = " << line.z << " m)";
      out.title = title.str();
      return out;
    }
  } // namespace

  FitOutcome fit_profile(const fem::ProblemParameters &scene, const FitParameters &fit)
  {
    if (scene.dimension == 1 && fit.profile_line != FitParameters::ProfileLine::surface)
      throw core::InputError(fit.prm_file + ": Fit/Profile: a 1D scene has one profile (the "
                             "whole gap); bottom and mid-height name lines of a 2D scene "
                             "(leave the default)");
    if (scene.dimension == 2 && scene.mesh_refinement.adaptive())
      throw core::InputError(fit.prm_file + ": Mesh refinement/Type: a profile fit solves "
                             "every evaluation on one mesh (set fixed)");
    if (scene.dimension == 2 && scene.parallel.always_distributed)
      throw core::InputError(fit.prm_file + ": Parallel/Distributed mesh: a profile fit runs "
                             "the serial 2D solver in one process (set auto)");
    // which parameters
    std::vector<const ModelParameter *> chosen;
    const std::vector<std::string>      names =
      fit.parameters.empty() ? std::vector<std::string>{"Nonlocal amplitude"} : fit.parameters;
    for (const auto &n : names)
      {
        const ModelParameter *m = nullptr;
        for (const auto &c : model_parameters)
          if (n == c.name && applies(c, scene.rheology))
            m = &c;
        if (!m)
          {
            std::string list;
            for (const auto &c : model_parameters)
              if (applies(c, scene.rheology))
                list += (list.empty() ? "" : ", ") + std::string(c.name);
            throw core::InputError(fit.parameters_entry() + ": '" + n +
                                   "' names no parameter of the " +
                                   scene.rheology.model_name() + " " +
                                   scene.rheology.law_name() + " profile model (" + list + ")");
          }
        chosen.push_back(m);
      }
    return scene.dimension == 1 ? fit_profile_with<1>(scene, fit, chosen) :
                                  fit_profile_with<2>(scene, fit, chosen);
  }
} // namespace granulo::fit
