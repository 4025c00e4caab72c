// parameters.prm of granulo fit and compare when they run in granulo-fem:
// the scene read with deal.II's ParameterHandler, as `granulo solve` reads it.

#include <deal.II/base/parameter_handler.h>

#include <granulo/fem/problem_parameters.h>
#include <granulo/fit/fit_report.h>

#include <fstream>
#include <sstream>

namespace granulo::fit
{
  void write_solve_parameters(dealii::ParameterHandler            &prm,
                              const std::map<std::string, double> &entries,
                              const std::string                   &file)
  {
    dealii::ParameterHandler solve_prm;
    fem::ProblemParameters::declare_parameters(solve_prm);
    // the entries of @p prm that solve knows: the fit's own subsections
    // (Fit, Compare) are dropped from the tree before it is read, since
    // deal.II would otherwise leave them behind as empty subsections
    auto tree = [](const dealii::ParameterHandler &h) {
      std::stringstream s;
      h.print_parameters(s, dealii::ParameterHandler::OutputStyle::ShortJSON);
      return nlohmann::json::parse(s.str());
    };
    const nlohmann::json known = tree(solve_prm);
    nlohmann::json       all   = tree(prm);
    for (auto it = all.begin(); it != all.end();)
      it = known.contains(it.key()) ? std::next(it) : all.erase(it);
    std::stringstream json(all.dump());
    solve_prm.parse_input_from_json(json, true);
    for (const auto &[path, value] : entries)
      {
        std::vector<std::string> parts;
        std::stringstream        ss(path);
        std::string              part;
        while (std::getline(ss, part, '/'))
          parts.push_back(part);
        for (std::size_t k = 0; k + 1 < parts.size(); ++k)
          solve_prm.enter_subsection(parts[k]);
        solve_prm.set(parts.back(), format_entry_value(value));
        for (std::size_t k = 0; k + 1 < parts.size(); ++k)
          solve_prm.leave_subsection();
      }
    std::ofstream out(file);
    out << "# Written by granulo fit/compare: the scene with the fitted values,\n"
           "# ready for `granulo solve` (Output/Directory is the fit's own).\n";
    solve_prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::PRM);
  }
} // namespace granulo::fit
