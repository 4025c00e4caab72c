#ifndef GRANULO_FEM_SOLVE_REPORT_H
#define GRANULO_FEM_SOLVE_REPORT_H

#include <string>
#include <vector>

namespace granulo::fem
{
  /// One mesh of an adaptive solve and what its solve took.
  struct MeshCycle
  {
    unsigned int n_cells    = 0;
    unsigned int n_dofs     = 0;
    unsigned int iterations = 0;
    /// The cycle started from the solution carried over from the previous
    /// mesh (false: from the initial guess, by the configured strategy).
    bool         from_previous_mesh = false;
    /// The Newton tolerance this mesh was solved to.
    double       tolerance          = 0;
    double       wall_time_s        = 0;
  };

  /// What a nonlinear solve did.
  struct SolveReport
  {
    bool                converged  = false;
    unsigned int        iterations = 0;
    std::vector<double> residual_history;
    std::vector<double> step_lengths;
    /// Local model: regularisation of each continuation stage.
    std::vector<double> continuation_stages;
    std::string         failure_reason;
    double              wall_time_s = 0;
    /// Sparse LU factorisations, all stages and predictors included.
    unsigned int        linear_solves = 0;
    /// Whether the converged iteration started from the stress-level
    /// shooting state (false if Newton from it failed and the continuation
    /// took over),
    /// and how many wall-speed evaluations the shooting took.
    bool                from_shooting         = false;
    unsigned int        shooting_evaluations  = 0;
    /// SteadySolver::resolve: whether Newton from the previous solution
    /// converged (false: the configured start was used, or never tried).
    bool                warm_start            = false;
    /// Adaptive refinement: every mesh in order (empty on a fixed mesh).
    std::vector<MeshCycle> mesh_cycles;
    /// Adaptive refinement stopped before its last cycle because a refined
    /// mesh did not converge (why; empty otherwise): the mesh before it is
    /// the last, solved to the final tolerance.
    std::string refinement_stopped;
  };

  /// Add the iterations of one stage (continuation, fallback) to a run's
  /// report.
  void append_stage(SolveReport &total, const SolveReport &stage);

  /// "METHOD did not reach the tolerance T in N UNIT (last residual R)".
  std::string not_converged(const std::string &method,
                            const std::string &unit,
                            double             tolerance,
                            unsigned int       max_iterations,
                            double             norm);

  /// Three significant digits.
  std::string format_number(double x);
} // namespace granulo::fem

#endif
