// Steady solutions against independent references: uniform shear
// (g = g_loc), the closed-form local Couette solution (DESIGN 3.1) and the
// independent Riccati-sweep reference of validation/couette-1d (DESIGN 3.2).

#include <granulo/fem/steady_solver.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

using namespace granulo::fem;
using granulo::fem::testing::read_prm;

namespace
{
  struct Reference
  {
    std::map<std::string, double> meta;
    std::vector<double>           r, v_theta;
  };

  Reference read_reference(const std::string &file)
  {
    std::ifstream in(file);
    EXPECT_TRUE(in.good()) << file;
    Reference   ref;
    std::string line;
    bool        header_seen = false;
    while (std::getline(in, line))
      {
        if (line.rfind("#", 0) == 0)
          {
            const auto eq = line.find('=');
            if (eq != std::string::npos)
              {
                std::string key = line.substr(1, eq - 1);
                key.erase(0, key.find_first_not_of(' '));
                key.erase(key.find_last_not_of(' ') + 1);
                try
                  {
                    ref.meta[key] = std::stod(line.substr(eq + 1));
                  }
                catch (...)
                  {}
              }
            continue;
          }
        if (!header_seen)
          {
            header_seen = true;
            continue;
          }
        std::istringstream s(line);
        std::string        field;
        std::vector<double> values;
        // strtod, not stod: a tail below the normal doubles (wide-A
        // cases: v_theta ~ 1e-310) is a denormal or 0, which stod refuses
        while (std::getline(s, field, ','))
          values.push_back(std::strtod(field.c_str(), nullptr));
        ref.r.push_back(values[0]);
        ref.v_theta.push_back(values[2]);
      }
    return ref;
  }
} // namespace

TEST(Solutions, UniformPlaneShearWithZeroFluxWallsGivesLocalFluidity)
{
  ProblemParameters p;
  p.coordinate_system          = CoordinateSystem::cartesian;
  p.geometry.type              = GeometryParameters::Type::plane_shear;
  p.geometry.height            = 0.04;
  p.boundary.top_wall_velocity = 0.05;
  p.discretization.n_cells     = 10;
  p.solver.verbose             = false;
  p.rheology.d                 = p.material.grain_diameter;
  p.rheology.rho_s             = p.material.grain_density;
  SteadySolver<1> solver(p);
  solver.setup();
  ASSERT_TRUE(solver.solve().converged);
  for (const auto &v : solver.profile())
    {
      EXPECT_NEAR(v.gamma_dot, 0.05 / 0.04, 1e-9 * 0.05 / 0.04);
      EXPECT_NEAR(v.g / p.rheology.local_fluidity(v.mu, v.P).value, 1., 1e-8);
      EXPECT_NEAR(v.omega, 0.05 * v.coordinate / 0.04, 1e-11);
    }
}

TEST(Solutions, LocalCouetteConvergesToClosedForm)
{
  // DESIGN 3.1, linear law: omega(r) = (C/b)[(mu_w R_in^2/2)(r^-2 - R_c^-2)
  // - mu_s ln(R_c/r)] for r <= R_c, 0 beyond; mu_w from omega(R_in) = Omega.
  const double R_in = 0.06, mu_s = 0.3819, b = 0.9377;
  const double C     = std::sqrt(1e4 / 2450.) / 2e-3;
  auto         omega = [&](double mu_w, double r) {
    const double R_c = R_in * std::sqrt(mu_w / mu_s);
    if (r >= R_c)
      return 0.;
    return C / b *
           (mu_w * R_in * R_in / 2 * (1 / (r * r) - 1 / (R_c * R_c)) -
            mu_s * std::log(R_c / r));
  };
  double lo = mu_s, hi = 4 * mu_s;
  for (int i = 0; i < 200; ++i)
    {
      const double mid = 0.5 * (lo + hi);
      (omega(mid, R_in) > 1. ? hi : lo) = mid;
    }
  const double mu_w = 0.5 * (lo + hi);

  double previous_error = 1e300;
  for (const auto &[cells, reg] :
       std::vector<std::pair<std::string, std::string>>{{"60", "1e-4"},
                                                        {"240", "1e-6"},
                                                        {"960", "1e-8"}})
    {
      auto p = read_prm("prm/couette-1d-local.prm",
                        {"Discretization/Number of cells=" + cells,
                         "Rheology/Local regularisation=" + reg});
      SteadySolver<1> solver(p);
      solver.setup();
      ASSERT_TRUE(solver.solve().converged);
      double error = 0;
      for (const auto &v : solver.profile())
        error = std::max(error, std::abs(v.omega - omega(mu_w, v.coordinate)));
      const auto   loads = solver.wall_loads();
      const double mu_fe = loads.at("inner") / (2 * M_PI * R_in * R_in * 1e4);
      // Equilibrium: the walls' torques balance (regression: at a
      // tolerance of 1e-10 the rigid zone left a 1.4e-4 imbalance).
      EXPECT_NEAR(loads.at("outer") / loads.at("inner"), -1., 1e-9);
      EXPECT_LT(error, previous_error) << cells << " cells, I_reg " << reg;
      previous_error = error;
      if (cells == "960")
        {
          EXPECT_LT(error, 2e-3); // rad/s, wall speed 1 rad/s
          EXPECT_NEAR(mu_fe / mu_w, 1., 1e-5);
        }
    }
}

