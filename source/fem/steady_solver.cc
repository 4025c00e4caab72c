#include <deal.II/base/timer.h>

#include <granulo/fem/continuation.h>
#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/newton.h>
#include <granulo/fem/picard.h>
#include <granulo/fem/postprocessing.h>
#include <granulo/fem/scene.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fem/stress_level_shooting.h>

#include <algorithm>
#include <iostream>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  SteadySolver<dim>::SteadySolver(const ProblemParameters &parameters)
    : params(parameters)
    , scene(make_scene<dim>(params))
    , physics(std::make_unique<Physics<dim>>(params))
    , problem(std::make_unique<DiscreteProblem<dim>>(params, *physics, *scene))
  {}

  template <int dim>
  SteadySolver<dim>::~SteadySolver() = default;

  template <int dim>
  void SteadySolver<dim>::setup()
  {
    problem->setup();
    problem->set_initial_guess();
  }

  template <int dim>
  unsigned int SteadySolver<dim>::n_dofs() const
  {
    return problem->dofs().n_dofs();
  }

  template <int dim>
  Vector<double> &SteadySolver<dim>::solution_vector()
  {
    return problem->solution();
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
    Timer timer;
    problem->reset_linear_solves();
    auto                &solution = problem->solution();
    const auto          &sp       = params.solver;
    SolveReport          report;
    const Vector<double> plain_guess = solution;
    unsigned int         evaluations = 0;
    const bool           shot =
      nonlocal() && sp.shooting && shoot_stress_level(*problem, evaluations);
    if (!shot)
      solution = plain_guess;
    bool fell_back = false;
    if (!nonlocal())
      report = continuation::solve_local(*problem, sp,
                                         params.rheology.local_regularisation);
    else if (sp.method == NonlinearSolverParameters::Method::picard)
      report = picard::solve(*problem, sp);
    else if (shot)
      {
        // From the shot state Newton needs 2-8 iterations; a stage's budget,
        // then the continuation from the plain initial guess.
        report = newton::iterate(*problem, sp.tolerance,
                                 std::min(sp.max_iterations, 30u), true);
        if (!report.converged && report.iterations < sp.max_iterations)
          {
            if (sp.verbose)
              std::cout << "  Newton from the shooting state failed ("
                        << report.failure_reason
                        << "); continuation from the initial guess" << std::endl;
            solution = plain_guess;
            // the iterations spent count against Maximum iterations
            NonlinearSolverParameters remaining = sp;
            remaining.max_iterations -= report.iterations;
            const SolveReport fallback = continuation::solve_nonlocal(
              *problem, remaining, params.rheology.A,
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
      // Newton is run from the unpredicted state.
      report = continuation::solve_nonlocal(*problem, sp, params.rheology.A,
                                            params.material.grain_diameter,
                                            dim == 1);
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
    report.linear_solves = problem->linear_solves();
    return report;
  }

  template <int dim>
  std::map<std::string, double> SteadySolver<dim>::wall_loads() const
  {
    return postprocessing::wall_loads(*problem);
  }

  template <int dim>
  PointValues SteadySolver<dim>::point_values(const Point<dim> &p) const
  {
    return postprocessing::point_values(*problem, p);
  }

  template <int dim>
  std::vector<PointValues> SteadySolver<dim>::profile() const
  {
    return postprocessing::profile(*problem);
  }

  template <int dim>
  void SteadySolver<dim>::write_vtu(const std::string &directory) const
  {
    postprocessing::write_vtu(*problem, directory);
  }

  template class SteadySolver<1>;
  template class SteadySolver<2>;
} // namespace granulo::fem
