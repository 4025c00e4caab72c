// `granulo fit` for the fits that need no finite-element solver (Type =
// local rheology), run by the granulo executable itself: granulo-fem's
// start-up (deal.II's ~200 shared libraries, ~320,000 symbols resolved by
// the dynamic loader: 0.2-0.3 s of CPU before main) is several hundred
// times the fit.
//
// The file is read with granulo's own core::ParameterHandler, which declares
// the subsections such a fit reads (Fit, Material, Rheology, Output/Directory)
// with the same declarations as granulo-fem (the *.templates.h bodies,
// instantiated here for core::ParameterHandler). A file that sets anything
// else, or that cannot be read, goes to granulo-fem, which gives the
// message of record.

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>
#include <granulo/fem/material_parameters.templates.h>
#include <granulo/fem/rheology.templates.h>

#include "fit_parameters.templates.h"

#include <fstream>
#include <sstream>

namespace granulo::fem
{
  template void Rheology::declare_parameters(core::ParameterHandler &);
  template void Rheology::parse_parameters(core::ParameterHandler &, const std::string &);
  template void MaterialParameters::declare_parameters(core::ParameterHandler &);
  template void MaterialParameters::parse_parameters(core::ParameterHandler &,
                                                     const std::string &);
} // namespace granulo::fem

namespace granulo::fit
{
  template void FitParameters::declare_parameters(core::ParameterHandler &);
  template void FitParameters::parse_parameters(core::ParameterHandler &, const std::string &);

  namespace
  {
    void declare_light_fit_parameters(core::ParameterHandler &prm)
    {
      fem::MaterialParameters::declare_parameters(prm);
      fem::Rheology::declare_parameters(prm);
      FitParameters::declare_parameters(prm);
      prm.enter_subsection("Output");
      prm.declare_entry("Directory", "output", core::PatternsOf<core::ParameterHandler>::DirectoryName(),
                        "Directory for parameters.prm, profile.csv, "
                        "summary.json (and solution.pvd in 2D). It appears only "
                        "when the solve succeeds; an older one is replaced.");
      prm.leave_subsection();
    }

    /// parameters.prm: the Material, Rheology and Output subsections as read
    /// (every other entry of granulo solve keeps its default), with the
    /// fitted values set.
    void write_light_solve_parameters(core::ParameterHandler              &prm,
                                      const std::map<std::string, double> &entries,
                                      const std::string                   &file)
    {
      for (const auto &[path, value] : entries)
        {
          const auto slash = path.rfind('/');
          prm.enter_subsection(path.substr(0, slash));
          prm.set(path.substr(slash + 1), format_entry_value(value));
          prm.leave_subsection();
        }
      std::ostringstream all;
      prm.print_parameters(all, core::ParameterHandler::OutputStyle::ShortPRM);
      std::ofstream out(file);
      out << "# Written by granulo fit: the scene with the fitted values, ready for\n"
             "# `granulo solve` (Output/Directory is the fit's own; the entries not\n"
             "# listed keep solve's defaults).\n";
      std::istringstream in(all.str());
      bool               in_fit = false;
      for (std::string line; std::getline(in, line);)
        {
          if (line == "subsection Fit")
            in_fit = true;
          else if (in_fit && line == "end")
            in_fit = false;
          else if (!in_fit)
            out << line << '\n';
        }
      out.flush();
      if (!out)
        throw core::InputError(file + ": cannot write (disk full or no permission?)");
    }
  } // namespace

  std::optional<int> run_fit_without_dealii(const std::vector<std::string> &args)
  {
    core::ParameterHandler prm;
    declare_light_fit_parameters(prm);
    fem::MaterialParameters material;
    fem::Rheology           rheology;
    FitParameters           fit;
    std::string             output_directory;
    try
      {
        const auto a = core::parse_command_arguments("fit", args);
        core::require_some_entry_in_file(a.prm_file, a.may_set_nothing());
        prm.parse_input(a.prm_file);
        for (const auto &o : a.overrides)
          prm.apply_override(o);
        prm.enter_subsection("Fit");
        const bool light = prm.get("Type") == "local rheology";
        prm.leave_subsection();
        if (!light)
          return std::nullopt;
        material.parse_parameters(prm, a.prm_file);
        rheology.parse_parameters(prm, a.prm_file);
        rheology.d     = material.grain_diameter;
        rheology.rho_s = material.grain_density;
        fit.parse_parameters(prm, a.prm_file);
        prm.enter_subsection("Output");
        output_directory = prm.get("Directory");
        prm.leave_subsection();
      }
    catch (const core::InputError &)
      {
        return std::nullopt;
      }
    return run_fit(
      fit, output_directory, [&]() { return fit_local_rheology(rheology, fit); },
      [&](const std::map<std::string, double> &entries, const std::string &file) {
        write_light_solve_parameters(prm, entries, file);
      });
  }
} // namespace granulo::fit