namespace
{
  struct ReferenceCase
  {
    std::string              name;
    std::vector<std::string> overrides;
    double                   velocity_tolerance; // about 3x the measured error
    double                   mu_w_tolerance;
    /// About 1.5x the measured Newton iterations (at least 2 more): guards
    /// the stress-level shooting, the continuation and its fluidity
    /// predictor against regressions.
    unsigned int             iteration_budget;
    /// false: the continuation from the uniform initial guess (the 2D
    /// path, and the fallback of the shooting).
    bool                     shooting = true;
    /// Test-name suffix of a case run again on another mesh.
    std::string              mesh = "";
  };

  std::ostream &operator<<(std::ostream &out, const ReferenceCase &c)
  {
    return out << c.name << c.mesh << (c.shooting ? "" : "-continuation");
  }

  class NonlocalCouette : public ::testing::TestWithParam<ReferenceCase>
  {};
} // namespace

// The bundled example with only the physical parameters of each case
// changed (no solver tuning), against the independent Riccati reference of
// validation/couette-1d: relative error in v_theta wherever
// |v_theta| / v_wall >= 1e-10, and the wall stress ratio from the torque.
TEST_P(NonlocalCouette, MatchesIndependentReference)
{
  const auto     &c   = GetParam();
  const Reference ref = read_reference("validation/couette-1d/reference/" +
                                       c.name + ".csv");
  auto overrides = c.overrides;
  overrides.push_back(std::string("Nonlinear solver/Stress level shooting=") +
                      (c.shooting ? "true" : "false"));
  auto            p = read_prm("prm/couette-1d-nonlocal.prm", overrides);
  SteadySolver<1> solver(p);
  solver.setup();
  const SolveReport report = solver.solve();
  ASSERT_TRUE(report.converged);
  EXPECT_EQ(report.from_shooting, c.shooting);
  EXPECT_LE(report.iterations, c.iteration_budget);
  if (c.shooting)
    {
      EXPECT_LE(report.shooting_evaluations, 12u); // measured 4-8
    }

  const double R_in   = ref.meta.at("R_in");
  const double v_wall = std::max(std::abs(R_in * ref.meta.at("Omega_in")),
                                 std::abs(ref.meta.at("R_out") *
                                          ref.meta.at("Omega_out")));
  double       max_rel = 0;
  unsigned int n       = 0;
  for (std::size_t i = 0; i < ref.r.size(); ++i)
    if (std::abs(ref.v_theta[i]) / v_wall >= 1e-10)
      {
        const auto v = solver.point_values(dealii::Point<1>(ref.r[i]));
        max_rel = std::max(max_rel, std::abs(v.velocity / ref.v_theta[i] - 1));
        ++n;
      }
  EXPECT_GT(n, 100u);
  EXPECT_LT(max_rel, c.velocity_tolerance);
  const auto   loads = solver.wall_loads();
  EXPECT_NEAR(loads.at("outer") / loads.at("inner"), -1., 1e-9);
  const double mu_fe =
    loads.at("inner") / (2 * M_PI * R_in * R_in * ref.meta.at("P"));
  EXPECT_NEAR(mu_fe / ref.meta.at("mu_w"), 1., c.mu_w_tolerance);
}

