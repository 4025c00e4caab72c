// granulo compare: the local and the non-local model on the same scene,
// with a report of where and by how much the local model under-predicts the
// creeping tail. This file: the parameters, the pieces both reports share
// and the 1D report; the 2D report is compare_2d.cc.

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fem/commands.h>
#include <granulo/fit/fits.h>

#include "compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace granulo::fit::compare
{
  std::string fmt(const double v, const int digits)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
  }

  template <int dim>
  ModelRun<dim>::ModelRun() = default;
  template <int dim>
  ModelRun<dim>::ModelRun(ModelRun &&) noexcept = default;
  template <int dim>
  ModelRun<dim>::~ModelRun() = default;

  template <int dim>
  ModelRun<dim> run_model(fem::ProblemParameters p, const fem::Rheology::Model model,
                          const std::string &prm_file)
  {
    p.rheology.model = model;
    p.solver.verbose = false;
    ModelRun<dim> r;
    r.solver = std::make_unique<fem::SteadySolver<dim>>(p);
    r.solver->setup();
    r.report = r.solver->solve();
    if (!r.report.converged)
      throw core::SolveError(prm_file + ": the " + p.rheology.model_name() +
                             " solve failed: " + r.report.failure_reason +
                             "; no output written");
    return r;
  }

  template struct ModelRun<1>;
  template struct ModelRun<2>;
  template ModelRun<1> run_model<1>(fem::ProblemParameters, fem::Rheology::Model,
                                    const std::string &);
  template ModelRun<2> run_model<2>(fem::ProblemParameters, fem::Rheology::Model,
                                    const std::string &);

  VelocityData read_data(const Settings &s, const fem::ProblemParameters &scene)
  {
    if (s.data_entry.empty())
      return {};
    FitParameters f = s.data_reading;
    namespace fs    = std::filesystem;
    const fs::path p(s.data_entry);
    f.data_file = p.is_absolute() ? p.string() :
                                    (fs::path(s.prm_file).parent_path() / p).lexically_normal().string();
    return read_velocity_profile(f, scene);
  }

  nlohmann::json band_fit(const std::vector<double> &dist, const std::vector<double> &u,
                          const std::vector<bool> &used, const double u_wall,
                          const double lambda_start, const double grain_diameter,
                          const std::string &context)
  {
    std::vector<double> none(u.size(), 0.);
    nlohmann::json      b;
    try
      {
        const auto r = fit_exponential_band(dist, u, none, used, u_wall, 0., lambda_start, 0.25,
                                            context);
        double ss = 0;
        unsigned int n = 0;
        for (std::size_t i = 0; i < u.size(); ++i)
          if (used[i] && u[i] > 0)
            {
              ss += std::pow(std::log(u_wall * std::exp(-dist[i] / r.lambda) / u[i]), 2);
              ++n;
            }
        b = {{"lambda", r.lambda}, {"ci95", {r.ci95_low, r.ci95_high}},
             {"lambda_over_d", r.lambda / grain_diameter},
             {"points", r.n_used}, {"holds_from_distance", r.x_first},
             {"holds_to_distance", r.x_holds}, // NaN (null in the file): holds nowhere
             {"holds_points", r.n_holds},
             {"rms_ln_misfit", std::sqrt(ss / std::max(n, 1u))}};
      }
    catch (const std::exception &e)
      {
        b = {{"lambda", nullptr}, {"why", core::one_line(e.what())}};
      }
    return b;
  }
} // namespace granulo::fit::compare

namespace granulo::fit
{
  namespace
  {
    using compare::fmt;

