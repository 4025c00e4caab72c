// Type = local rheology: mu(I) (Jop: mu_s, mu_2, I_0; linear: mu_s, b) and
// phi(I) = phi_max - (phi_max - phi_min) I fitted to (I, mu, phi) points
// from a CSV or from granulo's Lees-Edwards output folders.

#include <granulo/core/input_error.h>
#include <granulo/fit/fits.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace granulo::fit
{
  namespace
  {
    struct RheologyPoint
    {
      double      I, mu, mu_err, phi, phi_err;
      std::string where;
    };

    bool is_run_folder(const std::filesystem::path &p)
    {
      return std::filesystem::is_regular_file(p / "summary.json");
    }

    RheologyPoint read_run(const std::filesystem::path &folder)
    {
      const std::string file = (folder / "summary.json").string();
      nlohmann::json    j;
      try
        {
          std::ifstream in(file);
          in >> j;
          const auto &s = j.at("steady");
          RheologyPoint q{s.at("I").at("mean").get<double>(),
                          s.at("mu").at("mean").get<double>(),
                          s.at("mu").at("error").get<double>(),
                          s.at("phi").at("mean").get<double>(),
                          s.at("phi").at("error").get<double>(),
                          file};
          if (j.contains("scene") && j["scene"].is_string() &&
              j["scene"].get<std::string>() != "simple-shear")
            throw core::InputError(file + ": scene '" + j["scene"].get<std::string>() +
                                   "' is not a Lees-Edwards simple-shear run");
          return q;
        }
      catch (const nlohmann::json::exception &e)
        {
          throw core::InputError(file + ": not a granulo dem summary (" +
                                 core::one_line(e.what()) + ")");
        }
    }

    std::vector<RheologyPoint> read_points(const std::string &path, bool &have_phi)
    {
      namespace fs = std::filesystem;
      std::vector<RheologyPoint> pts;
      have_phi = true;
      if (fs::is_directory(path))
        {
          if (is_run_folder(path))
            pts.push_back(read_run(path));
          else
            {
              std::vector<fs::path> runs;
              for (const auto &e : fs::directory_iterator(path))
                if (e.is_directory() && is_run_folder(e.path()))
                  runs.push_back(e.path());
              std::sort(runs.begin(), runs.end());
              for (const auto &r : runs)
                pts.push_back(read_run(r));
            }
          if (pts.empty())
            throw core::InputError(path + ": no granulo dem output folder (with "
                                          "summary.json) in this folder");
        }
      else
        {
          const DataTable t = DataTable::read_csv(path);
          const auto     &I  = t.column("I");
          const auto     &mu = t.column("mu");
          have_phi           = t.has("phi");
          for (std::size_t i = 0; i < I.size(); ++i)
            {
              RheologyPoint q{I[i], mu[i], t.has("mu_err") ? t.column("mu_err")[i] : 0.,
                              have_phi ? t.column("phi")[i] : 0.,
                              t.has("phi_err") ? t.column("phi_err")[i] : 0., t.where(i)};
              pts.push_back(q);
            }
        }
      for (const auto &q : pts)
        {
          if (!(q.I > 0))
            throw core::InputError(q.where + ": I = " + std::to_string(q.I) + " must be positive");
          if (!(q.mu > 0))
            throw core::InputError(q.where + ": mu = " + std::to_string(q.mu) + " must be positive");
          if (q.mu_err < 0 || q.phi_err < 0)
            throw core::InputError(q.where + ": errors must not be negative");
        }
      std::stable_sort(pts.begin(), pts.end(),
                       [](const RheologyPoint &a, const RheologyPoint &b) { return a.I < b.I; });
      return pts;
    }

    struct Entry
    {
      const char *name, *symbol, *quantity;
      double fem::Rheology::*field;
      bool                   log_scale;
      double                 lower, upper;
      const char            *literature; ///< thesis Table 2.1 (b: Henann-Kamrin)
    };
    const Entry entries[] = {
      {"mu_s", "mu_s", "mu", &fem::Rheology::mu_s, false, 0., 5., "0.38 +- 0.02"},
      {"mu_2", "mu_2", "mu", &fem::Rheology::mu_2, false, 0., 10., "0.64 +- 0.03"},
      {"I_0", "I_0", "mu", &fem::Rheology::I_0, true, 1e-6, 1e3, "0.28 +- 0.04"},
      {"b", "b", "mu", &fem::Rheology::b, true, 1e-6, 1e3, "0.9377"},
      {"Maximum packing fraction", "phi_max", "phi", &fem::Rheology::phi_max, false, 0., 1.,
       "0.595 +- 0.005"},
      {"Minimum packing fraction", "phi_min", "phi", &fem::Rheology::phi_min, false, -1., 1.,
       "0.557 +- 0.005"}};
    const char *descriptions[] = {"Static friction", "Limiting friction", "Ref. inertial number",
                                  "Linear slope", "Max. packing", "Min. packing"};

    bool entry_applies(const Entry &e, const fem::Rheology &r)
    {
      const std::string n = e.name;
      if (n == "b")
        return r.law == fem::Rheology::Law::linear;
      if (n == "mu_2" || n == "I_0")
        return r.law == fem::Rheology::Law::jop;
      return true;
    }
  } // namespace

  FitOutcome fit_local_rheology(const fem::Rheology &start, const FitParameters &fit)
  {
    bool       have_phi = false;
    const auto pts      = read_points(fit.data_file, have_phi);
    const auto &rh0     = start;

    std::vector<std::string> names = fit.parameters;
    if (names.empty())
      {
        for (const auto &e : entries)
          if (entry_applies(e, rh0) && (have_phi || std::string(e.quantity) == "mu"))
            names.push_back(e.name);
      }
    std::vector<const Entry *> mu_entries, phi_entries;
    for (const auto &n : names)
      {
        const Entry *found = nullptr;
        for (const auto &e : entries)
          if (n == e.name && entry_applies(e, rh0))
            found = &e;
        if (!found)
          {
            std::string list;
            for (const auto &e : entries)
              if (entry_applies(e, rh0))
                list += (list.empty() ? "" : ", ") + std::string(e.name);
            throw core::InputError(fit.parameters_entry() + ": '" + n +
                                   "' names no parameter of the " + rh0.law_name() +
                                   " local rheology (" + list + ")");
          }
        if (std::string(found->quantity) == "phi" && !have_phi)
          throw core::InputError(fit.parameters_entry() + ": '" + n + "' needs phi, and " +
                                 fit.data_file + " has no phi column");
        (std::string(found->quantity) == "mu" ? mu_entries : phi_entries).push_back(found);
      }

    bool mu_errors = true, phi_errors = true;
    for (const auto &q : pts)
      {
        mu_errors  = mu_errors && q.mu_err > 0;
        phi_errors = phi_errors && q.phi_err > 0;
      }

    FitOutcome      out;
    fem::Rheology   fitted = rh0;
    auto run_fit = [&](const std::vector<const Entry *> &chosen, const std::string &quantity,
                       const bool weighted) {
      LeastSquaresProblem problem;
      for (const auto *e : chosen)
        {
          problem.names.push_back(e->name);
          double start = rh0.*(e->field);
          problem.start.push_back(start);
          problem.log_scale.push_back(e->log_scale);
          problem.lower.push_back(e->lower);
          problem.upper.push_back(e->upper);
        }
      problem.n_residuals     = pts.size();
      problem.max_evaluations = std::max(fit.max_forward_solves, 200u);
      problem.residuals = [&](const std::vector<double> &p, std::vector<double> &r) {
        fem::Rheology m = rh0;
        for (std::size_t k = 0; k < chosen.size(); ++k)
          m.*(chosen[k]->field) = p[k];
        for (std::size_t i = 0; i < pts.size(); ++i)
          {
            const double model = quantity == "mu" ? m.mu_of_I(pts[i].I) : m.packing_fraction(pts[i].I);
            const double data  = quantity == "mu" ? pts[i].mu : pts[i].phi;
            const double err   = quantity == "mu" ? pts[i].mu_err : pts[i].phi_err;
            r[i]               = (model - data) / (weighted ? err : 1.);
          }
        return true;
      };
      const LeastSquaresResult ls =
        solve_least_squares(problem, fit.data_file + " (" + quantity + "(I))");
      if (!ls.converged)
        throw core::SolveError(fit.prm_file + ": Fit: the " + quantity + "(I) fit did not converge (" +
                               ls.status + "); no output written");
      for (std::size_t k = 0; k < chosen.size(); ++k)
        {
          fitted.*(chosen[k]->field)                          = ls.values[k];
          out.fitted_entries[std::string("Rheology/") + chosen[k]->name] = ls.values[k];
        }
      out.fits.push_back(ls);
      out.extra["misfit_definition"][quantity] =
        weighted ? "sum of ((model - data)/" + quantity + "_err)^2" :
                   "sum of (model - data)^2 (no errors given: equal weights)";
      out.extra["misfit_by_quantity"][quantity] = ls.misfit;
    };
    if (!mu_entries.empty())
      run_fit(mu_entries, "mu", mu_errors);
    if (!phi_entries.empty())
      run_fit(phi_entries, "phi", phi_errors);

    double Imin = pts.front().I, Imax = pts.back().I;
    for (const auto &q : pts)
      {
        out.points.push_back({"mu", q.I, q.mu, q.mu_err, fitted.mu_of_I(q.I),
                              fitted.mu_of_I(q.I) - q.mu, !mu_entries.empty()});
        if (have_phi)
          out.points.push_back({"phi", q.I, q.phi, q.phi_err, fitted.packing_fraction(q.I),
                                fitted.packing_fraction(q.I) - q.phi, !phi_entries.empty()});
      }
    for (int k = 0; k <= 100; ++k)
      {
        const double I = Imin / 2 * std::pow(4 * Imax / Imin, k / 100.);
        out.curve.emplace_back("mu", I, fitted.mu_of_I(I));
        if (have_phi)
          out.curve.emplace_back("phi", I, fitted.packing_fraction(I));
      }
    out.panels.push_back({"mu", "I", "mu = tau / P", "model - data", true, false});
    if (have_phi)
      out.panels.push_back({"phi", "I", "phi", "model - data", true, false});

    // Table 2.1 layout
    std::ostringstream csv;
    csv << "parameter,symbol,literature,this_work,value,ci95_low,ci95_high,units\n";
    nlohmann::json table = nlohmann::json::array();
    for (std::size_t k = 0; k < std::size(entries); ++k)
      {
        const Entry &e = entries[k];
        const FittedParameter *f = nullptr;
        for (const auto &ls : out.fits)
          for (const auto &q : ls.parameters)
            if (q.name == e.name)
              f = &q;
        if (!f)
          continue;
        const double      half = 0.5 * (f->ci95_high - f->ci95_low);
        std::ostringstream tw;
        tw << std::setprecision(3) << std::fixed << f->value << " +- " << half;
        csv << descriptions[k] << ',' << e.symbol << ',' << e.literature << ',' << tw.str()
            << ',' << std::setprecision(10) << std::defaultfloat << f->value << ','
            << f->ci95_low << ',' << f->ci95_high << ",-\n";
        table.push_back({{"parameter", descriptions[k]}, {"symbol", e.symbol},
                         {"entry", e.name}, {"literature", e.literature},
                         {"this_work", tw.str()}, {"value", f->value},
                         {"ci95", {f->ci95_low, f->ci95_high}}, {"units", "-"}});
      }
    out.extra_files["table.csv"]  = csv.str();
    out.extra_files["table.json"] = table.dump(2) + "\n";
    out.extra["table"]            = table;
    out.extra["type"]             = "local rheology";
    out.extra["data"]             = fit.data_file;
    out.extra["law"]              = rh0.law_name();
    out.extra["points"]           = pts.size();
    out.extra["literature_source"] =
      "thesis Table 2.1 (b: Henann-Kamrin glass beads, no interval given)";
    std::ostringstream t;
    t << "local rheology (" << rh0.law_name() << "):";
    for (const auto &ls : out.fits)
      for (const auto &q : ls.parameters)
        t << "  " << q.name << " = " << std::setprecision(4) << q.value;
    out.title = t.str();
    return out;
  }
} // namespace granulo::fit
