// Adaptive mesh refinement (Mesh refinement/Type = adaptive) on the thesis
// cell: hanging nodes keep the torque balance, the solution carried over to
// each refined mesh starts Newton close to convergence, and the adaptive
// mesh reaches the torque of a fine uniform mesh with fewer unknowns.

#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/scene.h>
#include <granulo/fem/steady_solver.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace granulo::fem;
using granulo::fem::testing::read_prm;

namespace
{
  struct Result
  {
    SolveReport                   report;
    std::map<std::string, double> torques;
    unsigned int                  n_dofs;
  };

  /// Solves @p prm_file (the thesis cell unless named) with @p overrides.
  Result solve(const std::vector<std::string> &overrides,
               const std::string &prm_file = "prm/thesis-cell.prm")
  {
    auto p           = read_prm(prm_file, overrides);
    p.solver.verbose = false;
    SteadySolver<2> solver(p);
    solver.setup();
    Result r;
    r.report = solver.solve();
    EXPECT_TRUE(r.report.converged) << r.report.failure_reason;
    r.torques = solver.wall_loads();
    r.n_dofs  = solver.n_dofs();
    return r;
  }

  const std::vector<std::string> coarse_adaptive = {
    "Discretization/Number of cells=12",
    "Discretization/Number of cells along z=6",
    "Mesh refinement/Type=adaptive",
    "Mesh refinement/Refinement cycles=3"};
  /// The discrete problem of the coarse adaptive thesis cell (12 x 6),
  /// set up; for tests that refine and transfer by hand.
  struct CoarseThesisCellProblem
  {
    ProblemParameters           p = [] {
      auto q = read_prm("prm/thesis-cell.prm",
                        {"Discretization/Number of cells=12",
                         "Discretization/Number of cells along z=6",
                         "Mesh refinement/Type=adaptive"});
      q.solver.verbose = false;
      return q;
    }();
    std::unique_ptr<Scene<2>> scene = make_scene<2>(p);
    Physics<2>                physics{p};
    DiscreteProblem<2>        problem{p, physics, *scene};
    CoarseThesisCellProblem() { problem.setup(); }
  };
} // namespace

TEST(MeshRefinement, HangingNodesKeepTheTorqueBalance)
{
  const Result r = solve(coarse_adaptive);
  // the starting mesh and three refined ones, each finer than the last
  ASSERT_EQ(r.report.mesh_cycles.size(), 4u);
  for (unsigned int c = 1; c < 4; ++c)
    {
      EXPECT_GT(r.report.mesh_cycles[c].n_dofs,
                r.report.mesh_cycles[c - 1].n_dofs);
      // Newton from the solution carried over, in a few iterations
      EXPECT_TRUE(r.report.mesh_cycles[c].from_previous_mesh);
      EXPECT_LE(r.report.mesh_cycles[c].iterations, 8u);
    }
  double sum = 0, largest = 0;
  for (const auto &t : r.torques)
    {
      sum += t.second;
      largest = std::max(largest, std::abs(t.second));
    }
  ASSERT_EQ(r.torques.size(), 4u);
  EXPECT_LT(std::abs(sum) / largest, 1e-9);
}

TEST(MeshRefinement, ReachesTheTorqueOfAFineUniformMeshWithFewerUnknowns)
{
  // Reference: the uniform 60 x 40 mesh of degree 2 (19602 unknowns),
  //   granulo solve prm/thesis-cell.prm --set "Discretization/Number of
  //   cells=60" --set "Discretization/Number of cells along z=40"
  // gives a bottom torque of 12.619552 N m (30 x 20: 12.667934, 120 x 80:
  // 12.605827; the uniform error at 60 x 40 is about 0.02 N m). Two
  // adaptive cycles from 15 x 10 reach it to 2e-5 relative with 4904
  // unknowns, a quarter.
  const Result r = solve({"Discretization/Number of cells=15",
                          "Discretization/Number of cells along z=10",
                          "Mesh refinement/Type=adaptive",
                          "Mesh refinement/Refinement cycles=2"});
  EXPECT_NEAR(r.torques.at("bottom"), 12.619552, 1e-4 * 12.619552);
  EXPECT_LT(r.n_dofs, 19602u / 3);
}