    void declare_compare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("Compare");
      prm.declare_entry("Data file", "", Anything(),
                        "Optional measured profile (r or y, v_theta or v_x, optional "
                        "*_err) drawn with both models and scored against each (rms of "
                        "ln(v_model/v_data)); relative to this file's folder.");
      prm.declare_entry("Profile", "surface", Selection("surface|bottom|mid-height"),
                        "Dimension = 2: the radial line of the solution the data file is "
                        "compared with, as Fit/Profile: surface (z = H, profile.csv), bottom "
                        "(z = min(d, H/2), profile_bottom.csv), mid-height (z = H/2, "
                        "profile_mid_height.csv). Both models are reported on all three.");
      // how the data file is read: the entries of the same names in
      // subsection Fit of granulo fit
      prm.declare_entry("Missing values", "skip at ends", Selection("skip at ends|skip|refuse"),
                        "Data file: rows whose position, speed or speed error is not a "
                        "finite number (nan: granulo dem's bins without grains). skip at "
                        "ends: the leading and trailing such rows are left out, one between "
                        "rows with values is refused; skip: every such row is left out; "
                        "refuse: any such row is refused.");
      prm.declare_entry("Velocity floor", "1e-8", Double(0., 1.),
                        "Data file: points with |v| below this fraction of the largest |v| "
                        "are drawn but not scored.");
      prm.declare_entry("Minimum displacement", "1", Double(0.),
                        "Data file: bins whose grains moved less than this many grain "
                        "diameters (column `displacement`, as granulo dem writes it) are "
                        "drawn but not scored.");
      prm.declare_entry("Band fit floor", "1e-3", Double(0., 1.),
                        "lambda of each model: v = v_wall exp(-distance/lambda) fitted in "
                        "ln v to the points with v/v_wall above this fraction (2D: v_wall = "
                        "Omega R_in, Omega the driving wall's angular velocity, distance "
                        "r - R_in: thesis Eq. 4.1 on every line).");
      prm.declare_entry("Plot floor", "1e-12", Double(0., 1.),
                        "Lower end of the log velocity axis, relative to the wall speed.");
      prm.leave_subsection();
    }

    int run_1d(const compare::Settings &settings, const fem::ProblemParameters &scene,
               dealii::ParameterHandler &prm);

    int run_compare(dealii::ParameterHandler &prm, const std::string &prm_file)
    {
      fem::ProblemParameters scene;
      scene.parse_parameters(prm, prm_file);
      compare::Settings s;
      s.prm_file = prm_file;
      prm.enter_subsection("Compare");
      s.data_entry                 = prm.get("Data file");
      s.band_floor                 = prm.get_double("Band fit floor");
      s.plot_floor                 = prm.get_double("Plot floor");
      FitParameters &data_reading  = s.data_reading; // how the data file is read
      data_reading.prm_file        = prm_file;
      data_reading.section         = "Compare";
      const std::string missing    = prm.get("Missing values");
      data_reading.missing_values  = missing == "skip"   ? FitParameters::MissingValues::skip :
                                     missing == "refuse" ? FitParameters::MissingValues::refuse :
                                                           FitParameters::MissingValues::skip_at_ends;
      data_reading.velocity_floor       = prm.get_double("Velocity floor");
      data_reading.minimum_displacement = prm.get_double("Minimum displacement");
      const std::string line            = prm.get("Profile");
      data_reading.profile_line = line == "bottom"     ? FitParameters::ProfileLine::bottom :
                                  line == "mid-height" ? FitParameters::ProfileLine::mid_height :
                                                         FitParameters::ProfileLine::surface;
      prm.leave_subsection();
      if (scene.dimension == 1 && data_reading.profile_line != FitParameters::ProfileLine::surface)
        throw core::InputError(prm_file + ": Compare/Profile: a 1D scene has one profile (the "
                               "whole gap); bottom and mid-height name lines of a 2D scene "
                               "(leave the default)");
      return scene.dimension == 1 ? run_1d(s, scene, prm) : compare::run_2d(s, scene, prm);
    }

