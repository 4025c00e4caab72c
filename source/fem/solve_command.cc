#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/commands.h>
#include <granulo/fem/steady_solver.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iomanip>
#include <iostream>

namespace granulo::fem
{
  namespace
  {
    void write_profile_csv(const std::string              &file,
                           const std::vector<PointValues> &profile,
                           const bool                      axisymmetric)
    {
      std::ofstream out(file);
      out << std::setprecision(12);
      out << (axisymmetric ? "r,omega,v_theta" : "y,v_x")
          << ",g,mu,I,P,gamma_dot,phi\n";
      for (const auto &v : profile)
        {
          out << v.coordinate << ',' << v.omega;
          if (axisymmetric)
            out << ',' << v.velocity;
          out << ',' << v.g << ',' << v.mu << ',' << v.I << ',' << v.P << ','
              << v.gamma_dot << ',' << v.phi << '\n';
        }
      core::close_checked(out, file);
    }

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
          mu[walls[0].first] =
            solver.point_values(dealii::Point<1>(a)).mu;
          mu[walls[1].first] =
            solver.point_values(dealii::Point<1>(b)).mu;
        }
      else
        {
          const auto &g = solver.parameters().geometry;
          const double z = 0.5 * g.height;
          mu["inner"] =
            solver.point_values(dealii::Point<2>(g.inner_radius, z)).mu;
          mu["outer"] =
            solver.point_values(dealii::Point<2>(g.outer_radius, z)).mu;
        }
      return mu;
    }

    template <int dim>
    int run_solve(const ProblemParameters  &p,
                  dealii::ParameterHandler &prm,
                  const std::string        &prm_file)
    {
      core::StagedOutputDirectory output(p.output_directory);
      SteadySolver<dim>           solver(p);
      solver.setup();
      std::cout << "granulo solve " << prm_file << ": " << dim << "D "
                << (p.coordinate_system == CoordinateSystem::axisymmetric ?
                      "axisymmetric" :
                      "cartesian")
                << ", " << p.rheology.model_name() << " model, "
                << p.rheology.law_name() << " law, degree "
                << p.discretization.degree << ", " << solver.n_dofs()
                << " unknowns" << std::endl;
      const SolveReport report = solver.solve();
      if (!report.converged)
        throw core::SolveError(prm_file + ": " + report.failure_reason +
                               "; no output written");

      const bool axisymmetric =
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
      summary["wall_time_s"]      = report.wall_time_s;
      summary["model"]            = p.rheology.model_name();
      summary["local_law"]        = p.rheology.law_name();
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

      {
        std::ofstream out(output.file("parameters.prm"));
        prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::PRM);
        core::close_checked(out, output.file("parameters.prm"));
      }
      write_profile_csv(output.file("profile.csv"), solver.profile(),
                        axisymmetric);
      if (dim == 2)
        solver.write_vtu(output.file(""));
      {
        std::ofstream out(output.file("summary.json"));
        out << summary.dump(2) << '\n';
        core::close_checked(out, output.file("summary.json"));
      }
      output.commit();

      std::cout << "converged in " << report.iterations << " iterations, "
                << std::defaultfloat << std::setprecision(4)
                << report.wall_time_s << " s; results in " << output.target()
                << std::endl;
      for (const auto &l : loads)
        std::cout << "  " << (axisymmetric ? "torque" : "wall shear stress")
                  << " on " << l.first << " wall: " << std::setprecision(8)
                  << l.second << " "
                  << summary["torque_units"].get<std::string>() << std::endl;
      return 0;
    }
  } // namespace

  core::Command make_solve_command()
  {
    core::Command c;
    c.name    = "solve";
    c.summary = "steady continuum solve (local mu(I) or non-local fluidity)";
    c.declare_parameters = &ProblemParameters::declare_parameters;
    c.run = [](dealii::ParameterHandler &prm, const std::string &prm_file) {
      ProblemParameters p;
      p.parse_parameters(prm, prm_file);
      return p.dimension == 1 ? run_solve<1>(p, prm, prm_file) :
                                run_solve<2>(p, prm, prm_file);
    };
    return c;
  }
} // namespace granulo::fem
