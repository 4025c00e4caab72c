#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/commands.h>
#include <granulo/fem/output_files.h>
#include <granulo/fem/steady_solver.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace granulo::fem
{
  namespace
  {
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
      const auto           loads   = solver.wall_loads();
      const nlohmann::json summary = output_files::summary(solver, report);

      {
        std::ofstream out(output.file("parameters.prm"));
        prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::PRM);
        core::close_checked(out, output.file("parameters.prm"));
      }
      output_files::write_profile_csv(output.file("profile.csv"),
                                      solver.profile(), axisymmetric);
      if constexpr (dim == 2)
        {
          // radial profiles one grain above the bottom and at mid-height, at
          // the radii of the top profile
          const auto  &g   = p.geometry;
          const auto   top = solver.profile();
          const double z_bottom =
            std::min(p.material.grain_diameter, 0.5 * g.height);
          for (const auto &[name, z] :
               std::vector<std::pair<std::string, double>>{
                 {"profile_bottom.csv", z_bottom},
                 {"profile_mid_height.csv", 0.5 * g.height}})
            {
              std::vector<PointValues> values;
              for (const auto &v : top)
                {
                  const double r = std::clamp(v.coordinate, g.inner_radius,
                                              g.outer_radius);
                  // a cell read from a mesh file need not hold every
                  // radius at this height: such points are left out
                  try
                    {
                      values.push_back(
                        solver.point_values(dealii::Point<2>(r, z)));
                    }
                  catch (const dealii::ExceptionBase &)
                    {}
                }
              output_files::write_profile_csv(output.file(name), values,
                                              axisymmetric);
            }
          solver.write_vtu(output.file(""));
        }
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
