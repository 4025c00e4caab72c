// The averaging window: trend test, choice of a steady window, shear rate
// across the Lees–Edwards boundary, and a Lees–Edwards run that reaches
// homogeneous shear.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <omp.h>
#include <sstream>

using namespace granulo::dem;

namespace
{
  /// Run @p prm like test::run and return what the run wrote to stderr.
  std::string run_capturing_stderr(const RunParameters &prm, bool &done)
  {
    std::ostringstream err;
    std::streambuf    *old = std::cerr.rdbuf(err.rdbuf());
    try
      {
        done = test::run(prm);
      }
    catch (...)
      {
        std::cerr.rdbuf(old);
        throw;
      }
    std::cerr.rdbuf(old);
    return err.str();
  }
} // namespace

// Least squares by hand: y = (1, 2, 4, 4, 4) at x = 0..4 has mean 3,
// slope sum (x - 2)(y - 3) / sum (x - 2)^2 = 8/10 = 0.8, residuals
// y - 3 - 0.8 (x - 2) = (-0.4, -0.2, 1, 0.2, -0.6), rss = 1.6, slope error
// sqrt(1.6 / 3 / 10),
// drift over the four block spacings 3.2 +- 4 sqrt(1.6/30) = 0.9238: a
// significant trend. Noise without trend is steady.
TEST(dem_steady_window, LinearTrendByHand)
{
  const Trend t = linear_trend({1, 2, 4, 4, 4});
  EXPECT_NEAR(t.mean, 3, 1e-12);
  EXPECT_NEAR(t.drift, 3.2, 1e-12);
  EXPECT_NEAR(t.error, 4 * std::sqrt(1.6 / 30), 1e-12);
  EXPECT_FALSE(t.steady);
  const Trend flat = linear_trend({1, -1, 1, -1, 1, -1});
  EXPECT_TRUE(flat.steady);
  EXPECT_FALSE(linear_trend({1, 2, 3, 4}).steady); // exact line: zero error
}

namespace
{
  /// One bin of volume 1 whose contact stress is diag(p, p, p) with
  /// sigma_xy = mu p and solid fraction phi.
  std::vector<BinSums> uniform_sample(double p, double mu, double phi)
  {
    std::vector<BinSums> s(2);
    for (auto &b : s)
      {
        b.samples      = 1;
        b.hi           = 1;
        b.bin_volume   = 1;
        b.solid_volume = phi;
        for (int a = 0; a < 3; ++a)
          b.contact[a][a] = p;
        b.contact[0][1] = b.contact[1][0] = mu * p;
      }
    return s;
  }
} // namespace

// 40 segments: phi compacts linearly over the first 16 and is then
// constant up to a small alternating noise, P and mu are steady. The chosen
// window starts where the compaction has ended (within a block of it); a
// run that compacts all along is reported as not steady.
TEST(dem_steady_window, WindowStartsWhereTheDriftHasEnded)
{
  ProfileAccumulator compacting(2, 10, 40), drifting(2, 10, 40);
  for (unsigned int q = 0; q < 40; ++q)
    {
      const double noise = (q % 2 ? 1 : -1) * 1e-4;
      compacting.add(q, uniform_sample(1e4, 0.45, std::min(0.58, 0.50 + 0.005 * q) + noise));
      drifting.add(q, uniform_sample(1e4 * (1 + 0.01 * q), 0.45, 0.58 + noise));
    }
  const WindowChoice c = choose_steady_window(compacting, 10);
  EXPECT_TRUE(c.tested);
  EXPECT_TRUE(c.steady);
  EXPECT_GE(c.first, 14u);
  EXPECT_LE(c.first, 20u);
  EXPECT_NEAR(c.phi.mean, 0.58, 1e-3);
  const WindowChoice d = choose_steady_window(drifting, 10);
  EXPECT_TRUE(d.tested);
  EXPECT_FALSE(d.steady);
  EXPECT_FALSE(d.P.steady);
  EXPECT_EQ(d.first, 30u); // the shortest window
}

