#include <granulo/core/output_directory.h>
#include <granulo/fem/output_files.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>

namespace granulo::fem::output_files
{
  void write_profile_csv(const std::string              &file,
                         const std::vector<PointValues> &profile,
                         const bool                      axisymmetric)
  {
    std::ofstream out(file);
    out << std::setprecision(12);
    out << (axisymmetric ? "r,omega,v_theta" : "y,v_x")
        << ",g,mu,I,P,gamma_dot,phi,mu_pointwise\n";
    for (const auto &v : profile)
      {
        out << v.coordinate << ',' << v.omega;
        if (axisymmetric)
          out << ',' << v.velocity;
        out << ',' << v.g << ',' << v.mu << ',' << v.I << ',' << v.P << ','
            << v.gamma_dot << ',' << v.phi << ',' << v.mu_pointwise << '\n';
      }
    core::close_checked(out, file);
  }

  double bottom_profile_height(const ProblemParameters &p)
  {
    return std::min(p.material.grain_diameter, 0.5 * p.geometry.height);
  }

  double mid_height_profile_height(const ProblemParameters &p)
  {
    return 0.5 * p.geometry.height;
  }

  namespace
  {
    template <int dim>
    nlohmann::json wall_stress_ratios(const SteadySolver<dim> &solver)
    {
      nlohmann::json mu;
      if constexpr (dim == 1)
        {
          const auto &g      = solver.parameters().geometry;
          const bool  planar = g.type == GeometryParameters::Type::plane_shear;
          const double a     = planar ? 0. : g.inner_radius;
          const double b     = planar ? g.height : g.outer_radius;
          const auto   walls = solver.walls();
          mu[walls[0].first] = solver.point_values(dealii::Point<1>(a)).mu;
          mu[walls[1].first] = solver.point_values(dealii::Point<1>(b)).mu;
        }
      else if (solver.parameters().geometry.type == GeometryParameters::Type::mesh_file)
        return mu; // the walls of a mesh have no fixed sampling points (README)
      else
        {
          const auto  &g = solver.parameters().geometry;
          const double z = 0.5 * g.height;
          mu["inner"] =
            solver.point_values(dealii::Point<2>(g.inner_radius, z)).mu;
          mu["outer"] =
            solver.point_values(dealii::Point<2>(g.outer_radius, z)).mu;
          const double r = 0.5 * (g.inner_radius + g.outer_radius);
          if (solver.parameters().boundary.rough_bottom)
            mu["bottom"] = solver.point_values(dealii::Point<2>(r, 0.)).mu;
          if (solver.parameters().boundary.top_plate)
            mu["top"] =
              solver.point_values(dealii::Point<2>(r, g.height)).mu;
        }
      return mu;
    }
  } // namespace

  template <int dim>
  nlohmann::json summary(const SteadySolver<dim> &solver,
                         const SolveReport       &report)
  {
    const auto &p = solver.parameters();
    const bool  axisymmetric =
      p.coordinate_system == CoordinateSystem::axisymmetric;
    const auto loads = solver.wall_loads();

    nlohmann::json summary;
    summary["converged"]         = report.converged;
    summary["newton_iterations"] = report.iterations;
    summary["nonlinear_method"] =
      p.solver.method == NonlinearSolverParameters::Method::picard &&
          solver.nonlocal() ?
        "picard" :
        "newton";
    summary["residual_history"] = report.residual_history;
    summary["step_lengths"]     = report.step_lengths;
    summary["n_dofs"]           = solver.n_dofs();
    summary["linear_solves"]    = report.linear_solves;
    if (solver.nonlocal())
      summary["stress_level_shooting"] = {
        {"used", report.from_shooting},
        {"speed_evaluations", report.shooting_evaluations}};
    summary["wall_time_s"] = report.wall_time_s;
    summary["model"]       = p.rheology.model_name();
    summary["local_law"]   = p.rheology.law_name();
    summary[axisymmetric ? "torques" : "wall_shear_stress"] = loads;
    summary["torque_units"] =
      axisymmetric ? (dim == 1 ? "N m per m of height" : "N m") : "Pa";
    summary["mu_wall"] = wall_stress_ratios(solver);
    nlohmann::json reg;
    if (solver.nonlocal())
      {
        reg["stress_ratio_smoothing"] = p.rheology.stress_ratio_smoothing;
        if (p.rheology.law == Rheology::Law::jop)
          reg["jop_cap"] = p.rheology.jop_cap;
      }
    else
      {
        reg["local_regularisation_I"] = p.rheology.local_regularisation;
        reg["continuation_stages"]    = report.continuation_stages;
      }
    summary["regularisation"] = reg;
    if constexpr (dim == 2)
      {
        // the pressure field and the free-surface treatment
        const Physics<dim> physics(p);
        nlohmann::json     pressure;
        pressure["field"] = "P = max(P_top + phi rho_s g (H - z), P_floor)";
        pressure["top_Pa"] = physics.top_pressure();
        pressure["bottom_Pa"] =
          physics.pressure(dealii::Point<dim>(p.geometry.inner_radius, 0.));
        pressure["floor_Pa"]     = p.loading.pressure_floor;
        pressure["top_surface"]  = p.boundary.top_plate ? "plate" : "free";
        pressure["surcharge_Pa"] = physics.surcharge();
        pressure["surcharge_phi_rho_s_g_d"] =
          physics.surcharge() > 0 ? p.loading.surcharge : 0.;
        summary["pressure"] = pressure;
        nlohmann::json mesh;
        mesh["refinement"] =
          p.mesh_refinement.adaptive() ? "adaptive" : "fixed";
        mesh["cycles"] = nlohmann::json::array();
        for (const auto &c : report.mesh_cycles)
          mesh["cycles"].push_back(
            {{"n_cells", c.n_cells},
             {"n_dofs", c.n_dofs},
             {"newton_iterations", c.iterations},
             {"from_previous_mesh", c.from_previous_mesh},
             {"tolerance", c.tolerance},
             {"wall_time_s", c.wall_time_s}});
        if (!report.refinement_stopped.empty())
          mesh["refinement_stopped"] = report.refinement_stopped;
        summary["mesh"] = mesh;
        summary["junction_ramp_width_m"] =
          p.boundary.junction_ramp_width * p.material.grain_diameter;
      }
    return summary;
  }

  template nlohmann::json summary(const SteadySolver<1> &, const SolveReport &);
  template nlohmann::json summary(const SteadySolver<2> &, const SolveReport &);
} // namespace granulo::fem::output_files
