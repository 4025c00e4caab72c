// 2D axisymmetric scenes: equilibrium of the wall torques (the reactions of
// all walls sum to zero at a converged solution) on the thesis cell, with
// its rotating bottom plate, confining top plate and stationary cylinders,
// and on the finite annulus with a free surface under gravity.

#include <deal.II/grid/tria.h>

#include <granulo/fem/continuation.h>
#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/scene.h>
#include <granulo/fem/steady_solver.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

using namespace granulo::fem;
using granulo::fem::testing::read_prm;

namespace
{
  /// |sum of torques| / largest |torque| of a converged coarse solve.
  double torque_imbalance(const std::string &file,
                          std::vector<std::string> overrides,
                          const unsigned int n_walls)
  {
    overrides.push_back("Discretization/Number of cells=16");
    overrides.push_back("Discretization/Number of cells along z=8");
    auto            p = read_prm(file, overrides);
    SteadySolver<2> solver(p);
    solver.setup();
    const SolveReport report = solver.solve();
    EXPECT_TRUE(report.converged) << report.failure_reason;
    const auto loads = solver.wall_loads();
    EXPECT_EQ(loads.size(), n_walls);
    double sum = 0, largest = 0;
    for (const auto &l : loads)
      {
        sum += l.second;
        largest = std::max(largest, std::abs(l.second));
      }
    EXPECT_GT(largest, 0.);
    return std::abs(sum) / largest;
  }

  /// A problem that counts the frozen-stress fluidity solves (Jacobians
  /// assembled with omega frozen), which only the fluidity predictor of the
  /// continuation makes: Newton assembles the full Jacobian, its line
  /// search the one with ln g frozen.
  class CountingProblem : public NonlinearProblem
  {
  public:
    explicit CountingProblem(DiscreteProblem<2> &p) : p(p) {}
    unsigned int frozen_stress_solves = 0;

    VectorType       &solution() override { return p.solution(); }
    const VectorType &solution() const override { return p.solution(); }
    bool nonlocal() const override { return p.nonlocal(); }
    bool is_log_fluidity(unsigned int i) const override
    {
      return p.is_log_fluidity(i);
    }
    void assemble_residual(const VectorType &u, Frozen f, VectorType &R,
                           const VectorType *s) const override
    {
      p.assemble_residual(u, f, R, s);
    }
    void assemble_jacobian(const VectorType &u, Frozen f, VectorType &R,
                           const VectorType *s, bool record) override
    {
      if (f == Frozen::omega)
        ++frozen_stress_solves;
      p.assemble_jacobian(u, f, R, s, record);
    }
    bool solve_linearised(Frozen f, const VectorType &R,
                          VectorType &delta) override
    {
      return p.solve_linearised(f, R, delta);
    }
    double residual_norm(const VectorType &R, const VectorType &u) const override
    {
      return p.residual_norm(R, u);
    }
    std::pair<double, double>
    residual_norms_by_field(const VectorType &R,
                            const VectorType &u) const override
    {
      return p.residual_norms_by_field(R, u);
    }
    double merit(const VectorType &R) const override { return p.merit(R); }
    bool   all_finite(const VectorType &v) const override
    {
      return p.all_finite(v);
    }
    double max_over_processes(double x) const override
    {
      return p.max_over_processes(x);
    }
    unsigned int linear_solves() const override { return p.linear_solves(); }
    double       amplitude() const override { return p.amplitude(); }
    void         set_amplitude(double A) override { p.set_amplitude(A); }
    double       speed_factor() const override { return p.speed_factor(); }
    void set_speed_factor(double f) override { p.set_speed_factor(f); }
    void rescale_speeds(double f, double ratio) override
    {
      p.rescale_speeds(f, ratio);
    }
    void   set_initial_guess() override { p.set_initial_guess(); }
    double velocity_scale() const override { return p.velocity_scale(); }
    void   set_velocity_scale(double s) override { p.set_velocity_scale(s); }
    double initial_inertial_number() const override
    {
      return p.initial_inertial_number();
    }
    double gap() const override { return p.gap(); }
    void   set_local_regularisation(double I) override
    {
      p.set_local_regularisation(I);
    }
    void recentre() override { p.recentre(); }
    void save(VectorType &state) const override { p.save(state); }
    void restore(const VectorType &state) override { p.restore(state); }
    bool line_search() const override { return p.line_search(); }
    bool solve_omega_in_line_search() const override
    {
      return p.solve_omega_in_line_search();
    }
    bool logarithmic_fluidity_rows() const override
    {
      return p.logarithmic_fluidity_rows();
    }
    bool verbose() const override { return p.verbose(); }

