// granulo compare, Dimension = 2: the local and the non-local model on the
// same (r, z) scene, reported along the radial lines of granulo solve's
// profile files (top surface, one grain above the bottom, mid-height).

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/output_files.h>
#include <granulo/fem/steady_solver.h>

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
  namespace
  {
    /// The wall that drives the cell, relative to the outer cylinder: Eq.
    /// 4.1's Omega.
    struct Drive
    {
      std::string wall;
      double      omega; ///< relative to the outer cylinder [rad/s]
    };

    Drive driving_wall(const fem::ProblemParameters &scene, const std::string &prm_file)
    {
      const auto  &bc    = scene.boundary;
      const double out   = bc.outer_wall_angular_velocity;
      const bool   split = scene.geometry.type == fem::GeometryParameters::Type::split_bottom;
      if (bc.inner_wall_angular_velocity != out)
        return {"inner", bc.inner_wall_angular_velocity - out};
      if (bc.rough_bottom && bc.bottom_angular_velocity != out)
        return {split ? "bottom disc" : "bottom", bc.bottom_angular_velocity - out};
      if (split && bc.rough_bottom && bc.outer_ring_angular_velocity != out)
        return {"bottom ring", bc.outer_ring_angular_velocity - out};
      if (bc.top_plate && bc.top_plate_angular_velocity != out)
        return {"top", bc.top_plate_angular_velocity - out};
      throw core::InputError(prm_file + ": Boundary conditions: every wall turns with the outer "
                             "cylinder: there is no flow to compare");
    }

    /// One radial line z = const and both models on it.
    struct Line
    {
      std::string         name, file; ///< surface | bottom | mid-height; solve's CSV
      double              z;
      std::vector<double> r, u_nl, u_l; ///< speeds relative to the outer cylinder
      std::vector<fem::PointValues> nl, l;
      std::vector<bool>   rigid; ///< local model: mu < mu_s
    };
  } // namespace

  int run_2d(const Settings &s, const fem::ProblemParameters &scene, dealii::ParameterHandler &prm)
  {
    dealii::Timer      timer;
    const std::string &prm_file = s.prm_file;
    if (scene.parallel.always_distributed)
      throw core::InputError(prm_file + ": Parallel/Distributed mesh: granulo compare runs the "
                             "serial 2D solver in one process (set auto)");
    const auto  &geo    = scene.geometry;
    const double R_in   = geo.inner_radius;
    const double d      = scene.material.grain_diameter;
    const double om_out = scene.boundary.outer_wall_angular_velocity;
    const Drive  drive  = driving_wall(scene, prm_file);
    const double u_wall = std::abs(drive.omega) * R_in; // Eq. 4.1's Omega R_in
    const VelocityData data      = read_data(s, scene);
    const bool         have_data = !s.data_entry.empty();
    core::StagedOutputDirectory output(scene.output_directory);

    std::cout << "granulo compare " << prm_file << ": local and non-local model, 2D" << std::endl;
    const auto nonlocal = run_model<2>(scene, fem::Rheology::Model::nonlocal, prm_file);
    const auto local    = run_model<2>(scene, fem::Rheology::Model::local, prm_file);

    // the lines of granulo solve, at the radii of its top profile
    std::vector<Line> lines = {
      {"surface", "profile.csv", geo.height, {}, {}, {}, {}, {}, {}},
      {"bottom", "profile_bottom.csv", fem::output_files::bottom_profile_height(scene), {}, {}, {}, {}, {}, {}},
      {"mid-height", "profile_mid_height.csv", fem::output_files::mid_height_profile_height(scene), {}, {}, {}, {}, {}, {}}};
    const auto top = nonlocal.solver->profile();
    for (auto &L : lines)
      for (const auto &t : top)
        {
          const double r = std::clamp(t.coordinate, geo.inner_radius, geo.outer_radius);
          const dealii::Point<2> p(r, L.z);
          try
            {
              // surface: the same points as the solver's own profile
              const auto vn = L.name == "surface" ? t : nonlocal.solver->point_values(p);
              const auto vl = local.solver->point_values(p);
              L.r.push_back(r);
              L.nl.push_back(vn);
              L.l.push_back(vl);
              L.u_nl.push_back(std::abs(vn.omega - om_out) * r);
              L.u_l.push_back(std::abs(vl.omega - om_out) * r);
              L.rigid.push_back(vl.mu < scene.rheology.mu_s);
            }
          catch (const dealii::ExceptionBase &)
            {} // a mesh file's cell need not hold every radius at this height
        }
    {
      std::ofstream out(output.file("compare.csv"));
      out << std::setprecision(12)
          << "line,z,r,v_nonlocal,v_local,g_nonlocal,g_local,mu_nonlocal,mu_local,local_rigid\n";
      for (const auto &L : lines)
        for (std::size_t i = 0; i < L.r.size(); ++i)
          out << L.name << ',' << L.z << ',' << L.r[i] << ',' << L.u_nl[i] << ',' << L.u_l[i] << ','
              << L.nl[i].g << ',' << L.l[i].g << ',' << L.nl[i].mu << ',' << L.l[i].mu << ','
              << int(L.rigid[i]) << '\n';
      core::close_checked(out, output.file("compare.csv"));
    }

    nlohmann::json j;
    const double   at_rest = 1e-12 * u_wall; // a speed this low is a wall at rest
    std::ostringstream md_lines;
    nlohmann::json     jl = nlohmann::json::array();
    for (const auto &L : lines)
      {
        nlohmann::json o = {{"line", L.name}, {"z", L.z}, {"solve_file", L.file},
                            {"points", L.r.size()}};
        const double vmax_nl = L.u_nl.empty() ? 0. : *std::max_element(L.u_nl.begin(), L.u_nl.end());
        const double vmax_l  = L.u_l.empty() ? 0. : *std::max_element(L.u_l.begin(), L.u_l.end());
        o["v_max_over_v_wall"] = {{"nonlocal", vmax_nl / u_wall}, {"local", vmax_l / u_wall}};
        md_lines << "\n## Line " << L.name << ", z = " << fmt(L.z, 5) << " m (" << L.file
                 << " of granulo solve)\n\n";
        if (vmax_nl <= at_rest && vmax_l <= at_rest)
          {
            o["at_rest"] = true;
            md_lines << "Both models are at rest on this line (it lies on a wall at rest, e.g. "
                        "the top plate): nothing to compare.\n";
            jl.push_back(o);
            continue;
          }
        o["at_rest"] = false;
        std::vector<double> dist(L.r.size());
        for (std::size_t i = 0; i < L.r.size(); ++i)
          dist[i] = L.r[i] - R_in;
        auto band = [&](const std::vector<double> &u, const bool is_local) {
          std::vector<bool> used(u.size());
          for (std::size_t i = 0; i < u.size(); ++i)
            used[i] = u[i] >= s.band_floor * u_wall && !(is_local && L.rigid[i]);
          return band_fit(dist, u, used, u_wall, 0.1 * (geo.outer_radius - R_in), d,
                          prm_file + " (" + L.name + " line, " +
                            (is_local ? "local" : "non-local") + ")");
        };
        o["lambda"] = {{"nonlocal", band(L.u_nl, false)}, {"local", band(L.u_l, true)}};
        for (const char *m : {"nonlocal", "local"})
          if (!o["lambda"][m]["lambda"].is_null())
            o["lambda"][m]["holds_beyond_first_point"] =
              o["lambda"][m]["holds_to_distance"].get<double>() >
              o["lambda"][m]["holds_from_distance"].get<double>();

        // where the local model under-predicts (below half the non-local
        // speed) and where it is rigid (mu < mu_s: at rest with a wall, its
        // speed there only the creep of the yield-stress regularisation, or
        // a plug turning with a moving wall); points where the non-local
        // model is at rest (on a wall) are left out
        std::vector<std::size_t> under, rigid, rigid_under;
        double max_ratio = 0, max_ratio_r = std::nan(""), sum_log = 0;
        for (std::size_t i = 0; i < L.r.size(); ++i)
          {
            if (L.u_nl[i] <= at_rest)
              continue;
            if (L.rigid[i])
              rigid.push_back(i);
            if (L.u_l[i] < 0.5 * L.u_nl[i])
              {
                under.push_back(i);
                if (L.rigid[i])
                  rigid_under.push_back(i);
                const double ratio = L.u_nl[i] / std::max(L.u_l[i], 1e-300);
                sum_log += std::log(ratio);
                if (ratio > max_ratio)
                  {
                    max_ratio   = ratio;
                    max_ratio_r = L.r[i];
                  }
              }
          }
        // contiguous runs of points (indices along the line), "r = a - b m, c - d m"
        auto segments = [&](const std::vector<std::size_t> &idx) {
          nlohmann::json     seg = nlohmann::json::array();
          std::ostringstream t;
          for (std::size_t k = 0; k < idx.size();)
            {
              std::size_t e = k;
              while (e + 1 < idx.size() && idx[e + 1] == idx[e] + 1)
                ++e;
              seg.push_back({L.r[idx[k]], L.r[idx[e]]});
              t << (k == 0 ? "" : ", ") << fmt(L.r[idx[k]], 4);
              if (e > k)
                t << " - " << fmt(L.r[idx[e]], 4);
              k = e + 1;
            }
          return std::make_pair(seg, "r = " + t.str() + " m");
        };
        auto range = [&](const std::vector<std::size_t> &idx) {
          if (idx.empty())
            return nlohmann::json();
          double lo = 1e300, hi = 0;
          for (const auto i : idx)
            {
              lo = std::min(lo, L.u_nl[i] / u_wall);
              hi = std::max(hi, L.u_nl[i] / u_wall);
            }
          return nlohmann::json{{"r_ranges", segments(idx).first},
                                {"points", idx.size()}, {"v_nonlocal_over_v_wall", {lo, hi}}};
        };
        nlohmann::json tail = {{"local_under_predicts_by_2x", range(under)},
                               {"local_rigid", range(rigid)},
                               {"local_rigid_and_under_predicts", range(rigid_under)}};
        if (!under.empty())
          tail["v_nonlocal_over_v_local"] = {
            {"largest", max_ratio}, {"at_r", max_ratio_r},
            {"geometric_mean", std::exp(sum_log / under.size())},
            {"note", "over the points where the local model under-predicts by 2x or more; "
                     "where it is also rigid its speed is the creep of the yield-stress "
                     "regularisation, so the ratio there is a lower bound"}};
        // a table at nine radii across the line
        nlohmann::json table = nlohmann::json::array();
        std::ostringstream mt;
        mt << "| r [m] | v_nonlocal / v_wall | v_local / v_wall | v_nonlocal / v_local |\n"
              "|---|---|---|---|\n";
        for (int k = 1; k <= 9; ++k)
          {
            const double target = geo.inner_radius + (geo.outer_radius - geo.inner_radius) * k / 10.;
            std::size_t  best   = 0;
            for (std::size_t i = 0; i < L.r.size(); ++i)
              if (std::abs(L.r[i] - target) < std::abs(L.r[best] - target))
                best = i;
            if (L.r.empty())
              break;
            const double ratio = L.u_nl[best] / std::max(L.u_l[best], 1e-300);
            const bool   creep = L.rigid[best] && L.u_l[best] < 0.5 * L.u_nl[best];
            table.push_back({{"r", L.r[best]}, {"v_nonlocal_over_v_wall", L.u_nl[best] / u_wall},
                             {"v_local_over_v_wall", L.u_l[best] / u_wall},
                             {"local_rigid", bool(L.rigid[best])},
                             {"v_nonlocal_over_v_local", ratio}});
            mt << "| " << fmt(L.r[best], 4) << " | " << fmt(L.u_nl[best] / u_wall, 3) << " | "
               << fmt(L.u_l[best] / u_wall, 3)
               << (creep ? " (rigid: creep)" : L.rigid[best] ? " (rigid)" : "") << " | "
               << (creep ? ">= " : "") << fmt(ratio, 3) << " |\n";
          }
        tail["table"] = table;
        o["tail"]     = tail;
        jl.push_back(o);

        // the line's part of report.md
        auto lam = [&](const char *m) {
          const auto &b = o["lambda"][m];
          if (b["lambda"].is_null())
            return std::string("-");
          if (!b["holds_beyond_first_point"].get<bool>())
            return fmt(b["lambda"].get<double>() * 1e3) + " mm, but it holds only at the first "
                   "point (rms ln misfit " + fmt(b["rms_ln_misfit"].get<double>(), 2) +
                   "): the line is not an exponential from the inner cylinder";
          return fmt(b["lambda"].get<double>() * 1e3) + " mm (" +
                 fmt(b["lambda_over_d"].get<double>(), 3) + " d), holds to r - R_in = " +
                 fmt(b["holds_to_distance"].get<double>() * 1e3, 3) + " mm, rms ln misfit " +
                 fmt(b["rms_ln_misfit"].get<double>(), 2);
        };
        md_lines << "| | non-local | local |\n|---|---|---|\n"
                 << "| largest speed / v_wall | " << fmt(vmax_nl / u_wall, 4) << " | "
                 << fmt(vmax_l / u_wall, 4) << " |\n"
                 << "| Eq. 4.1 lambda | " << lam("nonlocal") << " | " << lam("local") << " |\n";
        if (have_data && &L == &lines[static_cast<int>(s.data_reading.profile_line)])
          md_lines << "| rms ln(v_model/v_data), data file | @DATA_NL@ | @DATA_L@ |\n";
        md_lines << '\n';
        if (under.empty())
          md_lines << "The local model never falls below half the non-local speed on this line.\n";
        else
          {
            md_lines << "The local model under-predicts the speed by more than a factor 2 on "
                     << under.size() << " of the " << L.r.size() << " points ("
                     << segments(under).second << "), by a factor " << fmt(std::exp(sum_log / under.size()), 3)
                     << " (geometric mean) and up to " << fmt(max_ratio, 3) << " (at r = "
                     << fmt(max_ratio_r, 5) << " m)";
            if (!rigid_under.empty())
              md_lines << "; of these, it is rigid (mu < mu_s) on " << rigid_under.size()
                       << " (" << segments(rigid_under).second
                       << "), where the non-local model moves at "
                       << fmt(tail["local_rigid_and_under_predicts"]["v_nonlocal_over_v_wall"][0].get<double>(), 3)
                       << " - "
                       << fmt(tail["local_rigid_and_under_predicts"]["v_nonlocal_over_v_wall"][1].get<double>(), 3)
                       << " v_wall: the local speeds there are only the creep of the yield-stress "
                          "regularisation, so these ratios are lower bounds";
            md_lines << ".\n";
          }
        if (!rigid.empty())
          md_lines << "The local model is rigid (mu < mu_s) on " << rigid.size() << " points ("
                   << segments(rigid).second << ").\n";
        md_lines << '\n' << mt.str();
      }
    j["lines"] = jl;

    // torques on every wall; their sum vanishes in a steady state
    j["torques"]["nonlocal"] = nonlocal.solver->wall_loads();
    j["torques"]["local"]    = local.solver->wall_loads();
    for (const char *m : {"nonlocal", "local"})
      {
        double sum = 0, largest = 0;
        for (const auto &w : j["torques"][m].items())
          {
            sum += w.value().get<double>();
            largest = std::max(largest, std::abs(w.value().get<double>()));
          }
        j["torque_balance"][m] = {{"sum", sum}, {"relative_to_largest", sum / largest}};
      }
    j["torque_units"]      = "N m";
    j["newton_iterations"] = {{"nonlocal", nonlocal.report.iterations},
                              {"local", local.report.iterations}};
    j["n_dofs"]            = {{"nonlocal", nonlocal.solver->n_dofs()},
                              {"local", local.solver->n_dofs()}};
    j["v_wall"]            = u_wall;
    j["drive"] = {{"wall", drive.wall}, {"omega_relative_to_outer", drive.omega},
                  {"v_wall", "|Omega| R_in (thesis Eq. 4.1's amplitude)"}};
    j["lambda_definition"] =
      "thesis Eq. 4.1 on each line: v = Omega R_in exp(-(r - R_in)/lambda) fitted in ln v to "
      "the points with v/(Omega R_in) >= " + fmt(s.band_floor) +
      " (local model: not where it is rigid); holds_to_distance: r - R_in up to which every "
      "point from the first is within 25 % of the fit";

    // the data file, on the line Compare/Profile names
    nlohmann::json spec_lines = nlohmann::json::array();
    double         rms_nl = 0, rms_l = 0;
    if (have_data)
      {
        const Line &L = lines[static_cast<int>(s.data_reading.profile_line)];
        double       ss_nl = 0, ss_l = 0;
        unsigned int m     = 0;
        for (std::size_t i = 0; i < data.x.size(); ++i)
          {
            if (!data.used[i])
              continue;
            const dealii::Point<2> p(data.x[i], L.z);
            double vn, vl;
            try
              {
                vn = nonlocal.solver->point_values(p).velocity;
                vl = local.solver->point_values(p).velocity;
              }
            catch (const dealii::ExceptionBase &)
              {
                throw core::InputError(data.where[i] + ": r = " + fmt(data.x[i], 6) + " at z = " +
                                       fmt(L.z, 6) + " m (Compare/Profile = " + L.name +
                                       ") is outside the mesh");
              }
            ss_nl += std::pow(std::log(std::max(std::abs(vn), 1e-300) / std::abs(data.v[i])), 2);
            ss_l += std::pow(std::log(std::max(std::abs(vl), 1e-300) / std::abs(data.v[i])), 2);
            ++m;
          }
        rms_nl = std::sqrt(ss_nl / std::max(m, 1u));
        rms_l  = std::sqrt(ss_l / std::max(m, 1u));
        j["data"] = {{"file", data.file}, {"line", L.name}, {"z", L.z}, {"points", m},
                     {"rms_ln_misfit", {{"nonlocal", rms_nl}, {"local", rms_l}}}};
      }
    for (const auto &o : jl)
      {
        if (o["at_rest"].get<bool>())
          continue;
        nlohmann::json sl = {{"line", o["line"]}, {"z", o["z"]}};
        if (have_data && o["line"] == j["data"]["line"])
          {
            nlohmann::json dx = nlohmann::json::array(), dv = nlohmann::json::array(),
                           de = nlohmann::json::array();
            for (std::size_t i = 0; i < data.x.size(); ++i)
              {
                dx.push_back(data.x[i]);
                dv.push_back(data.v[i]);
                de.push_back(data.err[i]);
              }
            sl["data"] = {{"x", dx}, {"v", dv}, {"error", data.has_errors ? de : nlohmann::json()}};
          }
        spec_lines.push_back(sl);
      }
    nlohmann::json spec = {{"mode", "compare"}, {"x", "r"}, {"xlabel", "r [m]"},
                           {"ylabel", "|v_theta - Omega_out r| [m/s]"},
                           {"floor", s.plot_floor * u_wall}, {"lines", spec_lines},
                           {"title", "local vs non-local, 2D, " + scene.rheology.law_name() +
                                       " law, A = " + fmt(scene.rheology.A)}};
    const std::string plot_problem = run_plot_script(output.file(""), spec);
    j["plot"] = plot_problem.empty() ? std::string("compare.png") : "not written: " + plot_problem;
    j["wall_time_s"] = timer.wall_time();
    {
      std::ofstream out(output.file("compare.json"));
      out << j.dump(2) << '\n';
      core::close_checked(out, output.file("compare.json"));
    }
    write_solve_parameters(prm, {}, output.file("parameters.prm"));

    std::ostringstream md;
    md << "# Local vs non-local: " << std::filesystem::path(prm_file).filename().string() << "\n\n"
       << "Scene: 2D axisymmetric (r, z), r in [" << geo.inner_radius << ", " << geo.outer_radius
       << "] m, height " << geo.height << " m, d = " << d << " m, P = "
       << scene.loading.confining_pressure << " Pa, driven by the " << drive.wall << " wall at "
       << fmt(drive.omega) << " rad/s relative to the outer cylinder, v_wall = Omega R_in = "
       << fmt(u_wall) << " m/s; " << scene.rheology.law_name()
       << " law, mu_s = " << scene.rheology.mu_s << ", A = " << scene.rheology.A
       << ", nu = " << scene.rheology.nu << ". Newton iterations: non-local "
       << nonlocal.report.iterations << ", local " << local.report.iterations << ".\n\n"
       << "| torque [N m] | non-local | local |\n|---|---|---|\n";
    for (const auto &w : nonlocal.solver->walls())
      md << "| " << w.first << " wall | " << fmt(j["torques"]["nonlocal"][w.first].get<double>(), 6)
         << " | " << fmt(j["torques"]["local"][w.first].get<double>(), 6) << " |\n";
    md << "| sum (0 when steady) | "
       << fmt(j["torque_balance"]["nonlocal"]["sum"].get<double>(), 3) << " | "
       << fmt(j["torque_balance"]["local"]["sum"].get<double>(), 3) << " |\n";
    std::string body = md_lines.str();
    if (have_data)
      {
        body.replace(body.find("@DATA_NL@"), 9, fmt(rms_nl, 3));
        body.replace(body.find("@DATA_L@"), 8, fmt(rms_l, 3));
      }
    md << body
       << "\nSpeeds relative to the outer cylinder. lambda: " << j["lambda_definition"].get<std::string>()
       << ". Files: compare.csv (both profiles on every line), compare.png, compare.json.\n";
    {
      std::ofstream out(output.file("report.md"));
      out << md.str();
      core::close_checked(out, output.file("report.md"));
    }
    output.commit();
    std::cout << md.str() << "results in " << output.target() << std::endl;
    if (!plot_problem.empty())
      std::cerr << "granulo: warning: compare.png not written (" << plot_problem << ")" << std::endl;
    return 0;
  }
} // namespace granulo::fit::compare
