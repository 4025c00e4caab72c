// 2D axisymmetric scenes: equilibrium of the wall torques (the reactions of
// all walls sum to zero at a converged solution) on the thesis cell, with
// its rotating bottom plate, confining top plate and stationary cylinders,
// and on the finite annulus with a free surface under gravity.

#include <deal.II/grid/tria.h>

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