  private:
    DiscreteProblem<2> &p;
  };

  /// The 2D continuation (as SteadySolver runs it) on the coarse thesis
  /// cell with the given fluidity rows: its report and the frozen-stress
  /// solves it made.
  std::pair<SolveReport, unsigned int>
  continuation_on_thesis_cell(const std::string &fluidity_rows)
  {
    auto p = read_prm("prm/thesis-cell.prm",
                      {"Discretization/Number of cells=12",
                       "Discretization/Number of cells along z=6",
                       "Discretization/Fluidity test function=" + fluidity_rows});
    p.solver.verbose = false;
    const auto         scene = make_scene<2>(p);
    Physics<2>         physics(p);
    DiscreteProblem<2> problem(p, physics, *scene);
    problem.setup();
    problem.set_initial_guess();
    CountingProblem   counting(problem);
    const SolveReport r = continuation::solve_nonlocal(
      counting, p.solver, p.rheology.A, p.material.grain_diameter, false,
      1e-2);
    return {r, counting.frozen_stress_solves};
  }
} // namespace

TEST(TwoDimensional, ThesisCellTorquesBalance)
{
  // bottom, inner, outer, top plate
  EXPECT_LT(torque_imbalance("prm/thesis-cell.prm", {}, 4u), 1e-9);
}

TEST(TwoDimensional, FreeSurfaceAnnulusTorquesBalance)
{
  // bottom, inner, outer (free top)
  EXPECT_LT(torque_imbalance("prm/annulus-2d.prm", {}, 3u), 1e-9);
}

TEST(TwoDimensional, PressureIsLithostaticWithSurcharge)
{
  // free surface: P = 0.1 phi rho_s g d + phi rho_s g (H - z)
  auto            p = read_prm("prm/annulus-2d.prm");
  SteadySolver<2> solver(p);
  solver.setup();
  const double rho_g = 0.62 * 2450 * 9.81;
  for (const double z : {0., 0.01, 0.04})
    EXPECT_NEAR(solver.point_values(dealii::Point<2>(0.09, z)).P,
                rho_g * (0.1 * 0.002 + 0.04 - z), 1e-9 * rho_g * 0.04);
}

TEST(TwoDimensional, SplitBottomWithTwoRigidRegionsConverges)
{
  // Split-bottom cell (coarse: d = 1 mm, 20 x 10 cells, H = 20 mm): a
  // region at rest next to the inner disc and one turning with the outer
  // ring at Omega. Written on one reference speed, the velocity differences
  // next to the ring fall below the round-off of Omega where g is tiny, and
  // Newton stalled at a scaled residual of 3e-9 (200 iterations, exit 3);
  // with the 2D rigid lift it converges in 29.
  auto p = read_prm("prm/split-bottom.prm",
                    {"Material/Grain diameter=0.001",
                     "Discretization/Number of cells=20",
                     "Discretization/Number of cells along z=10",
                     "Geometry/Height=0.02", "Mesh refinement/Type=fixed"});
  SteadySolver<2> solver(p);
  solver.setup();
  const SolveReport report = solver.solve();
  ASSERT_TRUE(report.converged) << report.failure_reason;
  EXPECT_LT(report.residual_history.back(), 1e-12);
  EXPECT_LE(report.iterations, 40u);
  // torques: disc, ring, inner, outer balance
  const auto loads = solver.wall_loads();
  ASSERT_EQ(loads.size(), 4u);
  double sum = 0, largest = 0;
  for (const auto &l : loads)
    {
      sum += l.second;
      largest = std::max(largest, std::abs(l.second));
    }
  EXPECT_LT(std::abs(sum) / largest, 1e-9);
  // the surface turns from rest at the inner cylinder to Omega at the outer
  // one, monotonically (an error-function band)
  const auto   surface = solver.profile();
  const double Omega   = 0.16;
  EXPECT_NEAR(surface.front().omega, 0., 1e-12);
  EXPECT_NEAR(surface.back().omega, Omega, 1e-12);
  for (std::size_t i = 1; i < surface.size(); ++i)
    EXPECT_GE(surface[i].omega, surface[i - 1].omega - 1e-12 * Omega);
}