    int run_1d(const compare::Settings &settings, const fem::ProblemParameters &scene,
               dealii::ParameterHandler &prm)
    {
      dealii::Timer      timer;
      const std::string &prm_file   = settings.prm_file;
      const std::string &data_entry = settings.data_entry;
      const double       band_floor = settings.band_floor;
      const double       plot_floor = settings.plot_floor;
      core::StagedOutputDirectory output(scene.output_directory);

      const bool axisymmetric =
        scene.coordinate_system == fem::CoordinateSystem::axisymmetric &&
        scene.geometry.type != fem::GeometryParameters::Type::plane_shear;
      const auto  &geo = scene.geometry;
      const auto  &bc  = scene.boundary;
      const double lo  = axisymmetric ? geo.inner_radius : 0.;
      const double hi  = axisymmetric ? geo.outer_radius : geo.height;
      // velocity relative to the wall at rest far from the band (outer
      // cylinder, bottom plate), and the wall the band sits at
      auto relative = [&](const fem::PointValues &v) {
        return axisymmetric ? std::abs(v.omega - bc.outer_wall_angular_velocity) * v.coordinate :
                              std::abs(v.velocity - bc.bottom_wall_velocity);
      };
      const double band_wall = axisymmetric ? lo : hi;
      const double u_wall =
        axisymmetric ? std::abs(bc.inner_wall_angular_velocity - bc.outer_wall_angular_velocity) * lo :
                       std::abs(bc.top_wall_velocity - bc.bottom_wall_velocity);

      const VelocityData data      = compare::read_data(settings, scene);
      const bool         have_data = !data_entry.empty();

      std::cout << "granulo compare " << prm_file << ": local and non-local model" << std::endl;
      const auto nonlocal = compare::run_model<1>(scene, fem::Rheology::Model::nonlocal, prm_file);
      const auto local    = compare::run_model<1>(scene, fem::Rheology::Model::local, prm_file);

      const auto         prof = nonlocal.solver->profile();
      const std::string  xname = axisymmetric ? "r" : "y";
      std::vector<double> x, u_nl, u_l, dist;
      // the local model is rigid where mu < mu_s: its speed there is only
      // the creep of the yield-stress regularisation
      std::vector<bool> rigid;
      {
        std::ofstream out(output.file("compare.csv"));
        out << std::setprecision(12) << xname
            << ",v_nonlocal,v_local,g_nonlocal,g_local,mu_nonlocal,mu_local,local_rigid\n";
        for (const auto &pn : prof)
          {
            const auto pl = local.solver->point_values(dealii::Point<1>(pn.coordinate));
            x.push_back(pn.coordinate);
            u_nl.push_back(relative(pn));
            u_l.push_back(relative(pl));
            dist.push_back(std::abs(pn.coordinate - band_wall));
            rigid.push_back(pl.mu < scene.rheology.mu_s);
            out << pn.coordinate << ',' << u_nl.back() << ',' << u_l.back() << ',' << pn.g
                << ',' << pl.g << ',' << pn.mu << ',' << pl.mu << ',' << int(rigid.back()) << '\n';
          }
      }

      // lambda of each model
      nlohmann::json j;
      auto band_of = [&](const std::vector<double> &u, const std::string &name) {
        std::vector<bool> used(u.size());
        for (std::size_t i = 0; i < u.size(); ++i)
          used[i] = u[i] >= band_floor * u_wall && !(&u == &u_l && rigid[i]);
        return compare::band_fit(dist, u, used, u_wall, 0.1 * (hi - lo),
                                 scene.material.grain_diameter, prm_file + " (" + name + ")");
      };
      j["lambda"]["nonlocal"] = band_of(u_nl, "non-local");
      j["lambda"]["local"]    = band_of(u_l, "local");
      j["lambda"]["definition"] =
        "v = v_wall exp(-distance/lambda) fitted in ln v to the points with v/v_wall >= " +
        fmt(band_floor);

      // where the local model under-predicts
      const double tiny = 1e-300;
      double       x_factor2 = std::nan(""), x_yield = std::nan("");
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          const std::size_t k = axisymmetric ? i : x.size() - 1 - i; // walk away from the band
          if (std::isnan(x_factor2) && (rigid[k] || u_l[k] < 0.5 * u_nl[k]))
            x_factor2 = x[k];
          if (std::isnan(x_yield) && rigid[k])
            x_yield = x[k];
        }
      nlohmann::json levels = nlohmann::json::array();
      std::ostringstream table;
      table << "| v_nonlocal / v_wall | " << xname << " [m] | distance / d | v_local / v_wall | "
            << "v_nonlocal / v_local |\n|---|---|---|---|---|\n";
      for (const double level : {1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8})
        for (std::size_t i = 0; i < x.size(); ++i)
          {
            const std::size_t k = axisymmetric ? i : x.size() - 1 - i;
            if (u_nl[k] <= level * u_wall)
              {
                const double ratio = u_nl[k] / std::max(u_l[k], tiny);
                levels.push_back({{"v_nonlocal_over_v_wall", level}, {xname, x[k]},
                                  {"distance_over_d", dist[k] / scene.material.grain_diameter},
                                  {"local_rigid", bool(rigid[k])},
                                  {"v_local_over_v_wall", rigid[k] ? 0. : u_l[k] / u_wall},
                                  {"v_local_regularised_over_v_wall", u_l[k] / u_wall},
                                  {"v_nonlocal_over_v_local",
                                   rigid[k] ? nlohmann::json("infinite") : nlohmann::json(ratio)}});
                table << "| " << fmt(level, 2) << " | " << fmt(x[k], 5) << " | "
                      << fmt(dist[k] / scene.material.grain_diameter, 3) << " | "
                      << (rigid[k] ? "0 (rigid; regularised creep " + fmt(u_l[k] / u_wall, 2) + ")" :
                                     fmt(u_l[k] / u_wall, 3))
                      << " | " << (rigid[k] ? std::string("infinite") : fmt(ratio, 3)) << " |\n";
                break;
              }
          }
      j["tail"] = {{"local_under_predicts_by_2x_from", std::isnan(x_factor2) ? nlohmann::json() : nlohmann::json(x_factor2)},
                   {"local_rigid_from", std::isnan(x_yield) ? nlohmann::json() : nlohmann::json(x_yield)},
                   {"levels", levels}};
      j["torques"]["nonlocal"] = nonlocal.solver->wall_loads();
      j["torques"]["local"]    = local.solver->wall_loads();
      j["torque_units"] = axisymmetric ? "N m per m of height" : "Pa (wall shear stress)";
      j["mu_wall"]["nonlocal"] = nonlocal.solver->point_values(dealii::Point<1>(band_wall)).mu;
      j["mu_wall"]["local"]    = local.solver->point_values(dealii::Point<1>(band_wall)).mu;
      if (axisymmetric)
        j["local_yield_radius"] =
          lo * std::sqrt(j["mu_wall"]["local"].get<double>() / scene.rheology.mu_s);
      j["newton_iterations"] = {{"nonlocal", nonlocal.report.iterations},
                                {"local", local.report.iterations}};
      j["v_wall"] = u_wall;