// Issue 2 target for the default example: 1e-6 (measured 1.4e-7).
INSTANTIATE_TEST_SUITE_P(
  HardCases,
  NonlocalCouette,
  ::testing::Values(
    // Measured Newton iterations from the shooting state: 2, 2, 3, 8, 2, 3,
    // 2, 2; with continuation only: 17, 26, 69, 43, 101 (wide-gap and
    // A = 0.05 since the 1D fluidity floor, 63 and 123 before it; A = 0.05
    // varied from 81 to 123 with round-off differences of the linear solver).
    ReferenceCase{"default", {}, 1e-6, 1e-7, 4},
    ReferenceCase{"default-jop", {"Rheology/Local law=jop"}, 1.5e-6, 1e-7, 4},
    ReferenceCase{"creep",
                  {"Boundary conditions/Inner wall angular velocity=1e-5"},
                  1e-6, 1e-7, 4},
    ReferenceCase{"fast-jop",
                  {"Rheology/Local law=jop",
                   "Boundary conditions/Inner wall angular velocity=400"},
                  3e-5, 3e-6, 12},
    ReferenceCase{"wide-gap", {"Geometry/Outer radius=0.46"}, 3e-6, 1e-7, 4},
    ReferenceCase{"A-0.05", {"Rheology/Nonlocal amplitude=0.05"}, 2e-5, 1e-6, 5},
    ReferenceCase{"A-5", {"Rheology/Nonlocal amplitude=5"}, 1e-6, 1e-7, 4},
    ReferenceCase{"outer-rotating",
                  {"Boundary conditions/Inner wall angular velocity=0",
                   "Boundary conditions/Outer wall angular velocity=1"},
                  1e-6, 1e-7, 4},
    ReferenceCase{"default", {}, 1e-6, 1e-7, 30, false},
    ReferenceCase{"creep",
                  {"Boundary conditions/Inner wall angular velocity=1e-5"},
                  1e-6, 1e-7, 45, false},
    ReferenceCase{"fast-jop",
                  {"Rheology/Local law=jop",
                   "Boundary conditions/Inner wall angular velocity=400"},
                  3e-5, 3e-6, 105, false},
    ReferenceCase{"wide-gap", {"Geometry/Outer radius=0.46"}, 3e-6, 1e-7, 95, false},
    ReferenceCase{"A-0.05", {"Rheology/Nonlocal amplitude=0.05"}, 2e-5, 1e-6, 185,
                  false},
    // Issue 8 hard cases (exited 3 before the fluidity floor): R_out = 10
    // R_in, A < 0.1, a flowing layer thinner than a grain (0.46 d, 0.17 d);
    // the tail falls to ln g = -3135 and -7853 (reference), below the range
    // of doubles. On the example's mesh (240 cells) the error is the
    // discretisation's (measured 3.6e-4 / 5.9e-6 and 5.8e-3 / 3.5e-5 in
    // v_theta / mu_w; Newton 3 and 4 from the shooting state, 77 and 99
    // with continuation only); refined, the first is within the 1e-6 target
    // (960 cells: 3.6e-7 / 5e-9, 2 iterations), the second reaches 7.2e-6 /
    // 6.8e-8 (960 cells graded 100x, 4 iterations).
    ReferenceCase{"wide-A-0.05",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.05",
                   "Boundary conditions/Inner wall angular velocity=0.1"},
                  1e-3, 2e-5, 5},
    ReferenceCase{"wide-A-0.02",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.02",
                   "Boundary conditions/Inner wall angular velocity=0.01"},
                  2e-2, 1e-4, 6},
    ReferenceCase{"wide-A-0.05",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.05",
                   "Boundary conditions/Inner wall angular velocity=0.1",
                   "Discretization/Number of cells=960"},
                  1e-6, 2e-8, 4, true, "-960-cells"},
    ReferenceCase{"wide-A-0.02",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.02",
                   "Boundary conditions/Inner wall angular velocity=0.01",
                   "Discretization/Number of cells=960",
                   "Discretization/Mesh grading=100"},
                  2e-5, 2e-7, 6, true, "-960-cells-graded-100"},
    ReferenceCase{"wide-A-0.05",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.05",
                   "Boundary conditions/Inner wall angular velocity=0.1"},
                  1e-3, 2e-5, 115, false},
    ReferenceCase{"wide-A-0.02",
                  {"Geometry/Outer radius=0.6", "Rheology/Nonlocal amplitude=0.02",
                   "Boundary conditions/Inner wall angular velocity=0.01"},
                  2e-2, 1e-4, 150, false}),
  [](const auto &info) {
    std::string n =
      info.param.name + info.param.mesh +
      (info.param.shooting ? "" : "-continuation");
    for (auto &ch : n)
      if (!std::isalnum(static_cast<unsigned char>(ch)))
        ch = '_';
    return n;
  });