// The stress ratio of a cell's fluidity source (cell_stress_ratio.h): on
// the coarse split-bottom cell (d = 1 mm, 20 x 10 cells of 2 mm, 13 A d at
// A = 0.15, where a pointwise stress ratio swings across the cells of the
// rigid regions) the pointwise scheme does not converge (208 iterations and
// exit 3 with the old 200-iteration budget), the cell stress ratio in 28.
// Its torques against the pointwise scheme on 80 x 40 cells (0.5 mm, 3.3 A
// d; 29 Newton iterations, 121 s, too slow for a test): disc -0.0378597,
// ring 0.0289721, inner -0.0158185, outer 0.0247061 N m; the coarse mesh is
// within 3 % of them (discretisation error of 2 mm cells).
TEST(TwoDimensional, CellStressRatioConvergesOnAnUnderResolvedSplitBottomCell)
{
  const std::vector<std::string> coarse = {
    "Material/Grain diameter=0.001", "Discretization/Number of cells=20",
    "Discretization/Number of cells along z=10", "Geometry/Height=0.02",
    "Mesh refinement/Type=fixed", "Rheology/Nonlocal amplitude=0.15",
    "Nonlinear solver/Maximum iterations=60", "Nonlinear solver/Verbose=false"};
  auto with = [&](const std::string &width) {
    auto overrides = coarse;
    overrides.push_back("Discretization/Cell stress ratio width=" + width);
    return read_prm("prm/split-bottom.prm", overrides);
  };
  SteadySolver<2> pointwise(with("0"));
  pointwise.setup();
  EXPECT_FALSE(pointwise.solve().converged);

  SteadySolver<2> cell(with("1"));
  cell.setup();
  const SolveReport report = cell.solve();
  ASSERT_TRUE(report.converged) << report.failure_reason;
  EXPECT_LT(report.residual_history.back(), 1e-12);
  const std::map<std::string, double> fine = {{"bottom disc", -0.0378597},
                                              {"bottom ring", 0.0289721},
                                              {"inner", -0.0158185},
                                              {"outer", 0.0247061}};
  const auto loads = cell.wall_loads();
  ASSERT_EQ(loads.size(), 4u);
  double sum = 0, largest = 0;
  for (const auto &l : loads)
    {
      EXPECT_NEAR(l.second / fine.at(l.first), 1., 0.04) << l.first;
      sum += l.second;
      largest = std::max(largest, std::abs(l.second));
    }
  EXPECT_LT(std::abs(sum) / largest, 1e-9);
}

// The 2D start's devices (README "How the continuum solver works"): the
// fluidity rows tested with psi / g and the omega solve in the line search.
// Both discretisations converge on the coarse split-bottom cell and agree
// to their discretisation error; the default converges within 20 Newton
// iterations (16 today; 29 with psi rows, no omega solve and the earlier
// 1e-6 stage tolerance). The example's gain (154 -> 20) is in the README
// and bench/split-bottom, too slow for a test.
TEST(TwoDimensional, PsiOverGRowsAgreeWithPsiRowsOnTheSplitBottomCell)
{
  const std::vector<std::string> coarse = {
    "Material/Grain diameter=0.001", "Discretization/Number of cells=20",
    "Discretization/Number of cells along z=10", "Geometry/Height=0.02",
    "Mesh refinement/Type=fixed"};
  auto with = [&](const std::vector<std::string> &extra) {
    auto overrides = coarse;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    return read_prm("prm/split-bottom.prm", overrides);
  };
  SteadySolver<2> plain(with({"Discretization/Fluidity test function=psi",
                              "Nonlinear solver/Omega solve in line search=false"}));
  plain.setup();
  const SolveReport plain_report = plain.solve();
  ASSERT_TRUE(plain_report.converged) << plain_report.failure_reason;
  SteadySolver<2> riccati(with({}));
  riccati.setup();
  const SolveReport report = riccati.solve();
  ASSERT_TRUE(report.converged) << report.failure_reason;
  EXPECT_LE(report.iterations, 20u);
  EXPECT_LT(report.residual_history.back(), 1e-12);
  // psi/g against psi on this 20 x 10 mesh: 4e-4 relative in every torque
  const auto a = plain.wall_loads(), b = riccati.wall_loads();
  for (const auto &l : a)
    EXPECT_NEAR(b.at(l.first) / l.second, 1., 1e-3) << l.first;
}