// Regression: the omega equation is linear in omega at fixed ln g, so one
// solve with ln g frozen must leave no omega residual, also where hanging
// nodes are. The frozen-ln g constraints were a copy of the closed update
// constraints with lines added after it, which close() then left unsorted
// and with the hanging nodes' chains to their (now constrained) masters
// unresolved: that solve left an omega residual of ~1e-4 and Newton with
// the omega solve in its line search converged only linearly.
TEST(MeshRefinement, OmegaSolveAtFixedFluidityHasNoResidualWithHangingNodes)
{
  CoarseThesisCellProblem thesis;
  DiscreteProblem<2>     &problem = thesis.problem;
  // refine the cells next to the bottom's inner corner: hanging nodes
  for (const auto &cell : problem.mesh().active_cell_iterators())
    if (cell->center()[0] < 0.075 && cell->center()[1] < 0.01)
      cell->set_refine_flag();
  problem.refine_marked_cells();
  problem.set_initial_guess();
  auto &u = problem.solution();
  // a fluidity field that is not uniform
  for (unsigned int i = 0; i < u.size(); ++i)
    if (problem.is_log_fluidity(i))
      u[i] += std::sin(0.37 * i);
  NonlinearProblem::VectorType R(u.size()), delta(u.size());
  problem.assemble_jacobian(u, Frozen::log_fluidity, R);
  const double before = problem.residual_norms_by_field(R, u).first;
  ASSERT_TRUE(problem.solve_linearised(Frozen::log_fluidity, R, delta));
  u -= delta;
  problem.assemble_jacobian(u, Frozen::none, R);
  const auto after = problem.residual_norms_by_field(R, u);
  EXPECT_GT(before, 1e-3);
  EXPECT_LT(after.first, 1e-9) << "omega residual after the omega solve";
}

// Regression: on the split-bottom example the grains next to the outer
// cylinder and ring turn with them, creeping (ln g ~ -30): their velocity
// differences are ~1e-16 rad/s on top of the walls' 0.16 rad/s. The
// solution was carried to the refined mesh as omega (lift + unknown), which
// rounded those differences to the wall speed's last digits: the ln g
// residual on the refined mesh was 54, Newton from it failed at once, and
// the configured start from the initial guess took 80 iterations there.
// Carried as unknown and lift apart, Newton needs 6.
namespace
{
  // The split-bottom example with one adaptive cycle and @p overrides: the
  // refined mesh must converge from the carried-over solution, in at most
  // 8 Newton iterations.
  void expect_refined_mesh_from_carried_over_solution(
    const std::vector<std::string> &overrides)
  {
    auto with_one_cycle = overrides;
    with_one_cycle.push_back("Mesh refinement/Type=adaptive");
    with_one_cycle.push_back("Mesh refinement/Refinement cycles=1");
    auto p = read_prm("prm/split-bottom.prm", with_one_cycle);
    p.solver.verbose = false;
    SteadySolver<2> solver(p);
    solver.setup();
    const SolveReport r = solver.solve();
    ASSERT_TRUE(r.converged) << r.failure_reason;
    ASSERT_EQ(r.mesh_cycles.size(), 2u);
    EXPECT_TRUE(r.mesh_cycles[1].from_previous_mesh);
    EXPECT_LE(r.mesh_cycles[1].iterations, 8u);
  }
} // namespace

TEST(MeshRefinement, CreepingRegionTurningWithAWallSurvivesTheTransfer)
{
  expect_refined_mesh_from_carried_over_solution({});
}

// Regression: the deep fill (H = 68 mm, H/R_s = 0.8) of the bundled set-up.
// The transfer leaves an omega residual of 34 (scaled) on the first refined
// mesh; Newton's full first step from there threw ln g off (residual 76),
// Newton failed after 20 iterations and the mesh was solved again from the
// initial guess (27 more). With omega solved first at the carried-over
// ln g (one linear solve) Newton converges from the carried-over solution
// in 4.
TEST(MeshRefinement, DeepSplitBottomFillConvergesFromTheCarriedOverSolution)
{
  expect_refined_mesh_from_carried_over_solution({"Geometry/Height=0.068"});
}

