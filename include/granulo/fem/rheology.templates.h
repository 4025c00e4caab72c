#ifndef GRANULO_FEM_RHEOLOGY_TEMPLATES_H
#define GRANULO_FEM_RHEOLOGY_TEMPLATES_H

// Subsection "Rheology", for either parameter reader (see
// granulo/core/patterns_of.h): instantiated for deal.II's in rheology.cc
// and for granulo's own in the fit commands that start without deal.II.

#include <granulo/core/parameter_io.h>
#include <granulo/core/patterns_of.h>
#include <granulo/fem/rheology.h>

namespace granulo::fem
{
  template <typename Handler>
  void Rheology::declare_parameters(Handler &prm)
  {
    using P = core::PatternsOf<Handler>;
    prm.enter_subsection("Rheology");
    prm.declare_entry("Model", "nonlocal", P::Selection("local|nonlocal"),
                      "local: mu(I) rheology, rigid where mu < mu_s "
                      "(regularised, see Local regularisation). nonlocal: "
                      "non-local granular fluidity with cooperativity "
                      "length xi.");
    prm.declare_entry("Local law", "linear", P::Selection("jop|linear"),
                      "jop: mu = mu_s + (mu_2 - mu_s)/(I_0/I + 1) "
                      "(Jop-Forterre-Pouliquen). linear: mu = mu_s + b I "
                      "(Henann-Kamrin). b = (mu_2 - mu_s)/I_0 links the two.");
    prm.declare_entry("mu_s", "0.3819", P::Double(0., 10.),
                      "Static (yield) stress ratio mu_s [-].");
    prm.declare_entry("mu_2", "0.6435", P::Double(0., 10.),
                      "Limiting stress ratio mu_2 of the Jop law [-], "
                      "mu_2 > mu_s.");
    prm.declare_entry("I_0", "0.279", P::Double(0.),
                      "Reference inertial number I_0 of the Jop law [-], > 0.");
    prm.declare_entry("b", "0.9377", P::Double(0.),
                      "Slope b of the linear law mu = mu_s + b I [-], > 0.");
    prm.declare_entry("Nonlocal amplitude", "0.48", P::Double(0.),
                      "A in xi = A d |mu - mu_s|^(-nu) [-], > 0 "
                      "(Henann-Kamrin glass beads: 0.48).");
    prm.declare_entry("Cooperativity exponent", "0.5", P::Double(0., 2.),
                      "nu in xi = A d |mu - mu_s|^(-nu) [-], 0 < nu <= 2.");
    prm.declare_entry("Maximum packing fraction", "0.595", P::Double(0., 1.),
                      "phi_max in phi(I) = phi_max - (phi_max - phi_min) I, "
                      "used in post-processing only [-].");
    prm.declare_entry("Minimum packing fraction", "0.557", P::Double(0., 1.),
                      "phi_min in phi(I) [-].");
    prm.declare_entry("Stress ratio smoothing", "1e-9", P::Double(0., 1e-3),
                      "eps in |mu - mu_s| ~ sqrt((mu - mu_s)^2 + eps^2) inside "
                      "1/xi^2, which makes the Jacobian continuous at mu_s "
                      "[-], 0 <= eps <= 1e-3.");
    prm.declare_entry("Jop cap", "1e-6", P::Double(0., 0.1),
                      "Jop law: I(mu) continues linearly above "
                      "mu_2 - cap (mu_2 - mu_s), so Newton iterates that "
                      "overshoot mu_2 stay finite [-]. A solution that "
                      "reaches the cap is reported as not converged.");
    prm.declare_entry("Local regularisation", "1e-8", P::Double(0., 1.),
                      "Local model: inertial number I_reg of the yield-stress "
                      "regularisation mu_reg = mu(I) I/sqrt(I^2 + I_reg^2) "
                      "[-]. The solver reaches it by continuation from 1e-2; "
                      "it is reported in summary.json.");
    prm.leave_subsection();
  }

  template <typename Handler>
  void Rheology::parse_parameters(Handler &prm, const std::string &filename)
  {
    using core::require;
    prm.enter_subsection("Rheology");
    model  = prm.get("Model") == "local" ? Model::local : Model::nonlocal;
    law    = prm.get("Local law") == "jop" ? Law::jop : Law::linear;
    mu_s   = prm.get_double("mu_s");
    mu_2   = prm.get_double("mu_2");
    I_0    = prm.get_double("I_0");
    b      = prm.get_double("b");
    A      = prm.get_double("Nonlocal amplitude");
    nu     = prm.get_double("Cooperativity exponent");
    phi_max = prm.get_double("Maximum packing fraction");
    phi_min = prm.get_double("Minimum packing fraction");
    stress_ratio_smoothing = prm.get_double("Stress ratio smoothing");
    jop_cap                = prm.get_double("Jop cap");
    local_regularisation   = prm.get_double("Local regularisation");
    prm.leave_subsection();

    require(mu_s > 0, filename, "Rheology/mu_s", "must be > 0");
    require(mu_2 > mu_s, filename, "Rheology/mu_2",
            "must be larger than mu_s (" + std::to_string(mu_s) + ")");
    require(I_0 > 0, filename, "Rheology/I_0", "must be > 0");
    require(b > 0, filename, "Rheology/b", "must be > 0");
    require(model == Model::local || A > 0, filename,
            "Rheology/Nonlocal amplitude", "must be > 0");
    require(nu > 0, filename, "Rheology/Cooperativity exponent",
            "must be > 0");
    require(phi_min <= phi_max, filename, "Rheology/Minimum packing fraction",
            "must not exceed Maximum packing fraction");
    require(model == Model::nonlocal || local_regularisation > 0, filename,
            "Rheology/Local regularisation", "must be > 0 for the local model");
  }
} // namespace granulo::fem

#endif