TEST(TwoDimensional, SplitBottomMeshIsGradedAwayFromTheSplit)
{
  // Mesh grading q on the split-bottom cell (R_in = 65, R_s = 85,
  // R_out = 105 mm, 40 cells: 20 on each side): a vertex line at R_s, the
  // cells on both sides growing geometrically away from it with the ratio q
  // between the widths at the cylinder and at the split; q = 1: 1 mm cells.
  for (const double q : {1., 4.})
    {
      auto p = read_prm("prm/split-bottom.prm",
                        {"Discretization/Number of cells=40",
                         "Discretization/Number of cells along z=2",
                         "Discretization/Mesh grading=" + std::to_string(q)});
      dealii::Triangulation<2> mesh;
      make_scene<2>(p)->make_grid(mesh);
      std::set<double> radii;
      for (const auto &v : mesh.get_vertices())
        radii.insert(v[0]);
      ASSERT_EQ(radii.size(), 41u);
      const std::vector<double> r(radii.begin(), radii.end());
      EXPECT_NEAR(r[20], 0.085, 1e-12);
      const double h_split = r[21] - r[20];
      EXPECT_NEAR(r[20] - r[19], h_split, 1e-12);       // symmetric at R_s
      EXPECT_NEAR((r[1] - r[0]) / (r[20] - r[19]), q, 1e-9); // inner side
      EXPECT_NEAR((r[40] - r[39]) / h_split, q, 1e-9);      // outer side
      // widths grow by q^(1/19) per cell; 20 of them fill the 20 mm side
      const double g = std::pow(q, 1. / 19.);
      const double h0 = q == 1. ? 1e-3 : 0.02 * (g - 1) / (std::pow(g, 20) - 1);
      EXPECT_NEAR(h_split, h0, 1e-12);
    }
}

// The fluidity predictor of the continuation solves the fluidity rows at
// frozen stress by relative corrections of g, exact for the rows tested
// with psi (linear in g) but not for the psi / g (Riccati) rows of 2D,
// where every prediction measured raised the residual and was discarded.
// So with psi / g rows the continuation makes no prediction (no frozen-
// stress solve), with psi rows it still does; both converge in more than
// one stage.
TEST(TwoDimensional, ContinuationPredictsTheFluidityForPsiRowsOnly)
{
  const auto [riccati, riccati_solves] = continuation_on_thesis_cell("psi/g");
  ASSERT_TRUE(riccati.converged) << riccati.failure_reason;
  EXPECT_GE(riccati.continuation_stages.size(), 2u);
  EXPECT_EQ(riccati_solves, 0u);
  const auto [linear, linear_solves] = continuation_on_thesis_cell("psi");
  ASSERT_TRUE(linear.converged) << linear.failure_reason;
  EXPECT_GE(linear.continuation_stages.size(), 2u);
  EXPECT_GT(linear_solves, 0u);
}