// Every mesh but the last is solved to Intermediate tolerance: in fewer
// iterations, and the torques change far less than the discretisation
// error. The marking takes a fixed fraction of the cells, so the meshes
// have the same sizes but for a cell whose indicator ties with the
// threshold, which can change sides: with omega solved first on each
// refined mesh (steady_solver.cc) 1e-3 gives the tight solve's meshes but
// the last (4580 unknowns against 4578), torques within 1.6e-6 relative of
// the tight solve's, against 2e-3 between this last mesh and uniform
// 120 x 80 (bottom 12.62971 vs 12.6058), in 17 Newton iterations against
// 25 (before it: the same meshes, 6.4e-6, 19 against 26); at 1e-2 one
// tie changes sides already on the first refined mesh (1270 unknowns
// against 1262), torques within 1.6e-5, 14 iterations.
TEST(MeshRefinement, IntermediateMeshesToALooserToleranceSaveIterations)
{
  auto with = [](const std::string &tolerance) {
    auto overrides = coarse_adaptive;
    overrides.push_back("Mesh refinement/Intermediate tolerance=" + tolerance);
    return solve(overrides);
  };
  const Result tight = with("0"), loose = with("1e-3");
  ASSERT_EQ(loose.report.mesh_cycles.size(), 4u);
  ASSERT_EQ(tight.report.mesh_cycles.size(), 4u);
  const double final_tolerance =
    read_prm("prm/thesis-cell.prm", coarse_adaptive).solver.tolerance;
  for (unsigned int c = 0; c < 4; ++c)
    {
      // the same mesh up to a tie (a cell and its neighbours' hanging
      // nodes: a few unknowns)
      EXPECT_NEAR(loose.report.mesh_cycles[c].n_dofs,
                  tight.report.mesh_cycles[c].n_dofs,
                  0.005 * tight.report.mesh_cycles[c].n_dofs);
      EXPECT_EQ(loose.report.mesh_cycles[c].tolerance,
                c < 3 ? 1e-3 : final_tolerance);
      EXPECT_EQ(tight.report.mesh_cycles[c].tolerance, final_tolerance);
    }
  EXPECT_LT(loose.report.iterations, tight.report.iterations);
  for (const auto &t : tight.torques)
    EXPECT_NEAR(loose.torques.at(t.first), t.second, 1e-5 * std::abs(t.second))
      << t.first;
}

// The split-bottom example (prm/split-bottom.prm: 40 x 30, two adaptive
// cycles, 37,136 unknowns) with its Intermediate tolerance (5e-2, set in
// the prm) against every mesh converged to the solver's tolerance (0): a
// cell whose indicator ties with the marking threshold can change sides
// (measured: the last mesh 37,136 unknowns against 37,128), so the meshes
// agree to a few unknowns, the torques to 1e-5 relative (measured 2.2e-6)
// and the top profile to 5e-5 Omega (measured 9.0e-6; the discretisation
// error of this set-up is 2.2e-4 Omega, bench/split-bottom/README.md), in
// at most 15 Newton iterations against 24 (8 + 2 + 5 against 13 + 6 + 5;
// the last mesh to the solver's tolerance in both).
TEST(MeshRefinement, SplitBottomExampleIntermediateMeshesToItsTolerance)
{
  auto run = [](const std::vector<std::string> &overrides) {
    auto p           = read_prm("prm/split-bottom.prm", overrides);
    p.solver.verbose = false;
    auto solver      = std::make_unique<SteadySolver<2>>(p);
    solver->setup();
    Result r;
    r.report = solver->solve();
    EXPECT_TRUE(r.report.converged) << r.report.failure_reason;
    r.torques = solver->wall_loads();
    r.n_dofs  = solver->n_dofs();
    return std::make_pair(std::move(r), std::move(solver));
  };
  const auto [loose, loose_solver] = run({});
  const auto [tight, tight_solver] =
    run({"Mesh refinement/Intermediate tolerance=0"});
  const double final_tolerance =
    read_prm("prm/split-bottom.prm", {}).solver.tolerance;
  ASSERT_EQ(loose.report.mesh_cycles.size(), 3u);
  ASSERT_EQ(tight.report.mesh_cycles.size(), 3u);
  for (unsigned int c = 0; c < 3; ++c)
    {
      EXPECT_NEAR(loose.report.mesh_cycles[c].n_dofs,
                  tight.report.mesh_cycles[c].n_dofs,
                  0.005 * tight.report.mesh_cycles[c].n_dofs);
      EXPECT_EQ(loose.report.mesh_cycles[c].tolerance,
                c < 2 ? 5e-2 : final_tolerance);
    }
  ASSERT_EQ(loose.torques.size(), 4u);
  for (const auto &t : tight.torques)
    EXPECT_NEAR(loose.torques.at(t.first), t.second, 1e-5 * std::abs(t.second))
      << t.first;
  const auto loose_profile = loose_solver->profile();
  const auto tight_profile = tight_solver->profile();
  ASSERT_EQ(loose_profile.size(), tight_profile.size());
  for (unsigned int i = 0; i < loose_profile.size(); ++i)
    EXPECT_NEAR(loose_profile[i].omega, tight_profile[i].omega, 5e-5 * 0.16)
      << "top profile point " << i;
  EXPECT_LT(loose.report.iterations, tight.report.iterations);
  EXPECT_LE(loose.report.iterations, 15u);
}

