#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fit/fit_report.h>

#include "plot_script.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace granulo::fit
{
  namespace
  {
    std::string shell_quote(const std::string &s)
    {
      std::string q = "'";
      for (const char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      return q + "'";
    }

  } // namespace

  std::string format_entry_value(const double v)
  {
    std::ostringstream s;
    s << std::setprecision(10) << v;
    return s.str();
  }

  std::string run_plot_script(const std::string &folder, const nlohmann::json &spec)
  {
    namespace fs         = std::filesystem;
    const fs::path specf = fs::path(folder) / ".plot.json";
    const fs::path logf  = fs::path(folder) / ".plot.log";
    std::ofstream(specf) << spec.dump(1);
    // Debian's interpreter (numpy, matplotlib from apt), not whatever python3
    // comes first in PATH
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string command = python + " - " + shell_quote(folder) +
                                " > " + shell_quote(logf.string()) + " 2>&1";
    std::string why;
    FILE       *pipe = popen(command.c_str(), "w");
    if (!pipe)
      why = "cannot start python3";
    else
      {
        const std::string script = plot_script;
        std::fwrite(script.data(), 1, script.size(), pipe);
        const int status = pclose(pipe);
        if (status != 0)
          {
            std::ifstream in(logf);
            std::string   line, last;
            while (std::getline(in, line))
              if (!line.empty())
                last = line;
            why = "python3 with matplotlib failed" +
                  (last.empty() ? std::string() : ": " + last);
          }
      }
    std::error_code ec;
    fs::remove(specf, ec);
    fs::remove(logf, ec);
    return why;
  }

  void write_fit_outputs(const FitOutcome            &outcome,
                         const SolveParametersWriter &write_solve_parameters,
                         const double                 wall_time_s,
                         core::StagedOutputDirectory &output)
  {
    {
      std::ofstream out(output.file("fit.csv"));
      out << std::setprecision(12) << "quantity,x,data,error,model,residual,used\n";
      for (const auto &p : outcome.points)
        out << p.quantity << ',' << p.x << ',' << p.data << ',' << p.error << ','
            << p.model << ',' << p.residual << ',' << (p.used ? 1 : 0) << '\n';
    }
    {
      std::ofstream out(output.file("fit_curve.csv"));
      out << std::setprecision(12) << "quantity,x,model\n";
      for (const auto &[q, x, m] : outcome.curve)
        out << q << ',' << x << ',' << m << '\n';
    }
    for (const auto &[name, content] : outcome.extra_files)
      std::ofstream(output.file(name)) << content;
    write_solve_parameters(outcome.fitted_entries, output.file("parameters.prm"));

    nlohmann::json spec;
    spec["mode"]  = "fit";
    spec["title"] = outcome.title;
    for (const auto &p : outcome.panels)
      spec["panels"].push_back({{"quantity", p.quantity},
                                {"xlabel", p.xlabel},
                                {"ylabel", p.ylabel},
                                {"residual_label", p.residual_label},
                                {"logx", p.logx},
                                {"logy", p.logy}});
    const std::string plot_problem =
      outcome.plot ? run_plot_script(output.file(""), spec) : "Fit/Plot = false";

    nlohmann::json j;
    bool           converged = true;
    double         misfit    = 0;
    unsigned int   evals     = 0;
    for (const auto &f : outcome.fits)
      {
        converged = converged && f.converged;
        misfit += f.misfit;
        evals += f.evaluations;
        for (const auto &q : f.parameters)
          j["parameters"][q.name] = {{"value", q.value},
                                     {"ci95", {q.ci95_low, q.ci95_high}},
                                     {"standard_error", q.standard_error},
                                     {"fitted_in", q.log_scale ? "ln" : "value"}};
      }
    unsigned int n_points = 0;
    for (const auto &p : outcome.points)
      n_points += p.used;
    j["converged"]      = converged;
    j["misfit"]         = misfit;
    j["n_points"]       = n_points;
    j["forward_solves"] = outcome.forward_solves;
    j["model_evaluations"] = evals;
    j["wall_time_s"]    = wall_time_s;
    if (!outcome.fits.empty())
      {
        j["reduced_chi2"]    = outcome.fits[0].reduced_chi2;
        j["t_quantile_0975"] = outcome.fits[0].t_quantile;
        j["degrees_of_freedom"] = outcome.fits[0].degrees_of_freedom;
        j["optimiser_status"]   = outcome.fits[0].status;
      }
    j["intervals"] =
      "95 %: fit variable +- t(0.975, n - p) sqrt(C_ii), C = s^2 (J^T J)^-1, "
      "s^2 = misfit / (n - p), J the forward-difference Jacobian of the weighted "
      "residuals at the optimum; exp() of the ln interval for parameters fitted in ln";
    j["plot"] = plot_problem.empty() ? std::string("fit.png") :
                                       "not written: " + plot_problem;
    for (auto it = outcome.extra.begin(); it != outcome.extra.end(); ++it)
      j[it.key()] = it.value();
    std::ofstream(output.file("fit.json")) << j.dump(2) << '\n';
    if (!plot_problem.empty() && outcome.plot)
      std::cerr << "granulo: warning: fit.png not written (" << plot_problem << ")"
                << std::endl;
  }
} // namespace granulo::fit
