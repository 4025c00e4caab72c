#ifndef GRANULO_FIT_FIT_PARAMETERS_TEMPLATES_H
#define GRANULO_FIT_FIT_PARAMETERS_TEMPLATES_H

// Subsection "Fit", for either parameter reader (granulo/core/patterns_of.h):
// deal.II's in granulo-fem (fit_parameters.cc), granulo's own in the fits
// that run without deal.II (light_fit_command.cc).

#include <granulo/core/parameter_io.h>
#include <granulo/core/patterns_of.h>
#include <granulo/fit/fits.h>

#include <filesystem>
#include <sstream>

namespace granulo::fit
{
  template <typename Handler>
  void FitParameters::declare_parameters(Handler &prm)
  {
    using P = core::PatternsOf<Handler>;
    prm.enter_subsection("Fit");
    prm.declare_entry("Type", "profile",
                      P::Selection("profile|local rheology|dem fields|shear band"),
                      "profile: A (and Cooperativity exponent, mu_s, ... when listed) "
                      "with the steady solver of the scene (1D, or 2D along Fit/Profile) "
                      "as forward model; local rheology: mu(I) and "
                      "phi(I) from a CSV of I, mu, phi or from Lees-Edwards output "
                      "folders; dem fields: xi from coarse-grained g, mu, P and a power "
                      "law in |mu - mu_s|/mu_s; shear band: lambda of "
                      "v = Omega R_in exp(-(r - R_in)/lambda).");
    prm.declare_entry("Data file", "", P::Anything(),
                      "CSV read by its header names (relative paths resolve against "
                      "this file's folder). profile / shear band: r or y, v_theta or "
                      "v_x, optional v_theta_err / v_x_err, optional displacement [d]; "
                      "local rheology: I, mu, optional phi, mu_err, phi_err, or a "
                      "granulo dem Lees-Edwards output folder, or a folder of them; "
                      "dem fields: r or y, g, mu, P, optional g_err, mu_err.");
    prm.declare_entry("Parameters", "", P::Anything(),
                      "Comma-separated entry names of the model to fit (empty: "
                      "profile: Nonlocal amplitude; local rheology: mu_s, mu_2, I_0 "
                      "(Jop) or mu_s, b (linear), and Maximum / Minimum packing "
                      "fraction when the data have phi; dem fields: Nonlocal "
                      "amplitude, Cooperativity exponent; shear band: Shear band width).");
    prm.declare_entry("Misfit", "auto", P::Selection("auto|log velocity|velocity"),
                      "profile: residuals ln(v_model/v_data) (weights v/err) or "
                      "v_model - v_data (weights 1/err); auto takes ln v when the "
                      "fitted points span more than a decade of speed (a creeping tail).");
    prm.declare_entry("Velocity floor", "1e-8", P::Double(0., 1.),
                      "Points with |v| below this fraction of the largest |v| are left "
                      "out of profile and shear-band fits (their ln v is noise).");
    prm.declare_entry("Minimum displacement", "1", P::Double(0.),
                      "Bins whose grains moved less than this many grain diameters over "
                      "the averaging window (data column `displacement`, in mean grain diameters, "
                      "as granulo dem writes it) are left out.");
    prm.declare_entry("Missing values", "skip at ends",
                      P::Selection("skip at ends|skip|refuse"),
                      "profile / shear band: rows whose position, speed or speed error "
                      "is not a finite number (nan: granulo dem's bins without grains "
                      "or inside a wall's sphere layer). skip at ends: the leading and "
                      "trailing such rows are left out (and counted), one between rows "
                      "with values is refused as malformed; skip: every such row is "
                      "left out; refuse: any such row is refused.");
    prm.declare_entry("Profile", "surface", P::Selection("surface|bottom|mid-height"),
                      "profile, Dimension = 2: the line of the 2D solution that the "
                      "data (r, v_theta) are compared with, the lines of granulo solve's "
                      "profile files: surface: the top boundary z = H (free surface or "
                      "top plate; profile.csv); bottom: z = min(d, H/2), one grain above "
                      "the bottom (profile_bottom.csv); mid-height: z = H/2 "
                      "(profile_mid_height.csv). Dimension = 1 has one profile: keep the "
                      "default.");
    prm.declare_entry("Maximum forward solves", "100", P::Integer(1),
                      "Budget of model evaluations (forward solves for a profile fit); "
                      "a fit that needs more is reported as not converged.");
    prm.declare_entry("Signal to noise", "2", P::Double(0.),
                      "dem fields: a bin gives xi only where |lap g| and |g - g_loc| "
                      "both exceed this many of their standard errors.");
    prm.declare_entry("Relative fluidity error", "1e-3", P::Double(0., 1.),
                      "dem fields: standard error of g relative to g where the data "
                      "have no g_err column.");
    prm.declare_entry("Agreement tolerance", "0.25", P::Double(0.),
                      "shear band: the fit holds out to the last point from the inner "
                      "wall on where every point is within this relative deviation "
                      "(or two standard errors) of the exponential.");
    prm.declare_entry("Warm start", "true", P::Bool(),
                      "profile: one solver (mesh, dofs, sparsity) serves every forward "
                      "solve; true: a solve within a relative step of 1e-3 of the best "
                      "parameters so far (a Jacobian column; in 2D every solve) starts "
                      "with Newton from the solution there, and from the solver's own "
                      "start (stress-level shooting in 1D) if that fails; false: always "
                      "from the solver's own start.");
    prm.declare_entry("Plot", "true", P::Bool(),
                      "Draw fit.png with /usr/bin/python3 and matplotlib (false: skip, "
                      "e.g. in benchmarks; fit.json says so).");
    prm.leave_subsection();
  }