// When the cell budget stops the refinement before the last cycle, the
// mesh it stops on is the last: its solution goes on to the solver's
// tolerance (the torques balance as on any converged mesh).
TEST(MeshRefinement, TheMeshTheCellBudgetStopsOnIsConvergedFully)
{
  auto overrides = coarse_adaptive;
  overrides.push_back("Mesh refinement/Maximum number of cells=100");
  const Result r = solve(overrides);
  ASSERT_LT(r.report.mesh_cycles.size(), 4u);
  ASSERT_GE(r.report.mesh_cycles.size(), 2u);
  EXPECT_EQ(r.report.mesh_cycles.back().tolerance,
            read_prm("prm/thesis-cell.prm", overrides).solver.tolerance);
  double sum = 0, largest = 0;
  for (const auto &t : r.torques)
    {
      sum += t.second;
      largest = std::max(largest, std::abs(t.second));
    }
  EXPECT_LT(std::abs(sum) / largest, 1e-9);
}

// A refined mesh on which the problem does not converge is undone
// (SteadySolver::solve_adaptively goes back to the mesh before): the undo
// must give back that mesh, and an iterate carried over by a refinement
// that coarsened nothing exactly (the coarse space is a subspace of the
// fine one; where cells were coarsened the iterate was restricted, so
// only the mesh is checked there).
TEST(MeshRefinement, UndoingARefinementGivesBackTheMeshAndTheIterate)
{
  CoarseThesisCellProblem thesis;
  DiscreteProblem<2>     &problem = thesis.problem;
  EXPECT_FALSE(problem.undo_last_refinement()); // nothing to undo
  const auto refine_where = [&](const auto &inside) {
    for (const auto &cell : problem.mesh().active_cell_iterators())
      if (inside(cell->center()))
        cell->set_refine_flag();
    problem.refine_marked_cells();
  };
  refine_where([](const auto &c) { return c[0] < 0.09; });
  problem.set_initial_guess();
  auto &u = problem.solution();
  for (unsigned int i = 0; i < u.size(); ++i)
    if (problem.is_log_fluidity(i))
      u[i] += std::sin(0.37 * i);
  // through a transfer that changes no cell: the hanging nodes conforming,
  // so that the iterate is a function of the finite-element space
  problem.refine_marked_cells();
  const auto         before = problem.relative_solution();
  const unsigned int cells  = problem.mesh().n_active_cells();
  const unsigned int n_dofs = problem.dofs().n_dofs();

  // refining only: the iterate comes back exactly
  refine_where([](const auto &c) { return c[1] < 0.004; });
  ASSERT_GT(problem.mesh().n_active_cells(), cells);
  ASSERT_TRUE(problem.undo_last_refinement());
  EXPECT_FALSE(problem.undo_last_refinement()); // undone once only
  ASSERT_EQ(problem.mesh().n_active_cells(), cells);
  ASSERT_EQ(problem.dofs().n_dofs(), n_dofs);
  const auto after   = problem.relative_solution();
  double     largest = 0;
  for (unsigned int i = 0; i < after.size(); ++i)
    largest = std::max(largest, std::abs(before[i]));
  for (unsigned int i = 0; i < after.size(); ++i)
    ASSERT_NEAR(after[i], before[i], 1e-12 * largest) << "unknown " << i;

  // refining some cells and coarsening others: the mesh comes back
  unsigned int coarsened = 0;
  for (const auto &cell : problem.mesh().active_cell_iterators())
    if (cell->center()[1] < 0.004 && cell->center()[0] > 0.09)
      cell->set_refine_flag();
    else if (cell->level() > 0 && cell->center()[0] < 0.075)
      cell->set_coarsen_flag(), ++coarsened;
  ASSERT_GT(coarsened, 0u);
  const unsigned int coarse_cells = problem.mesh().n_active_cells(0);
  problem.refine_marked_cells();
  ASSERT_GT(problem.mesh().n_active_cells(0), coarse_cells); // coarsened
  ASSERT_TRUE(problem.undo_last_refinement());
  EXPECT_EQ(problem.mesh().n_active_cells(), cells);
  EXPECT_EQ(problem.dofs().n_dofs(), n_dofs);
}

