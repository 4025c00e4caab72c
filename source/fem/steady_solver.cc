#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/grid/tria.h>

#include <granulo/core/input_error.h>
#include <granulo/fem/continuation.h>
#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/distributed_postprocessing.h>
#include <granulo/fem/distributed_problem.h>
#include <granulo/fem/fluidity_predictor.h>
#include <granulo/fem/mesh_refinement.h>
#include <granulo/fem/newton.h>
#include <granulo/fem/picard.h>
#include <granulo/fem/postprocessing.h>
#include <granulo/fem/scene.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fem/stress_level_shooting.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <iostream>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    /// 2D on more than one MPI process, or when asked for: the distributed
    /// problem.
    bool use_distributed_mesh(const ProblemParameters &p)
    {
      if (p.dimension != 2)
        return false;
      const bool mpi = Utilities::MPI::job_supports_mpi();
      if (p.parallel.always_distributed && !mpi)
        throw core::InputError(
          "Parallel/Distributed mesh = always needs MPI: start granulo with "
          "mpirun (mpirun -np 1 granulo solve ... for one process)");
      if (p.parallel.always_distributed)
        return true;
      return mpi && Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1;
    }

    /// The distributed problem behind a NonlinearProblem (2D only).
    DistributedProblem<2> &as_distributed(NonlinearProblem &p)
    {
      return static_cast<DistributedProblem<2> &>(p);
    }
  } // namespace

  template <int dim>
  SteadySolver<dim>::SteadySolver(const ProblemParameters &parameters)
    : params(parameters)
    , scene(make_scene<dim>(params))
    , physics(std::make_unique<Physics<dim>>(params))
  {
    if constexpr (dim == 2)
      if (use_distributed_mesh(params))
        {
          distributed_problem = std::make_unique<DistributedProblem<2>>(
            params, *physics, *scene, MPI_COMM_WORLD);
          return;
        }
    problem = std::make_unique<DiscreteProblem<dim>>(params, *physics, *scene);
  }

  template <int dim>
  SteadySolver<dim>::~SteadySolver() = default;

  template <int dim>
  NonlinearProblem &SteadySolver<dim>::nonlinear_problem()
  {
    if (distributed_problem)
      return *distributed_problem;
    return *problem;
  }

  template <int dim>
  void SteadySolver<dim>::reset_linear_solves()
  {
    if (distributed_problem)
      as_distributed(*distributed_problem).reset_linear_solves();
    else
      problem->reset_linear_solves();
  }

  template <int dim>
  void SteadySolver<dim>::setup()
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        {
          as_distributed(*distributed_problem).setup();
          distributed_problem->set_initial_guess();
          return;
        }
    problem->setup();
    problem->set_initial_guess();
  }

  template <int dim>
  unsigned int SteadySolver<dim>::n_dofs() const
  {
    if (distributed_problem)
      return as_distributed(*distributed_problem).dofs().n_dofs();
    return problem->dofs().n_dofs();
  }

  template <int dim>
  unsigned int SteadySolver<dim>::n_cells() const
  {
    if (distributed_problem)
      return as_distributed(*distributed_problem)
        .dofs()
        .get_triangulation()
        .n_global_active_cells();
    return problem->dofs().get_triangulation().n_active_cells();
  }

  template <int dim>
  Vector<double> &SteadySolver<dim>::solution_vector()
  {
    return nonlinear_problem().solution();
  }

  template <int dim>
  std::vector<std::pair<std::string, unsigned int>>
  SteadySolver<dim>::walls() const
  {
    return scene->walls();
  }

  template <int dim>
  void SteadySolver<dim>::assemble(const bool with_jacobian)
  {
    auto &R = problem->residual_vector();
    if (with_jacobian)
      problem->assemble_jacobian(problem->solution(), Frozen::none, R);
    else
      problem->assemble_residual(problem->solution(), Frozen::none, R);
  }

  template <int dim>
  Vector<double> SteadySolver<dim>::unconstrained_residual() const
  {
    Vector<double> R(n_dofs());
    physics->template assemble<SparseMatrix<double>>(
      problem->dofs(), problem->fe(), problem->solution(), nullptr, nullptr, R,
      static_cast<const Vector<double> *>(nullptr), problem->rigid_lift());
    return R;
  }

  template <int dim>
  void SteadySolver<dim>::unconstrained_jacobian(SparseMatrix<double> &J) const
  {
    J.reinit(problem->sparsity());
    Vector<double> R(n_dofs());
    physics->assemble(problem->dofs(), problem->fe(), problem->solution(),
                      nullptr, &J, R,
                      static_cast<const Vector<double> *>(nullptr),
                      problem->rigid_lift());
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve()
  {
    if (dim == 2 && params.mesh_refinement.adaptive())
      return solve_adaptively();
    return solve_on_current_mesh();
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_adaptively()
  {
    // Each mesh starts from the solution of the one before, carried over by
    // SolutionTransfer: Newton then needs a few iterations, instead of the
    // continuation from the initial guess that the first (coarse) mesh
    // needs. If Newton fails from it, the configured strategy is run from
    // the initial guess on that mesh.
    //
    // Every mesh but the last is solved to the Intermediate tolerance only.
    Timer               timer;
    const auto         &refinement = params.mesh_refinement;
    const auto         &sp         = params.solver;
    const double        final_tolerance = sp.tolerance;
    const double        intermediate_tolerance =
      refinement.intermediate_tolerance > 0 ?
        std::max(refinement.intermediate_tolerance, final_tolerance) :
        final_tolerance;
    double tolerance =
      refinement.cycles > 0 ? intermediate_tolerance : final_tolerance;
    SolveReport         total      = solve_on_current_mesh(tolerance);
    NonlinearProblem   &nl         = nonlinear_problem();
    const auto          record     = [&](const SolveReport &r, const bool carried) {
      MeshCycle c;
      c.n_cells            = n_cells();
      c.n_dofs             = n_dofs();
      c.iterations         = r.iterations;
      c.from_previous_mesh = carried;
      c.tolerance          = tolerance;
      c.wall_time_s        = r.wall_time_s;
      total.mesh_cycles.push_back(c);
    };
    record(total, false);
    unsigned int linear_solves = total.linear_solves;
    // The mesh whose record is the last one becomes the last mesh (the cell
    // budget stops the refinement, or a refined mesh was undone): Newton
    // from its solution to the final tolerance, at most max_iterations;
    // if that fails and from_initial_guess_too, its configured strategy
    // from the initial guess (Newton from a state converged to the
    // intermediate tolerance can stall short of the final one: A = 0.05,
    // at 2.1e-3 from 1e-2). Its iterations go to that mesh's record.
    auto finish_on_last_mesh = [&](const unsigned int max_iterations,
                                   const bool         from_initial_guess_too,
                                   const Timer       &timer) {
      reset_linear_solves();
      SolveReport r =
        newton::iterate(nl, final_tolerance, max_iterations, true);
      linear_solves += nl.linear_solves();
      unsigned int iterations = r.iterations;
      if (!r.converged && from_initial_guess_too)
        {
          if (nl.verbose())
            std::cout << "  Newton on it failed (" << r.failure_reason
                      << "); the configured strategy from the initial guess"
                      << std::endl;
          append_stage(total, r);
          nl.set_initial_guess();
          r = solve_on_current_mesh(final_tolerance);
          linear_solves += r.linear_solves;
          iterations += r.iterations;
        }
      append_stage(total, r);
      total.converged      = r.converged;
      total.failure_reason = r.failure_reason;
      auto &last           = total.mesh_cycles.back();
      last.iterations += iterations;
      last.tolerance   = final_tolerance;
      last.wall_time_s += timer.wall_time();
    };
    for (unsigned int cycle = 0;
         cycle < refinement.cycles && total.converged; ++cycle)
      {
        bool refined = false;
        if constexpr (dim == 2)
          {
            const timing::Scope scope("refinement");
            refined =
              distributed_problem ?
                mesh_refinement::refine(as_distributed(nl), refinement) :
                mesh_refinement::refine(*problem, refinement);
          }
        if (!refined)
          {
            // the cell budget is reached: this mesh is the last, and its
            // solution goes on to the final tolerance
            if (tolerance > final_tolerance)
              {
                tolerance = final_tolerance;
                Timer last_timer;
                finish_on_last_mesh(sp.max_iterations, false, last_timer);
              }
            break;
          }
        tolerance = cycle + 1 == refinement.cycles ? final_tolerance :
                                                     intermediate_tolerance;
        if (nl.verbose())
          std::cout << "  refinement cycle " << cycle + 1 << ": " << n_cells()
                    << " cells, " << n_dofs() << " unknowns" << std::endl;
        Timer cycle_timer;
        reset_linear_solves();
        // the solution of the mesh before, as carried over (for a return to
        // that mesh if this one does not converge)
        NonlinearProblem::VectorType carried_over;
        nl.save(carried_over);
        // omega first, at the carried-over ln g (one linear solve: the
        // omega equation is linear in omega at fixed g). The transfer
        // leaves an omega residual of 10-34 in the scaled measure on the
        // first refined mesh, and Newton's full first step from it can
        // throw ln g off: at H = 68 mm (deep fill) Newton from the
        // carried-over solution then failed after 20 iterations and that
        // mesh was solved again from the initial guess (69 iterations in
        // all); with omega solved first it converges in 4 (32 in all;
        // H = 10 / 50 mm 23 -> 21 / 34 -> 31, the example 25 as before, the
        // same meshes and torques to 1e-14).
        if (nl.nonlocal())
          {
            NonlinearProblem::VectorType carried;
            nl.save(carried);
            if (!fluidity_predictor::solve_velocity_at_fixed_fluidity(nl))
              nl.restore(carried);
          }
        SolveReport r = newton::iterate(nl, tolerance,
                                        sp.max_iterations, true);
        r.wall_time_s   = cycle_timer.wall_time();
        bool carried    = true;
        linear_solves += nl.linear_solves();
        if (!r.converged)
          {
            if (nl.verbose())
              std::cout << "  Newton from the carried-over solution failed ("
                        << r.failure_reason
                        << "); the configured strategy from the initial guess"
                        << std::endl;
            append_stage(total, r);
            nl.set_initial_guess();
            r       = solve_on_current_mesh(tolerance);
            carried = false;
            linear_solves += r.linear_solves;
          }
        if (!r.converged && problem)
          {
            // A refined mesh on which neither start converges ends the
            // refinement: back to the mesh before (its solution comes back
            // exactly), which is the last and goes on to the final
            // tolerance. At A = 0.05 (thin layers ~ A d = 15 um, unresolved
            // by cells of 0.5 - 1 mm) the first refined mesh of the
            // split-bottom example has no path below A = 0.088 (the
            // continuation stalls there from the initial guess and from
            // the start mesh's converged stages carried over), while the
            // start mesh converges.
            append_stage(total, r);
            const std::string why = r.failure_reason;
            nl.restore(carried_over);
            if (problem->undo_last_refinement())
              {
                if (nl.verbose())
                  std::cout << "  refinement cycle " << cycle + 1
                            << " did not converge (" << why
                            << "): back to the mesh before, " << n_cells()
                            << " cells, " << n_dofs()
                            << " unknowns, the last" << std::endl;
                tolerance = final_tolerance;
                finish_on_last_mesh(std::min(sp.max_iterations, 30u), true,
                                    cycle_timer);
                total.refinement_stopped =
                  "refinement cycle " + std::to_string(cycle + 1) +
                  " did not converge (" + why +
                  "): the mesh before it is the last";
                break;
              }
            total.converged      = false;
            total.failure_reason = why;
            break;
          }
        append_stage(total, r);
        total.converged      = r.converged;
        total.failure_reason = r.failure_reason;
        record(r, carried);
      }
    if (total.converged && physics->hit_jop_cap)
      {
        total.converged = false;
        total.failure_reason =
          "the stress ratio reached the Jop cap just below mu_2 on a refined "
          "mesh: the imposed wall speed needs mu >= mu_2 (reduce the speed or "
          "raise mu_2)";
      }
    total.linear_solves = linear_solves;
    total.wall_time_s   = timer.wall_time();
    return total;
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_on_current_mesh(const double tolerance)
  {
    Timer timer;
    reset_linear_solves();
    NonlinearProblem    &nl       = nonlinear_problem();
    auto                &solution = nl.solution();
    NonlinearSolverParameters sp  = params.solver;
    if (tolerance >= 0)
      sp.tolerance = tolerance;
    SolveReport          report;
    const Vector<double> plain_guess = solution;
    unsigned int         evaluations = 0;
    const bool           shot =
      problem && nonlocal() && sp.shooting &&
      shoot_stress_level(*problem, evaluations);
    if (!shot)
      solution = plain_guess;
    bool fell_back = false;
    if (!nonlocal())
      report = continuation::solve_local(nl, sp,
                                         params.rheology.local_regularisation);
    else if (sp.method == NonlinearSolverParameters::Method::picard)
      report = picard::solve(nl, sp);
    else if (shot)
      {
        // From the shot state Newton needs 2-8 iterations; a stage's budget,
        // then the continuation from the plain initial guess.
        report = newton::iterate(nl, sp.tolerance,
                                 std::min(sp.max_iterations, 30u), true);
        if (!report.converged && report.iterations < sp.max_iterations)
          {
            if (nl.verbose())
              std::cout << "  Newton from the shooting state failed ("
                        << report.failure_reason
                        << "); continuation from the initial guess" << std::endl;
            solution = plain_guess;
            // the iterations spent count against Maximum iterations
            NonlinearSolverParameters remaining = sp;
            remaining.max_iterations -= report.iterations;
            const SolveReport fallback = continuation::solve_nonlocal(
              nl, remaining, params.rheology.A,
              params.material.grain_diameter);
            append_stage(report, fallback);
            report.converged           = fallback.converged;
            fell_back                  = true;
            report.failure_reason      = fallback.failure_reason;
            report.continuation_stages = fallback.continuation_stages;
          }
      }
    else
      // 2D: a rejected prediction does not mean that the step is too long
      // (the stress is not nearly frozen when A changes, as it is in 1D):
      // Newton is run from the unpredicted state. A stage before the last
      // only needs to bring the next one into Newton's reach: 1e-2 in 2D
      // saves 4-7 of its iterations (split-bottom example 24 -> 20, thesis
      // cell 17 -> 10); 1D keeps 1e-6 (its references and counts).
      report = continuation::solve_nonlocal(nl, sp, params.rheology.A,
                                            params.material.grain_diameter,
                                            dim == 1, dim == 1 ? 1e-6 : 1e-2);
    report.from_shooting        = shot && !fell_back;
    report.shooting_evaluations = evaluations;
    if (report.converged && physics->hit_jop_cap)
      {
        report.converged = false;
        report.failure_reason =
          "the stress ratio reached the Jop cap just below mu_2: the imposed "
          "wall speed needs mu >= mu_2 (reduce the speed or raise mu_2)";
      }
    report.wall_time_s   = timer.wall_time();
    report.linear_solves = nl.linear_solves();
    return report;
  }

  template <int dim>
  SolveReport SteadySolver<dim>::resolve(const Rheology    &rheology,
                                         const Start        start,
                                         const unsigned int warm_iterations)
  {
    const Rheology &old = params.rheology;
    AssertThrow(rheology.model == old.model && rheology.law == old.law &&
                  rheology.d == old.d && rheology.rho_s == old.rho_s,
                ExcMessage("SteadySolver::resolve changes the fitted parameters only "
                           "(the model, law and grains need a new solver)"));
    params.rheology = rheology;
    NonlinearProblem &nl = nonlinear_problem();
    SolveReport       warm;
    if (start == Start::current_solution && warm_iterations > 0)
      {
        Timer timer;
        reset_linear_solves();
        // One step whatever the residual (tolerance 0): a finite-difference
        // Jacobian perturbs a parameter by 1e-6, which can leave the old
        // solution within the tolerance of the new problem.
        double       norm  = 0;
        const double alpha = newton::step(nl, Frozen::none, 0., norm);
        warm.residual_history.push_back(norm);
        if (alpha > 0)
          {
            warm.iterations = 1;
            warm.step_lengths.push_back(alpha);
            const SolveReport rest = newton::iterate(
              nl, params.solver.tolerance, warm_iterations - 1, true);
            append_stage(warm, rest);
            warm.converged      = rest.converged && !physics->hit_jop_cap;
            warm.failure_reason = rest.failure_reason;
          }
        warm.wall_time_s   = timer.wall_time();
        warm.linear_solves = nl.linear_solves();
        if (warm.converged)
          {
            warm.warm_start = true;
            return warm;
          }
        if (params.solver.verbose)
          std::cout << "  warm start failed (" << warm.failure_reason
                    << "); configured start" << std::endl;
      }
    nl.set_initial_guess();
    SolveReport report = solve();
    // the warm attempt's cost counts
    report.wall_time_s += warm.wall_time_s;
    report.linear_solves += warm.linear_solves;
    return report;
  }

  template <int dim>
  std::map<std::string, double> SteadySolver<dim>::wall_loads() const
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        return distributed_postprocessing::wall_loads(
          as_distributed(*distributed_problem));
    return postprocessing::wall_loads(*problem);
  }

  template <int dim>
  PointValues SteadySolver<dim>::point_values(const Point<dim> &p) const
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        return distributed_postprocessing::point_values(
          as_distributed(*distributed_problem), p);
    return postprocessing::point_values(*problem, p);
  }

  template <int dim>
  std::vector<std::optional<PointValues>>
  SteadySolver<dim>::point_values(const std::vector<Point<dim>> &points) const
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        return distributed_postprocessing::point_values(
          as_distributed(*distributed_problem), points);
    std::vector<std::optional<PointValues>> values;
    for (const auto &p : points)
      try
        {
          values.emplace_back(postprocessing::point_values(*problem, p));
        }
      catch (const ExceptionBase &)
        {
          values.emplace_back(); // outside the mesh
        }
    return values;
  }

  template <int dim>
  std::vector<PointValues> SteadySolver<dim>::profile() const
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        return distributed_postprocessing::profile(
          as_distributed(*distributed_problem));
    return postprocessing::profile(*problem);
  }

  template <int dim>
  void SteadySolver<dim>::write_vtu(const std::string &directory) const
  {
    if constexpr (dim == 2)
      if (distributed_problem)
        {
          const auto &distributed = as_distributed(*distributed_problem);
          if (params.output_3d_view &&
              Utilities::MPI::this_mpi_process(distributed.communicator()) == 0)
            std::cerr << "granulo: Output/3D view is written by serial runs "
                         "only (a distributed mesh has none): not written"
                      << std::endl;
          return distributed_postprocessing::write_vtu(distributed, directory);
        }
    postprocessing::write_vtu(*problem, directory);
  }

  template class SteadySolver<1>;
  template class SteadySolver<2>;
} // namespace granulo::fem