  template <typename Handler>
  void FitParameters::parse_parameters(Handler &prm, const std::string &filename)
  {
    prm_file = filename;
    prm.enter_subsection("Fit");
    const std::string t = prm.get("Type");
    type = t == "profile"         ? Type::profile :
           t == "local rheology"  ? Type::local_rheology :
           t == "dem fields"      ? Type::dem_fields :
                                    Type::shear_band;
    const std::string data = prm.get("Data file");
    core::require(!data.empty(), filename, "Fit/Data file", "no data file given");
    namespace fs = std::filesystem;
    const fs::path p(data);
    data_file = p.is_absolute() ? p.string() :
                                  (fs::path(filename).parent_path() / p).lexically_normal().string();
    std::stringstream ss(prm.get("Parameters"));
    std::string       name;
    parameters.clear();
    while (std::getline(ss, name, ','))
      {
        const auto b = name.find_first_not_of(" \t");
        if (b == std::string::npos)
          continue;
        name = name.substr(b, name.find_last_not_of(" \t") - b + 1);
        for (const auto &q : parameters)
          core::require(q != name, filename, "Fit/Parameters", "'" + name + "' is listed twice");
        parameters.push_back(name);
      }
    const std::string m = prm.get("Misfit");
    misfit = m == "auto" ? Misfit::automatic :
             m == "log velocity" ? Misfit::log_velocity : Misfit::velocity;
    velocity_floor          = prm.get_double("Velocity floor");
    minimum_displacement    = prm.get_double("Minimum displacement");
    const std::string mv    = prm.get("Missing values");
    missing_values          = mv == "skip"   ? MissingValues::skip :
                              mv == "refuse" ? MissingValues::refuse :
                                               MissingValues::skip_at_ends;
    const std::string pl    = prm.get("Profile");
    profile_line            = pl == "bottom"     ? ProfileLine::bottom :
                              pl == "mid-height" ? ProfileLine::mid_height :
                                                   ProfileLine::surface;
    max_forward_solves      = prm.get_integer("Maximum forward solves");
    signal_to_noise         = prm.get_double("Signal to noise");
    relative_fluidity_error = prm.get_double("Relative fluidity error");
    agreement_tolerance     = prm.get_double("Agreement tolerance");
    plot                    = prm.get_bool("Plot");
    warm_start              = prm.get_bool("Warm start");
    prm.leave_subsection();
  }
} // namespace granulo::fit

#endif