// A refined mesh on which neither start converges ends the refinement: the
// mesh before it is the last, solved to the final tolerance. The case: a
// coarse split-bottom cell (d = 1 mm, H = 20 mm, 10 x 5 cells) at A = 0.07,
// one adaptive cycle. The start mesh converges (22 Newton iterations to
// the intermediate 1e-2); on the refined mesh (882 unknowns) Newton from
// the carried-over solution stalls (residual 0.37) and the continuation
// from the initial guess does not converge in its budget (with the
// default 1000 iterations: a 4-cycle at 2.5e-2 in its last stage; here 100,
// to keep the test short). Before the return to the mesh before, the solve
// failed (exit 3); now Newton on the start mesh converges from its solution
// (3 iterations). The reference, independent of the adaptive loop: the same
// cell on the fixed 10 x 5 mesh (25 iterations), torques to 1e-9.
TEST(MeshRefinement, ARefinedMeshThatDoesNotConvergeEndsTheRefinement)
{
  const std::vector<std::string> cell = {
    "Material/Grain diameter=0.001",
    "Discretization/Number of cells=10",
    "Discretization/Number of cells along z=5",
    "Geometry/Height=0.02",
    "Rheology/Nonlocal amplitude=0.07",
    "Nonlinear solver/Maximum iterations=100"};
  auto run = [&](const std::vector<std::string> &more) {
    auto overrides = cell;
    overrides.insert(overrides.end(), more.begin(), more.end());
    return solve(overrides, "prm/split-bottom.prm");
  };
  const Result adaptive = run({"Mesh refinement/Type=adaptive",
                               "Mesh refinement/Refinement cycles=1"});
  const Result fixed    = run({"Mesh refinement/Type=fixed"});
  EXPECT_FALSE(adaptive.report.refinement_stopped.empty());
  ASSERT_EQ(adaptive.report.mesh_cycles.size(), 1u);
  EXPECT_EQ(adaptive.report.mesh_cycles[0].tolerance,
            read_prm("prm/split-bottom.prm", cell).solver.tolerance);
  EXPECT_EQ(adaptive.n_dofs, fixed.n_dofs);
  ASSERT_EQ(adaptive.torques.size(), 4u);
  double sum = 0, largest = 0;
  for (const auto &t : fixed.torques)
    {
      EXPECT_NEAR(adaptive.torques.at(t.first), t.second,
                  1e-9 * std::abs(t.second))
        << t.first;
      sum += adaptive.torques.at(t.first);
      largest = std::max(largest, std::abs(t.second));
    }
  EXPECT_LT(std::abs(sum) / largest, 1e-9); // the torque balance
}