      nlohmann::json spec = {{"mode", "compare"}, {"x", xname},
                             {"xlabel", xname + " [m]"},
                             {"ylabel", axisymmetric ? "|v_theta - Omega_out r| [m/s]" : "|v_x - V_bottom| [m/s]"},
                             {"floor", plot_floor * u_wall},
                             {"title", "local vs non-local, " + scene.rheology.law_name() + " law"}};
      if (have_data)
        {
          nlohmann::json dx = nlohmann::json::array(), dv = nlohmann::json::array(),
                         de = nlohmann::json::array();
          double ss_nl = 0, ss_l = 0;
          unsigned int m = 0;
          for (std::size_t i = 0; i < data.x.size(); ++i)
            {
              dx.push_back(data.x[i]);
              dv.push_back(data.v[i]);
              de.push_back(data.err[i]);
              if (!data.used[i])
                continue;
              const dealii::Point<1> p(data.x[i]);
              const double vn = nonlocal.solver->point_values(p).velocity;
              const double vl = local.solver->point_values(p).velocity;
              ss_nl += std::pow(std::log(std::max(std::abs(vn), tiny) / std::abs(data.v[i])), 2);
              ss_l += std::pow(std::log(std::max(std::abs(vl), tiny) / std::abs(data.v[i])), 2);
              ++m;
            }
          spec["data"] = {{"x", dx}, {"v", dv}, {"error", data.has_errors ? de : nlohmann::json()}};
          j["data"] = {{"file", data.file}, {"points", m},
                       {"rms_ln_misfit", {{"nonlocal", std::sqrt(ss_nl / std::max(m, 1u))},
                                          {"local", std::sqrt(ss_l / std::max(m, 1u))}}}};
        }
      const std::string plot_problem = run_plot_script(output.file(""), spec);
      j["plot"] = plot_problem.empty() ? std::string("compare.png") : "not written: " + plot_problem;
      j["wall_time_s"] = timer.wall_time();
      std::ofstream(output.file("compare.json")) << j.dump(2) << '\n';
      write_solve_parameters(prm, {}, output.file("parameters.prm"));