// Lees–Edwards: the first and last bins take the central difference with
// the periodic image of the opposite bin. Four bins of width 1 (period 4)
// with v = 3 y' + e_k where y' is the bin centre and e = (0.4, 0, 0, -0.4)
// a deviation of the end bins: bin 0 then has (v_1 - (v_3 - 3 * 4)) / 2 =
// ((4.5) - (10.5 - 0.4 - 12)) / 2 = 3.2, bin 3 (v_0 + 12 - v_2) / 2 = 3.2;
// a one-sided difference would give 2.6.
TEST(dem_steady_window, LeesEdwardsEndBinsUseThePeriodicImage)
{
  std::vector<BinSums> sums(4);
  const double         e[4] = {0.4, 0, 0, -0.4};
  for (int k = 0; k < 4; ++k)
    {
      BinSums &b    = sums[k];
      b.samples     = 1;
      b.lo          = k;
      b.hi          = k + 1;
      b.bin_volume  = 1;
      b.mass        = 1;
      b.momentum[0] = 3 * (k + 0.5) + e[k];
      for (int a = 0; a < 3; ++a)
        b.contact[a][a] = 1;
    }
  ProfileGeometry le{false, 1, 0, 0, 0, 3.0};
  const auto      v = evaluate_bins(sums, le, 1, 1);
  EXPECT_NEAR(v[0].gamma_dot, 3.2, 1e-12);
  EXPECT_NEAR(v[1].gamma_dot, (7.5 - (1.5 + 0.4)) / 2, 1e-12);
  EXPECT_NEAR(v[3].gamma_dot, 3.2, 1e-12);
  ProfileGeometry walls{false, 1, 0, 0, 0, 0.0};
  EXPECT_NEAR(evaluate_bins(sums, walls, 1, 1)[0].gamma_dot, 4.5 - 1.9, 1e-12);
}

// A small Lees–Edwards box (600 spheres, 10 x 5.5 x 10 diameters, I = 0.1,
// P = 10 kPa) prepared over 2 strain units and sheared for 10 more reaches
// homogeneous shear: every bin's shear rate (4 bins) is within 5 % of the
// imposed 100 1/s, sigma_xy is the same in every bin within two error
// bars, the servo holds P, and the window is found steady. (The bins'
// rates fluctuate slowly about the imposed one: with 300 spheres in a
// 7 x 7 cross-section and 5 bins four seeds gave spreads of +-5 to +-9 %
// after 10 strain units, with or without the servo's velocity dilation;
// this box gave 97.7-102.3 for seeds 1-4.)
TEST(dem_steady_window, LeesEdwardsRunReachesHomogeneousShear)
{
  auto prm               = test::small_simple_shear("homogeneous");
  prm.n_particles        = 600;
  prm.box_x_diameters    = 10;
  prm.box_z_diameters    = 10;
  prm.preparation_strain = 2;
  prm.n_steps            = 100000;
  prm.sample_interval    = 100;
  prm.time_series_interval = 100;
  prm.averaging_start    = 0;
  prm.n_bins             = 4;
  bool              done    = false;
  const std::string err     = run_capturing_stderr(prm, done);
  ASSERT_TRUE(done);
  EXPECT_EQ(err.find("not steady"), std::string::npos) << err;
  const std::string file    = prm.output_directory + "/profile.csv";
  const auto        rate    = test::csv_column(file, "gamma_dot");
  const auto        sxy     = test::csv_column(file, "s_xy");
  const auto        sxy_err = test::csv_column(file, "s_xy_err");
  const double      imposed = 0.1 * std::sqrt(1e4 / 2500) / 0.002;
  ASSERT_EQ(rate.size(), 4u);
  double mean_sxy = 0;
  for (std::size_t k = 0; k < 4; ++k)
    {
      EXPECT_NEAR(rate[k], imposed, 0.05 * imposed) << "bin " << k;
      mean_sxy += sxy[k] / 4;
    }
  for (std::size_t k = 0; k < 4; ++k)
    {
      EXPECT_GT(sxy_err[k], 0);
      EXPECT_LE(std::abs(sxy[k] - mean_sxy), 2 * sxy_err[k]) << "bin " << k;
    }
  const auto s = test::summary(prm);
  EXPECT_EQ(s["preparation_steps"], 20000);
  EXPECT_TRUE(s["window"]["steady"].get<bool>());
  EXPECT_NEAR(double(s["steady"]["P"]["mean"]), 1e4, 200);
}