// The local start (Nonlinear solver/Local start, continuation.cc): on the
// split-bottom cell with slow walls, Newton at the requested A from ln g of
// the local rheology at the Newtonian shear rate converges in one stage, in
// fewer iterations than the continuation in A and the wall speeds from the
// uniform guess (fixed 20 x 15 cells: 20 against 33), to the same discrete
// solution: the continuation's torques are the reference.
TEST(TwoDimensional, LocalStartConvergesToTheContinuationsSolutionInFewerIterations)
{
  auto solve = [](const bool local_start) {
    auto p = read_prm("prm/split-bottom.prm",
                      {"Mesh refinement/Type=fixed",
                       "Discretization/Number of cells=20",
                       "Discretization/Number of cells along z=15",
                       std::string("Nonlinear solver/Local start=") +
                         (local_start ? "true" : "false")});
    SteadySolver<2> solver(p);
    solver.setup();
    const SolveReport report = solver.solve();
    return std::make_pair(report, solver.wall_loads());
  };
  const auto [local, local_torques]       = solve(true);
  const auto [continued, continued_torques] = solve(false);
  ASSERT_TRUE(local.converged) << local.failure_reason;
  ASSERT_TRUE(continued.converged) << continued.failure_reason;
  EXPECT_EQ(local.continuation_stages.size(), 1u);
  EXPECT_GE(continued.continuation_stages.size(), 2u);
  EXPECT_LE(local.iterations, 22u);
  EXPECT_GE(continued.iterations, local.iterations + 10);
  ASSERT_EQ(local_torques.size(), 4u);
  ASSERT_EQ(continued_torques.size(), 4u);
  double largest = 0;
  for (const auto &l : continued_torques)
    largest = std::max(largest, std::abs(l.second));
  for (const auto &l : continued_torques)
    EXPECT_NEAR(local_torques.at(l.first), l.second, 1e-10 * largest)
      << l.first;
}

// A point of a profile on a face is evaluated in every finest cell that
// holds it, and the cell fields (mu, I, gamma_dot, which jump across faces)
// are their mean (point_location.h); before, the cell was whichever a search
// met first, which differs between serial runs and MPI ranks (mu 2.6e-3
// apart at a mid-height point of this coarse adaptive thesis cell). The
// profiles' radii are those of the top profile, which include the radii of
// the cells' vertical faces: such a point is held by the cells left and
// right of the face, or (across a refinement boundary) by finer cells on
// one side only. So each value there must be the mean of the values just
// left and just right (evaluated in one cell each), or one of the two, and
// the mean at most of the faces, where the two differ.
TEST(TwoDimensional, PointOnAFaceTakesTheMeanOfTheFinestCellsThatHoldIt)
{
  auto p = read_prm("prm/thesis-cell.prm",
                    {"Discretization/Number of cells=12",
                     "Discretization/Number of cells along z=6",
                     "Mesh refinement/Type=adaptive",
                     "Mesh refinement/Refinement cycles=2"});
  SteadySolver<2> solver(p);
  solver.setup();
  ASSERT_TRUE(solver.solve().converged);
  // off the horizontal mesh lines (multiples of H / 24)
  const double z = 0.37 * p.geometry.height;
  std::set<double> radii;
  for (const auto &v : solver.profile())
    if (v.coordinate > p.geometry.inner_radius &&
        v.coordinate < p.geometry.outer_radius)
      radii.insert(v.coordinate);
  double largest_mu = 0., largest_omega = 0.;
  for (const double r : radii)
    {
      const auto v  = solver.point_values(dealii::Point<2>(r, z));
      largest_mu    = std::max(largest_mu, v.mu);
      largest_omega = std::max(largest_omega, std::abs(v.omega));
    }
  const double tol = 1e-6 * largest_mu;
  unsigned int means = 0, one_sides = 0;
  for (const double r : radii)
    {
      const double eps   = 1e-9 * r;
      const auto   on    = solver.point_values(dealii::Point<2>(r, z));
      const auto   left  = solver.point_values(dealii::Point<2>(r - eps, z));
      const auto   right = solver.point_values(dealii::Point<2>(r + eps, z));
      EXPECT_NEAR(on.omega, left.omega, 1e-6 * largest_omega); // continuous
      if (std::abs(left.mu - right.mu) < 10 * tol)
        continue;
      const bool mean = std::abs(on.mu - 0.5 * (left.mu + right.mu)) < tol;
      const bool one_side = std::abs(on.mu - left.mu) < tol ||
                            std::abs(on.mu - right.mu) < tol;
      EXPECT_TRUE(mean || one_side)
        << "r = " << r << ": mu " << on.mu << ", left " << left.mu
        << ", right " << right.mu;
      means += mean;
      one_sides += one_side && !mean;
    }
  EXPECT_GT(means, 10u);
  EXPECT_GT(means, 2 * one_sides);
  std::cout << radii.size() << " radii; faces with a jump of mu: " << means
            << " means, " << one_sides << " finer side only" << std::endl;
}
