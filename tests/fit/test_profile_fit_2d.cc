// The profile fit with the 2D solver as its forward model: a synthetic
// profile of a coarse split-bottom cell, made by the solver at a known A
// along one radial line (the test evaluates the solution at (r, z) itself),
// is fitted from the start A = 0.48 and gives A back within its interval;
// taken as the profile of another line, it does not fit.

#include <granulo/core/input_error.h>
#include <granulo/fem/steady_solver.h>
#include <granulo/fit/fits.h>

#include "read_problem_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>

using namespace granulo;

namespace
{
  /// prm/split-bottom.prm made coarse: d = 1 mm, H = 20 mm, 20 x 10 cells
  /// of degree 2 (1722 unknowns; the default start converges in 29 Newton
  /// iterations at A = 0.48).
  fem::ProblemParameters coarse_split_bottom()
  {
    return fem::testing::read_prm("prm/split-bottom.prm",
                                  {"Material/Grain diameter=0.001", "Geometry/Height=0.02",
                                   "Discretization/Number of cells=20",
                                   "Discretization/Number of cells along z=10",
                                   "Mesh refinement/Type=fixed"});
  }

  std::string temp_file(const std::string &name)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("granulo-fit2d-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }
} // namespace

// Mid-height line z = H/2 (Fit/Profile = mid-height), A = 0.8, 40 points
// uniform in r, multiplicative noise exp(N(0, 0.02)) (seed 7), err = 0.02 v.
TEST(ProfileFit2D, SplitBottomMidHeightRoundTrip)
{
  const double A_true = 0.8;
  auto         scene  = coarse_split_bottom();
  ASSERT_EQ(scene.rheology.A, 0.48); // the fit's start
  const double z = 0.5 * scene.geometry.height;

  const std::string file = temp_file("split-bottom-mid-height.csv");
  unsigned int      n    = 0;
  {
    auto truth       = scene;
    truth.rheology.A = A_true;
    fem::SteadySolver<2> s(truth);
    s.setup();
    ASSERT_TRUE(s.solve().converged);
    std::mt19937                     rng(7);
    std::normal_distribution<double> normal(0., 1.);
    std::ofstream                    out(file);
    out << std::setprecision(12) << "r,v_theta,v_theta_err\n";
    const auto &g = scene.geometry;
    for (int i = 1; i < 40; ++i) // the inner wall (at rest) is left out
      {
        const double r = g.inner_radius + (g.outer_radius - g.inner_radius) * i / 40.;
        const double v = s.point_values(dealii::Point<2>(r, z)).velocity;
        ASSERT_GT(v, 0.) << r;
        out << r << ',' << v * std::exp(0.02 * normal(rng)) << ',' << 0.02 * v << '\n';
        ++n;
      }
  }

  fit::FitParameters f;
  f.type         = fit::FitParameters::Type::profile;
  f.data_file    = file;
  f.prm_file     = "test.prm";
  f.profile_line = fit::FitParameters::ProfileLine::mid_height;
  const auto out = fit::fit_profile(scene, f);
  ASSERT_EQ(out.fits.size(), 1u);
  const auto &q = out.fits[0].parameters[0];
  EXPECT_EQ(q.name, "Nonlocal amplitude");
  EXPECT_LE(q.ci95_low, A_true) << q.value;
  EXPECT_GE(q.ci95_high, A_true) << q.value;
  EXPECT_LT(std::abs(q.value / A_true - 1.), 0.05) << q.value;
  EXPECT_LT(q.ci95_high / q.ci95_low, 1.3) << q.value; // the data determine A
  EXPECT_NEAR(out.fits[0].reduced_chi2, 1., 0.6);
  EXPECT_EQ(out.fits[0].residuals.size(), n);
  EXPECT_EQ(out.extra["profile"]["line"].get<std::string>(), "mid-height");
  EXPECT_DOUBLE_EQ(out.extra["profile"]["z"].get<double>(), z);
  EXPECT_LT(out.forward_solves, 25u);
  // the model column is the solution on that line
  for (const auto &p : out.points)
    EXPECT_GT(p.model, 0.) << p.x;

  // the line matters: the same data taken as the surface profile do not
  // fit (measured: A = 0.62, reduced chi^2 34)
  f.profile_line           = fit::FitParameters::ProfileLine::surface;
  const auto as_surface    = fit::fit_profile(scene, f);
  EXPECT_GT(as_surface.fits[0].reduced_chi2, 5.);
  EXPECT_LT(as_surface.fits[0].parameters[0].ci95_high, A_true);
  EXPECT_EQ(as_surface.extra["profile"]["line"].get<std::string>(), "surface");
}

// Fit/Profile names a line of a 2D solution: a 1D scene refuses the others.
TEST(ProfileFit2D, OneDimensionalSceneHasOneProfile)
{
  const auto p = fem::testing::read_prm("prm/couette-1d-nonlocal.prm");
  fit::FitParameters f;
  f.data_file    = "prm/data/couette-xi-profile.csv";
  f.prm_file     = "test.prm";
  f.profile_line = fit::FitParameters::ProfileLine::bottom;
  try
    {
      fit::fit_profile(p, f);
      FAIL() << "a 1D scene took Fit/Profile = bottom";
    }
  catch (const core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("test.prm: Fit/Profile"), std::string::npos)
        << e.what();
    }
}