TEST(Solutions, TwoDimensionalAnnulusWithFreeEndsReducesToTheRadialProblem)
{
  // Meridional (r,z) solver on a cell whose bottom and top are traction
  // free with zero fluidity flux, under uniform pressure: the flow cannot
  // depend on z, so the 2D solution must be the 1D one (same radial mesh,
  // same weak form: each fluidity test function in turn).
  for (const std::string test_function : {"psi", "psi/g"})
  {
  SCOPED_TRACE("Fluidity test function = " + test_function);
  const std::vector<std::string> common = {
    "Discretization/Degree=2", "Discretization/Number of cells=60",
    "Discretization/Fluidity test function=" + test_function};
  auto p1 = read_prm("prm/couette-1d-nonlocal.prm", common);
  auto overrides = common;
  overrides.push_back("Dimension=2");
  overrides.push_back("Geometry/Height=0.01");
  overrides.push_back("Discretization/Number of cells along z=2");
  overrides.push_back("Boundary conditions/Bottom=free");
  overrides.push_back("Boundary conditions/Top surface=free");
  // the same weak form as 1D: the pointwise stress ratio in the fluidity
  // source (1D has no cell stress ratio, cell_stress_ratio.h)
  overrides.push_back("Discretization/Cell stress ratio width=0");
  auto p2 = read_prm("prm/couette-1d-nonlocal.prm", overrides);

  SteadySolver<1> radial(p1);
  radial.setup();
  ASSERT_TRUE(radial.solve().converged);
  SteadySolver<2> meridional(p2);
  meridional.setup();
  ASSERT_TRUE(meridional.solve().converged);

  const double torque_1d = radial.wall_loads()["inner"];
  const double torque_2d = meridional.wall_loads()["inner"] / 0.01;
  EXPECT_NEAR(torque_2d / torque_1d, 1., 1e-8);
  EXPECT_NEAR(meridional.wall_loads()["outer"] / meridional.wall_loads()["inner"],
              -1., 1e-8);
  // the top profile against the radial one at the same points: 1e-6
  // relative in v_theta wherever v_theta / v_wall >= 1e-8
  const auto top = meridional.profile(), line = radial.profile();
  ASSERT_EQ(top.size(), line.size());
  const double v_wall = 0.06; // inner wall 1 rad/s at R_in
  unsigned int compared = 0;
  for (std::size_t i = 0; i < top.size(); ++i)
    if (std::abs(line[i].velocity) / v_wall >= 1e-8)
      {
        EXPECT_NEAR(top[i].coordinate, line[i].coordinate, 1e-14);
        EXPECT_NEAR(top[i].velocity / line[i].velocity, 1., 1e-6)
          << "r = " << line[i].coordinate;
        ++compared;
      }
  EXPECT_GT(compared, 50u);
  for (const double r : {0.0605, 0.063, 0.07, 0.09})
    for (const double z : {0.001, 0.005, 0.0099})
      {
        const auto v1 = radial.point_values(dealii::Point<1>(r));
        const auto v2 = meridional.point_values(dealii::Point<2>(r, z));
        EXPECT_NEAR(v2.velocity / v1.velocity, 1., 1e-7) << r << ", " << z;
        EXPECT_NEAR(v2.g / v1.g, 1., 1e-7) << r << ", " << z;
      }
  }
}

// The stress ratio in the output (profiles, point values, mu_wall, VTU) is
// the one the fluidity equation uses, the cell stress ratio of 2D
// (cell_stress_ratio.h), against the analytic one: in a Couette cell
// without gravity (the 2D annulus with free ends, uniform P) the torque
// balance gives tau r^2 = T / (2 pi H), so mu(r) = T / (2 pi H P r^2) with
// T the inner wall's torque (from the wall reactions, not from the output
// points). On 30 cells of degree 2 the cell stress ratio follows it within
// 4.5 % across the whole gap, g falling by 11 decades (measured), while the
// pointwise gamma_dot / g (mu_pointwise) swings by up to 94 % in the
// creeping cells, where g varies by several e-folds per cell.
TEST(Solutions, TwoDimensionalAnnulusOutputsTheCellStressRatio)
{
  auto p = read_prm("prm/couette-1d-nonlocal.prm",
                    {"Dimension=2", "Geometry/Height=0.01",
                     "Discretization/Number of cells along z=2",
                     "Boundary conditions/Bottom=free",
                     "Boundary conditions/Top surface=free",
                     "Discretization/Degree=2",
                     "Discretization/Number of cells=30"});
  ASSERT_GT(p.discretization.cell_stress_ratio_width, 0.);
  SteadySolver<2> solver(p);
  solver.setup();
  ASSERT_TRUE(solver.solve().converged);
  const double T = solver.wall_loads()["inner"];
  const double H = 0.01, P = 1e4;
  const auto   mu_exact = [&](const double r) {
    return T / (2. * M_PI * H * P * r * r);
  };
  double worst_cell = 0., worst_pointwise = 0.;
  const auto top = solver.profile();
  ASSERT_GT(top.size(), 50u);
  for (const auto &v : top)
    {
      const double exact = mu_exact(v.coordinate);
      worst_cell = std::max(worst_cell, std::abs(v.mu / exact - 1.));
      worst_pointwise =
        std::max(worst_pointwise, std::abs(v.mu_pointwise / exact - 1.));
    }
  EXPECT_LT(worst_cell, 0.06);
  EXPECT_GT(worst_pointwise, 0.5); // the pointwise one is not what mu is
  EXPECT_GT(top.back().g / top.front().g, 0.); // g stays positive
  EXPECT_LT(top.back().g / top.front().g, 1e-9); // across the creeping zone
  // inside the cell, off the faces, and at the inner wall (resolved cells:
  // the discretisation error alone)
  for (const double r : {0.0625, 0.075, 0.09, 0.11})
    {
      const auto v = solver.point_values(dealii::Point<2>(r, 0.0037));
      EXPECT_NEAR(v.mu / mu_exact(r), 1., 0.06) << "r = " << r;
    }
  EXPECT_NEAR(solver.point_values(dealii::Point<2>(0.06, 0.005)).mu /
                mu_exact(0.06),
              1., 2e-3);
}

