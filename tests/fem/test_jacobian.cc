// The assembled Jacobian against a central finite-difference Jacobian of
// the residual, at a non-trivial state (initial guess perturbed smoothly).

#include <deal.II/lac/sparse_matrix.h>

#include <granulo/fem/steady_solver.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granulo::fem;

namespace
{
  template <int dim = 1>
  double fd_mismatch(ProblemParameters p)
  {
    SteadySolver<dim> solver(p);
    solver.setup();
    auto &u = solver.solution_vector();
    for (unsigned int i = 0; i < u.size(); ++i)
      u[i] += 0.05 * std::sin(0.37 * i) * (std::abs(u[i]) + 0.1);

    dealii::SparseMatrix<double> J;
    solver.unconstrained_jacobian(J);
    double max_error = 0, max_entry = 0;
    for (unsigned int j = 0; j < u.size(); ++j)
      {
        const double h  = 1e-6 * (std::abs(u[j]) + 1e-3);
        const double u0 = u[j];
        u[j]            = u0 + h;
        const auto Rp   = solver.unconstrained_residual();
        u[j]            = u0 - h;
        const auto Rm   = solver.unconstrained_residual();
        u[j]            = u0;
        for (unsigned int i = 0; i < u.size(); ++i)
          {
            const double fd = (Rp[i] - Rm[i]) / (2 * h);
            const double an = J.el(i, j);
            max_error       = std::max(max_error, std::abs(fd - an));
            max_entry       = std::max(max_entry, std::abs(an));
          }
      }
    return max_error / max_entry;
  }

  ProblemParameters small_couette()
  {
    ProblemParameters p;
    p.discretization.n_cells = 6;
    p.discretization.degree  = 2;
    p.solver.verbose         = false;
    p.rheology.d             = p.material.grain_diameter;
    p.rheology.rho_s         = p.material.grain_density;
    return p;
  }
} // namespace

TEST(Jacobian, NonlocalLinearLawMatchesFiniteDifferences)
{
  EXPECT_LT(fd_mismatch(small_couette()), 1e-6);
}

// The fluidity equation tested with psi / g (the 2D default): the same
// Physics code in 1D, so the check covers the 2D rows too.
TEST(Jacobian, NonlocalPsiOverGRowsMatchFiniteDifferences)
{
  for (const auto law : {Rheology::Law::linear, Rheology::Law::jop})
    {
      auto p         = small_couette();
      p.rheology.law = law;
      p.discretization.fluidity_test_function =
        DiscretizationParameters::FluidityTestFunction::psi_over_g;
      EXPECT_LT(fd_mismatch(p), 1e-6);
    }
}

// 2D: the stress ratio of the fluidity source is the cell's blend of the
// pointwise mu and its cell mean (cell_stress_ratio.h), which couples every
// dof of a cell into mu at each quadrature point. Coarse split-bottom cell
// (6 x 4 cells, degree 2, both rigid regions, the rigid lift); widths 0.05
// and 0.5 e-folds put the blend between its ends in most cells, 0 is the
// pointwise mu.
TEST(Jacobian, TwoDimensionalCellStressRatioMatchesFiniteDifferences)
{
  for (const double width : {0., 0.05, 0.5, 1.})
    {
      auto p = granulo::fem::testing::read_prm(
        "prm/split-bottom.prm",
        {"Material/Grain diameter=0.001", "Discretization/Number of cells=6",
         "Discretization/Number of cells along z=4", "Geometry/Height=0.02",
         "Mesh refinement/Type=fixed", "Nonlinear solver/Verbose=false"});
      p.discretization.cell_stress_ratio_width = width;
      EXPECT_LT(fd_mismatch<2>(p), 1e-6) << "width " << width;
    }
}

TEST(Jacobian, NonlocalJopLawMatchesFiniteDifferences)
{
  auto p         = small_couette();
  p.rheology.law = Rheology::Law::jop;
  EXPECT_LT(fd_mismatch(p), 1e-6);
}

TEST(Jacobian, LocalModelMatchesFiniteDifferences)
{
  auto p                           = small_couette();
  p.rheology.model                 = Rheology::Model::local;
  p.rheology.local_regularisation  = 1e-3;
  EXPECT_LT(fd_mismatch(p), 1e-6);
}

TEST(Jacobian, CartesianPlaneShearWithGravityMatchesFiniteDifferences)
{
  auto p                  = small_couette();
  p.coordinate_system     = CoordinateSystem::cartesian;
  p.geometry.type         = GeometryParameters::Type::plane_shear;
  p.geometry.height       = 0.04;
  p.loading.gravity       = 9.81;
  p.loading.confining_pressure = 200;
  EXPECT_LT(fd_mismatch(p), 1e-6);
}
