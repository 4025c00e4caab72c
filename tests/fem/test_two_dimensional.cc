// 2D axisymmetric scenes: equilibrium of the wall torques (the reactions of
// all walls sum to zero at a converged solution) on the thesis cell, with
// its rotating bottom plate, confining top plate and stationary cylinders,
// and on the finite annulus with a free surface under gravity.

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/parameter_io.h>
#include <granulo/fem/steady_solver.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace granulo::fem;

namespace
{
  ProblemParameters read_prm(const std::string              &file,
                             const std::vector<std::string> &overrides = {})
  {
    dealii::ParameterHandler prm;
    ProblemParameters::declare_parameters(prm);
    granulo::core::read_parameters(prm, file, overrides);
    ProblemParameters p;
    p.parse_parameters(prm, file);
    p.solver.verbose = false;
    return p;
  }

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