// The Picard baseline reaches the same discrete solution as Newton (both
// to the default tolerance 1e-12), converging linearly.
TEST(Solutions, PicardReachesTheNewtonSolution)
{
  auto newton_parameters = read_prm("prm/couette-1d-nonlocal.prm");
  auto picard_parameters = read_prm(
    "prm/couette-1d-nonlocal.prm",
    {"Nonlinear solver/Method=picard", "Nonlinear solver/Maximum iterations=500"});
  SteadySolver<1> newton(newton_parameters), picard(picard_parameters);
  newton.setup();
  picard.setup();
  ASSERT_TRUE(newton.solve().converged);
  const SolveReport report = picard.solve();
  ASSERT_TRUE(report.converged);
  EXPECT_GT(report.iterations, 30u); // linear, not quadratic, convergence
  const auto a = newton.profile(), b = picard.profile();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    {
      if (std::abs(a[i].velocity) > 1e-10 * 0.06)
        {
          EXPECT_NEAR(b[i].velocity / a[i].velocity, 1., 1e-8)
            << "r = " << a[i].coordinate;
        }
    }
}

// Plane shear under gravity (pressure varies along the layer, stress ratio
// ~ 1/P): the shooting state and the continuation reach the same discrete
// solution, the shooting in a few Newton iterations.
TEST(Solutions, ShootingAndContinuationAgreeInPlaneShearUnderGravity)
{
  auto shot_parameters = read_prm("prm/plane-shear-gravity.prm");
  auto continued_parameters =
    read_prm("prm/plane-shear-gravity.prm",
             {"Nonlinear solver/Stress level shooting=false"});
  SteadySolver<1> shot(shot_parameters), continued(continued_parameters);
  shot.setup();
  continued.setup();
  const SolveReport report = shot.solve();
  ASSERT_TRUE(report.converged);
  EXPECT_TRUE(report.from_shooting);
  EXPECT_LE(report.iterations, 5u); // measured 3
  const SolveReport reference = continued.solve();
  ASSERT_TRUE(reference.converged);
  EXPECT_FALSE(reference.from_shooting);
  const auto a = shot.profile(), b = continued.profile();
  ASSERT_EQ(a.size(), b.size());
  const double v_top = std::abs(a.back().velocity);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(b[i].velocity) > 1e-10 * v_top)
      {
        EXPECT_NEAR(a[i].velocity / b[i].velocity, 1., 1e-8)
          << "y = " << a[i].coordinate;
      }
}

// Maximum iterations bounds the Newton iterations of all continuation
// stages together (the creep case needs 26 with continuation only).
TEST(Solutions, MaximumIterationsBoundsAllContinuationStages)
{
  auto p = read_prm("prm/couette-1d-nonlocal.prm",
                    {"Boundary conditions/Inner wall angular velocity=1e-5",
                     "Nonlinear solver/Stress level shooting=false",
                     "Nonlinear solver/Maximum iterations=12",
                     "Nonlinear solver/Verbose=false"});
  SteadySolver<1> solver(p);
  solver.setup();
  const SolveReport report = solver.solve();
  EXPECT_FALSE(report.converged);
  EXPECT_LE(report.iterations, 12u);
  EXPECT_NE(report.failure_reason.find("did not reach"), std::string::npos)
    << report.failure_reason;
}