// A run that is still compacting when it ends: 400 spheres from the loose
// start (phi = 0.3), no preparation, 3,000 steps (0.27 strain units at
// I = 0.1), the window from the start of the run. No tail of it is steady
// (phi rises all along), so summary.json says window.steady = false, names
// the drifting quantity, and the run warns on stderr with the drift and
// what to do; the outputs are still written.
TEST(dem_steady_window, UnsteadyWindowIsReportedAndWarnedAbout)
{
  auto prm            = test::small_simple_shear("unsteady");
  prm.averaging_start = 0;
  bool              done = false;
  const std::string err  = run_capturing_stderr(prm, done);
  ASSERT_TRUE(done);
  const auto s = test::summary(prm);
  ASSERT_TRUE(s["window"]["tested"].get<bool>());
  EXPECT_FALSE(s["window"]["steady"].get<bool>());
  EXPECT_FALSE(s["window"]["phi"]["steady"].get<bool>());
  EXPECT_GT(std::abs(double(s["window"]["phi"]["drift"])), 2 * double(s["window"]["phi"]["error"]));
  EXPECT_NE(err.find("granulo dem: warning: the averaging window"), std::string::npos) << err;
  EXPECT_NE(err.find("is not steady: phi drifts by"), std::string::npos) << err;
  EXPECT_NE(err.find("run longer"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::exists(prm.output_directory + "/profile.csv"));
}

// What a wall reports, on a hand-made state: a grain (d = 2 mm, frictionless)
// resting 0.1 mm into a wall sphere (d = 2 mm) of a plate moving at
// 0.3 m/s, the grain at 0.1 m/s. The contact force is k_n delta =
// 1e5 N/m * 1e-4 m = 10 N (no normal approach, no friction), so the wall's
// normal stress is 10 N / 1e-4 m^2 = 1e5 Pa, its surface one sphere radius
// above its centres (y = 1 mm), one grain touches it, and the slip is
// 0.3 - 0.1 = 0.2 m/s.
TEST(dem_steady_window, WallStressAndSlipOfAHandMadeContact)
{
  Scene s;
  s.type                  = SceneType::plane_shear_gravity;
  s.geometry              = {false, 1, 0, 0, 0};
  s.bin_span              = 1e-4;
  auto &sim               = s.sim;
  sim.box.periodic        = {{false, false, false}};
  sim.box.lo              = {-0.01, -0.01, -0.01};
  sim.box.length          = {0.02, 0.02, 0.02};
  test::use_hand_made_contact_law(sim.contact, 0);
  sim.walls.resize(1);
  sim.walls[0].velocity = {0.3, 0, 0};
  s.bottom_wall         = 0;
  sim.particles.add({0, 0, 0}, 0.002, 2500, 2, 0, {0.3, 0, 0});
  sim.particles.add({0, 0.0019, 0}, 0.002, 2500, 1, free_particle, {0.1, 0, 0});
  omp_set_num_threads(1);
  sim.initialize(0.0002);
  const auto w = sample_walls(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].normal_force, 10, 1e-9);
  EXPECT_NEAR(w[0].flow_force, 0, 1e-12);
  EXPECT_NEAR(w[0].surface, 0.001, 1e-15);
  EXPECT_NEAR(w[0].area, 1e-4, 1e-18);
  EXPECT_EQ(w[0].grains, 1);
  EXPECT_NEAR(w[0].grain_momentum / w[0].grain_mass, 0.1, 1e-15);
  EXPECT_NEAR((w[0].wall_momentum - w[0].grain_momentum) / w[0].grain_mass, 0.2, 1e-15);
}

