#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/fem/commands.h>
#include <granulo/fem/output_files.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fem/timing.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <optional>
#include <filesystem>
#include <memory>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace granulo::fem
{
  namespace
  {
    /// Process 0 of a distributed run writes the results; the others
    /// print nothing (their std::cout is silenced while they run).
    class SilenceOtherProcesses
    {
    public:
      explicit SilenceOtherProcesses(const bool silent)
      {
        if (silent)
          saved = std::cout.rdbuf(nullptr);
      }
      ~SilenceOtherProcesses()
      {
        if (saved)
          std::cout.rdbuf(saved);
      }

    private:
      std::streambuf *saved = nullptr;
    };

    /// The phases timed so far (timing.h) on every process, for
    /// summary.json: {phase: {"calls": n, "wall_s": [...], "cpu_s": [...]}}
    /// with one entry per process, and the age of process 0.
    nlohmann::json timing_summary(const bool parallel)
    {
      std::vector<std::string> names;
      for (const auto &p : timing::phases())
        names.push_back(p.first);
      if (parallel)
        names = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, names, 0);
      std::vector<double> mine;
      for (const auto &name : names)
        {
          const auto it = timing::phases().find(name);
          const timing::Phase p =
            it == timing::phases().end() ? timing::Phase() : it->second;
          mine.insert(mine.end(),
                      {p.wall_s, p.cpu_s, static_cast<double>(p.calls)});
        }
      const auto all =
        parallel ? dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, mine) :
                   std::vector<std::vector<double>>{mine};
      nlohmann::json phases;
      for (std::size_t k = 0; k < names.size(); ++k)
        {
          nlohmann::json wall = nlohmann::json::array(),
                         cpu  = nlohmann::json::array();
          for (const auto &process : all)
            {
              wall.push_back(process[3 * k]);
              cpu.push_back(process[3 * k + 1]);
            }
          phases[names[k]] = {{"calls", all[0][3 * k + 2]},
                              {"wall_s", wall},
                              {"cpu_s", cpu}};
        }
      return {{"phases", phases},
              {"process_age_s", timing::process_age_s()}};
    }

    template <int dim>
    int run_solve(const ProblemParameters  &p,
                  dealii::ParameterHandler &prm,
                  const std::string        &prm_file)
    {
      const bool mpi = dealii::Utilities::MPI::job_supports_mpi() &&
                       dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1;
      if (dim == 1 && mpi)
        throw core::InputError(
          prm_file + ": Dimension = 1 is solved serially: run granulo solve "
                     "without mpirun (the distributed solver is 2D)");
      SteadySolver<dim> solver(p);
      const bool        parallel = solver.distributed();
      const bool        root =
        !parallel ||
        dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      const SilenceOtherProcesses silence(!root);

      // The output folder is checked, made and committed by process 0; the
      // others learn its staging path (for their part of the VTU) or its
      // error, so that every process stops with the same message.
      std::unique_ptr<core::StagedOutputDirectory> staged;
      std::string                                  staging, error;
      if (root)
        try
          {
            staged  = std::make_unique<core::StagedOutputDirectory>(
              p.output_directory);
            staging = staged->file("");
          }
        catch (const core::InputError &e)
          {
            error = e.what();
          }
      if (parallel)
        {
          error   = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, error, 0);
          staging = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, staging, 0);
        }
      if (!error.empty())
        throw core::InputError(error);
      const auto file = [&](const std::string &name) {
        return (std::filesystem::path(staging) / name).string();
      };

      {
        const timing::Scope scope("setup");
        solver.setup();
      }
      std::cout << "granulo solve " << prm_file << ": " << dim << "D "
                << (p.coordinate_system == CoordinateSystem::axisymmetric ?
                      "axisymmetric" :
                      "cartesian")
                << ", " << p.rheology.model_name() << " model, "
                << p.rheology.law_name() << " law, degree "
                << p.discretization.degree << ", " << solver.n_dofs()
                << " unknowns";
      if (parallel)
        std::cout << ", distributed over "
                  << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
                  << " MPI processes";
      std::cout << std::endl;
      const SolveReport report = [&]() {
        const timing::Scope scope("solve");
        return solver.solve();
      }();
      if (!report.converged)
        throw core::SolveError(prm_file + ": " + report.failure_reason +
                               "; no output written");

      const bool axisymmetric =
        p.coordinate_system == CoordinateSystem::axisymmetric;
      std::optional<timing::Scope> post_scope(std::in_place,
                                              "post-processing and output");
      const auto loads = [&]() {
        const timing::Scope scope("post-processing and output/wall loads");
        return solver.wall_loads();
      }();
      nlohmann::json summary = output_files::summary(solver, report);

      // Every process takes part in the post-processing (it is collective
      // on a distributed mesh); process 0 writes the files.
      if (root)
        {
          std::ofstream out(file("parameters.prm"));
          prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::PRM);
          core::close_checked(out, file("parameters.prm"));
        }
      std::optional<timing::Scope> profile_scope(
        std::in_place, "post-processing and output/profiles");
      const auto top = solver.profile();
      if (root)
        output_files::write_profile_csv(file("profile.csv"), top, axisymmetric);
      if constexpr (dim == 2)
        {
          // radial profiles one grain above the bottom and at mid-height, at
          // the radii of the top profile
          // (both in one batch: on a distributed mesh each batch sets up
          // its own search structures)
          const auto &g = p.geometry;
          const std::vector<std::pair<std::string, double>> heights = {
            {"profile_bottom.csv", output_files::bottom_profile_height(p)},
            {"profile_mid_height.csv",
             output_files::mid_height_profile_height(p)}};
          std::vector<dealii::Point<2>> points;
          for (const auto &h : heights)
            for (const auto &v : top)
              points.emplace_back(std::clamp(v.coordinate, g.inner_radius,
                                             g.outer_radius),
                                  h.second);
          const auto all = solver.point_values(points);
          for (std::size_t k = 0; k < heights.size(); ++k)
            {
              // a cell read from a mesh file need not hold every radius at
              // this height: such points are left out
              std::vector<PointValues> values;
              for (std::size_t i = 0; i < top.size(); ++i)
                if (all[k * top.size() + i])
                  values.push_back(*all[k * top.size() + i]);
              if (root)
                output_files::write_profile_csv(file(heights[k].first), values,
                                                axisymmetric);
            }
          profile_scope.reset();
          const timing::Scope scope("post-processing and output/vtu");
          solver.write_vtu(staging);
        }
      profile_scope.reset();
      post_scope.reset();
      summary["timing"] = timing_summary(parallel);
      if (root)
        {
          std::ofstream out(file("summary.json"));
          out << summary.dump(2) << '\n';
          core::close_checked(out, file("summary.json"));
          staged->commit();
        }
      if (parallel)
        // no process reports success before the results are in place
        MPI_Barrier(MPI_COMM_WORLD);

      std::cout << "converged in " << report.iterations << " iterations, "
                << std::defaultfloat << std::setprecision(4)
                << report.wall_time_s << " s; results in "
                << (staged ? staged->target() : p.output_directory)
                << std::endl;
      if (!report.refinement_stopped.empty())
        std::cout << "  note: " << report.refinement_stopped << std::endl;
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