      std::ostringstream md;
      md << "# Local vs non-local: " << std::filesystem::path(prm_file).filename().string() << "\n\n"
         << "Scene: 1D " << (axisymmetric ? "annular Couette cell" : "plane shear") << ", "
         << xname << " in [" << lo << ", " << hi << "] m, d = " << scene.material.grain_diameter
         << " m, P = " << scene.loading.confining_pressure << " Pa, wall speed " << fmt(u_wall)
         << " m/s; " << scene.rheology.law_name() << " law, mu_s = " << scene.rheology.mu_s
         << ", A = " << scene.rheology.A << ", nu = " << scene.rheology.nu << ".\n\n"
         << "| | non-local | local |\n|---|---|---|\n";
      for (const auto &w : nonlocal.solver->walls())
        md << "| " << (axisymmetric ? "torque" : "wall shear stress") << " on " << w.first << " wall ["
           << j["torque_units"].get<std::string>() << "] | "
           << fmt(j["torques"]["nonlocal"][w.first].get<double>(), 6) << " | "
           << fmt(j["torques"]["local"][w.first].get<double>(), 6) << " |\n";
      md << "| mu at the moving wall | " << fmt(j["mu_wall"]["nonlocal"].get<double>(), 6) << " | "
         << fmt(j["mu_wall"]["local"].get<double>(), 6) << " |\n";
      auto lam = [&](const char *m) {
        const auto &b = j["lambda"][m];
        return b["lambda"].is_null() ? std::string("-") :
                                       fmt(b["lambda"].get<double>() * 1e3) + " mm (" +
                                         fmt(b["lambda_over_d"].get<double>(), 3) + " d)";
      };
      md << "| shear-band width lambda | " << lam("nonlocal") << " | " << lam("local") << " |\n";
      if (have_data)
        md << "| rms ln(v_model/v_data), " << j["data"]["points"].get<unsigned>() << " points | "
           << fmt(j["data"]["rms_ln_misfit"]["nonlocal"].get<double>(), 3) << " | "
           << fmt(j["data"]["rms_ln_misfit"]["local"].get<double>(), 3) << " |\n";
      md << "\n## Creeping tail\n\n";
      if (axisymmetric)
        md << "The local model is rigid beyond its yield radius R_c = R_in sqrt(mu_w/mu_s) = "
           << fmt(j["local_yield_radius"].get<double>(), 5) << " m";
      else
        md << "The local model is rigid where mu < mu_s";
      md << "; the non-local model creeps there. ";
      if (!std::isnan(x_factor2))
        md << "The local model under-predicts the speed by more than a factor 2 from "
           << xname << " = " << fmt(x_factor2, 5) << " m on ("
           << fmt(std::abs(x_factor2 - band_wall) / scene.material.grain_diameter, 3)
           << " d from the moving wall)";
      else
        md << "The local model never falls below half the non-local speed";
      if (!std::isnan(x_yield))
        md << ", and is rigid (mu < mu_s) from " << xname << " = " << fmt(x_yield, 5)
           << " m on, where the non-local speed is " << fmt(u_nl[std::find(x.begin(), x.end(), x_yield) - x.begin()] / u_wall, 3)
           << " v_wall (local speeds there are only the creep of the yield-stress regularisation, "
              "Rheology/Local regularisation = " << fmt(scene.rheology.local_regularisation, 2) << " in I)";
      md << ".\n\n" << table.str()
         << "\nlambda: v = v_wall exp(-distance/lambda) fitted in ln v where v/v_wall >= "
         << fmt(band_floor) << ". Files: compare.csv (both profiles), compare.png, compare.json.\n";
      std::ofstream(output.file("report.md")) << md.str();
      output.commit();
      std::cout << md.str() << "results in " << output.target() << std::endl;
      if (!plot_problem.empty())
        std::cerr << "granulo: warning: compare.png not written (" << plot_problem << ")" << std::endl;
      return 0;
    }
  } // namespace
} // namespace granulo::fit

namespace granulo::fem
{
  // declared with the other finite-element commands in granulo/fem/commands.h
  core::Command make_compare_command()
  {
    core::Command c;
    c.name    = "compare";
    c.summary = "local vs non-local model on the same scene: profiles, torques, lambda, report";
    c.declare_parameters = [](dealii::ParameterHandler &prm) {
      fem::ProblemParameters::declare_parameters(prm);
      fit::declare_compare_parameters(prm);
    };
    c.run = fit::run_compare;
    return c;
  }
} // namespace granulo::fem