// The annulus: a wall sphere (d = 2 mm) of the inner cylinder, centre at
// r = 20 mm on the x axis, the cylinder turning at 5 rad/s (the sphere at
// (0, 0.1, 0) m/s), and a frictionless grain (d = 2 mm) 0.1 mm into it at
// 30 degrees from the radius: centre (20 + 1.9 cos 30, 1.9 sin 30, 0) mm.
// The grain moves with the wall sphere plus 0.05 m/s along the tangent of
// the contact (no normal approach), so the only force is k_n delta = 10 N
// along the line of centres n = (cos 30, sin 30, 0). On the wall -10 n:
// torque about the axis x F_y - y F_x = 0.02 * (-10 sin 30) = -0.1 N m,
// radial force 10 cos 30 = 8.660 N away from the grains (outward normal of
// the grains' side: towards the axis), flow (theta = y there) force -5 N;
// surface one sphere radius out, r = 21 mm, lever arm the surface radius,
// area 2 pi r times the height. The grain's theta velocity is its velocity
// along (-sin phi, cos phi) at its polar angle phi, the wall's there
// 5 rad/s times the grain's radius.
TEST(dem_steady_window, AnnulusWallTorqueOfAHandMadeContact)
{
  Scene s;
  s.type                  = SceneType::annular;
  s.geometry              = {true, 1, 0, 0, 0};
  s.bin_span              = 0.01;
  auto &sim               = s.sim;
  sim.box.periodic        = {{false, false, false}};
  sim.box.lo              = {-0.05, -0.05, -0.01};
  sim.box.length          = {0.1, 0.1, 0.02};
  test::use_hand_made_contact_law(sim.contact, 0);
  sim.walls.resize(1);
  sim.walls[0].motion           = WallGroup::Motion::rotating;
  sim.walls[0].angular_velocity = 5;
  s.inner_wall                  = 0;
  const double alpha = M_PI / 6, u = 0.05;
  const Vec3   grain{0.02 + 0.0019 * std::cos(alpha), 0.0019 * std::sin(alpha), 0};
  const Vec3   v_grain{-u * std::sin(alpha), 0.1 + u * std::cos(alpha), 0};
  sim.particles.add({0.02, 0, 0}, 0.002, 2500, 2, 0, {0, 0.1, 0});
  sim.particles.add(grain, 0.002, 2500, 1, free_particle, v_grain);
  omp_set_num_threads(1);
  sim.initialize(0.0002);
  const auto w = sample_walls(s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].torque, -0.1, 1e-12);
  EXPECT_NEAR(w[0].normal_force, 10 * std::cos(alpha), 1e-9);
  EXPECT_NEAR(w[0].flow_force, -10 * std::sin(alpha), 1e-9);
  EXPECT_NEAR(w[0].surface, 0.021, 1e-15);
  EXPECT_NEAR(w[0].arm, 0.021, 1e-15);
  EXPECT_NEAR(w[0].area, 2 * M_PI * 0.021 * 0.01, 1e-15);
  EXPECT_EQ(w[0].grains, 1);
  const double phi     = std::atan2(grain.y, grain.x);
  const double v_theta = -v_grain.x * std::sin(phi) + v_grain.y * std::cos(phi);
  const double r_grain = std::hypot(grain.x, grain.y);
  EXPECT_NEAR(w[0].grain_momentum / w[0].grain_mass, v_theta, 1e-14);
  EXPECT_NEAR(w[0].wall_momentum / w[0].grain_mass, 5 * r_grain, 1e-14);
}
