// The continuum model's stress definitions on a hand-built stress tensor,
// and the box servo measuring the stress that the profiles report.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

using namespace granulo::dem;

namespace
{
  /// Bin [lo, lo+1] of volume 2 holding two spheres of mass 1 with local
  /// velocities (u+1, 1, 0) and (u-1, -1, 0), and the contact sums
  /// sum f (x) d = 2 * [[9, 4.2, 0.4], [3.8, 10, -0.2], [0.4, -0.2, 8]].
  BinSums hand_built_bin(double lo, double u)
  {
    BinSums b;
    b.samples      = 1;
    b.lo           = lo;
    b.hi           = lo + 1;
    b.bin_volume   = 2;
    b.solid_volume = 1.2;
    b.mass         = 2;
    const double v[2][3] = {{u + 1, 1, 0}, {u - 1, -1, 0}};
    for (const auto &w : v)
      for (int a = 0; a < 3; ++a)
        {
          b.momentum[a] += w[a];
          for (int c = 0; c < 3; ++c)
            b.mvv[a][c] += w[a] * w[c];
        }
    const double contact[3][3] = {{9, 4.2, 0.4}, {3.8, 10, -0.2}, {0.4, -0.2, 8}};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        b.contact[a][c] = 2 * contact[a][c];
    return b;
  }
} // namespace

// By hand: the fluctuations are +-(1, 1, 0), so the kinetic stress is
// sum m v'v' / V = [[1, 1, 0], [1, 1, 0], [0, 0, 0]], and with the
// symmetrised contact part sigma = [[10, 5, 0.4], [5, 11, -0.2],
// [0.4, -0.2, 8]] (compression positive). Then P = 29/3, tau = 5,
// mu = 15/29, mu_normal = 5/11, N_1 = 10 - 11 = -1, N_2 = 11 - 8 = 3, the
// deviator's diagonal is (1/3, 4/3, -5/3), so sigma':sigma' = 42/9 +
// 2 (25 + 0.16 + 0.04) and tau_bar = sqrt(sigma':sigma'/2) = 5.24722...
// The second bin (one unit higher) moves 2 faster: gamma_dot = 2, and with
// d = 0.1, rho_p = 2.5, I = 2 * 0.1 / sqrt((29/3) / 2.5), g = 2 / (15/29).
TEST(dem_stress_definitions, HandBuiltTensorGivesTheContinuumQuantities)
{
  const std::vector<BinSums> sums = {hand_built_bin(0, 1), hand_built_bin(1, 3)};
  const ProfileGeometry      slab{false, 1, 0, 0, 0};
  const auto                 v = evaluate_bins(sums, slab, 0.1, 2.5);
  ASSERT_EQ(v.size(), 2u);
  for (const auto &b : v)
    {
      EXPECT_NEAR(b.stress[0][1], 5.2, 1e-12); // unsymmetrised: 4.2 + 1
      EXPECT_NEAR(b.P, 29.0 / 3.0, 1e-12);
      EXPECT_NEAR(b.tau, 5, 1e-12);
      EXPECT_NEAR(b.mu, 15.0 / 29.0, 1e-12);
      EXPECT_NEAR(b.mu_normal, 5.0 / 11.0, 1e-12);
      EXPECT_NEAR(b.N_1, -1, 1e-12);
      EXPECT_NEAR(b.N_2, 3, 1e-12);
      EXPECT_NEAR(b.tau_bar, 5.2472214, 1e-7);
      EXPECT_NEAR(b.phi, 0.6, 1e-12);
      EXPECT_NEAR(b.gamma_dot, 2, 1e-12);
      EXPECT_NEAR(b.I, 0.2 / std::sqrt(29.0 / 3.0 / 2.5), 1e-12);
      EXPECT_NEAR(b.g, 2 * 29.0 / 15.0, 1e-12);
    }
  EXPECT_NEAR(v[0].velocity[0], 1, 1e-12);
  EXPECT_NEAR(v[1].velocity[0], 3, 1e-12);

  // Whole domain: the same tensor in both bins, the kinetic part about
  // each bin's own mean (the step of 2 in the mean flow between the bins
  // is not a kinetic stress).
  const auto w = whole_domain(sums);
  EXPECT_NEAR(w.P, 29.0 / 3.0, 1e-12);
  EXPECT_NEAR(w.mu, 15.0 / 29.0, 1e-12);
  EXPECT_NEAR(w.phi, 0.6, 1e-12);
}

// The box servo holds the stress that profile.csv and timeseries.csv
// report. Its measurement at a step is, to round-off, the contact stress
// of the profile bins of that step (summed over the box: P in mean
// pressure mode, sigma_yy in normal-stress mode) plus the kinetic stress
// about the imposed shear flow v_x = rate (y - y_centre). The reported
// whole-domain value takes the kinetic stress about each bin's own fitted
// mean flow instead (the continuum's definition): in this compacting
// packing, whose flow is not yet homogeneous and whose kinetic stress is
// a few per cent of P, the two agree to 0.2 % of P.
TEST(dem_stress_definitions, ServoMeasuresTheReportedStress)
{
  for (const bool mean_pressure : {true, false})
    {
      auto prm                = test::small_simple_shear("servo-definition");
      prm.servo_mean_pressure = mean_pressure;
      Scene s                 = build_scene(prm);
      for (int k = 0; k < 6000; ++k)
        {
          s.sim.record_pair_forces = true;
          s.sim.advance();
        }
      const auto [lo, hi] = profile_bounds(s);
      const auto bins     = sample_bins(s, 10, lo, hi);
      const auto w        = whole_domain(bins);
      const double V      = s.sim.box.volume();
      double contact = 0, kinetic = 0;
      for (const auto &b : bins)
        contact += mean_pressure ? (b.contact[0][0] + b.contact[1][1] + b.contact[2][2]) / 3 :
                                   b.contact[1][1];
      const auto  &p      = s.sim.particles;
      const double centre = s.sim.box.lo.y + 0.5 * s.sim.box.length.y;
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          const double u = p.velocity[i].x - s.sim.box.shear_rate * (p.position[i].y - centre);
          const Vec3  &v = p.velocity[i];
          kinetic += mean_pressure ? p.mass[i] * (u * u + v.y * v.y + v.z * v.z) / 3 :
                                     p.mass[i] * v.y * v.y;
        }
      const double measured = s.sim.servo.measured_stress;
      EXPECT_NEAR(measured, (contact + kinetic) / V, 1e-9 * measured) << mean_pressure;
      EXPECT_GT(kinetic / V, 0.01 * measured);
      const double reported = mean_pressure ? w.P : w.stress[1][1];
      EXPECT_GT(reported, 0.3 * prm.pressure);
      EXPECT_NEAR(measured, reported, 2e-3 * reported) << mean_pressure;
    }
}

// Per-species fields of a hand-built bin of volume 1: two large spheres
// (mass 3, v_y = 0.2 and 0.4, solid volume 0.2 together) and three small
// ones (mass 1, v_y = -0.1, solid volume 0.3). By hand: phi_L = 0.2,
// c_L = 0.2 / 0.5 = 0.4, mixture v_y = (0.6 + 1.2 - 0.3) / 9 = 1/6,
// w_L = 0.3 - 1/6 = 2/15, w_S = -0.1 - 1/6 = -4/15 (and m_L w_L + m_S w_S
// = 0.8 - 0.8 = 0: no net flux relative to the mixture).
TEST(dem_stress_definitions, SpeciesFractionAndSegregationVelocities)
{
  BinSums b;
  b.samples            = 1;
  b.hi                 = 1;
  b.bin_volume         = 1;
  b.solid_volume       = 0.5;
  b.solid_volume_large = 0.2;
  b.mass               = 9;
  b.mass_large         = 6;
  b.momentum[1]        = 3 * 0.2 + 3 * 0.4 - 3 * 0.1;
  b.momentum_large[1]  = 3 * 0.2 + 3 * 0.4;
  for (int a = 0; a < 3; ++a)
    b.contact[a][a] = 1;
  const auto v = evaluate_bins({b}, ProfileGeometry{}, 1, 1)[0];
  EXPECT_NEAR(v.phi_large, 0.2, 1e-15);
  EXPECT_NEAR(v.c_large, 0.4, 1e-15);
  EXPECT_NEAR(v.w_large, 2.0 / 15.0, 1e-15);
  EXPECT_NEAR(v.w_small, -4.0 / 15.0, 1e-15);
}

namespace
{
  /// An open scene of far-apart spheres (no contacts), binned along y.
  Scene open_scene()
  {
    omp_set_num_threads(1);
    Scene s;
    s.type                = SceneType::plane_shear_gravity;
    s.geometry            = {false, 1, 0, 0, 0};
    s.bin_span            = 1;
    auto &sim             = s.sim;
    sim.box.lo            = {0, 0, 0};
    sim.box.length        = {1, 0.1, 1};
    test::use_hand_made_contact_law(sim.contact, 0.5);
    return s;
  }
} // namespace

// The kinetic stress is the momentum flux about the mean flow field, not
// about the bin's mean velocity. Four spheres of mass m in one bin of
// height h = 0.1 m at offsets delta = (-3, -1, 1, 3) h/8 from its centre
// move with a mean shear v_x = G delta (G = 50 1/s) plus fluctuations
// a (1, -1, -1, 1) in x and y (a = 0.01 m/s; orthogonal to 1 and to
// delta, so the fit leaves them whole). By hand: sum m u_x u_x =
// sum m u_x u_y = sum m u_y u_y = 4 m a^2, and the shear across the bin is
// not a stress (about the bin's mean velocity alone sigma_xx would hold
// m G^2 sum delta^2 = 20 m G^2 h^2 / 64 more, 195 times 4 m a^2).
TEST(dem_stress_definitions, KineticStressIsAboutTheMeanFlowOfTheBin)
{
  Scene        s = open_scene();
  const double h = 0.1, G = 50, a = 0.01;
  const double delta[4] = {-3 * h / 8, -h / 8, h / 8, 3 * h / 8};
  const double u[4]     = {a, -a, -a, a};
  for (int k = 0; k < 4; ++k)
    s.sim.particles.add({0.1 + 0.2 * k, 0.5 * h + delta[k], 0.5}, 0.002, 2500, 1, free_particle,
                        {G * delta[k] + u[k], u[k], 0});
  s.sim.initialize(0.0002);
  const double m = s.sim.particles.mass[0];
  const auto   b = sample_bins(s, 1, 0, h);
  const auto   v = evaluate_bins(b, s.geometry, 0.002, 2500)[0];
  const double V = h * s.bin_span;
  EXPECT_NEAR(v.velocity[0], 0, 1e-15);
  EXPECT_NEAR(v.stress[0][0] * V, 4 * m * a * a, 1e-9 * m * a * a);
  EXPECT_NEAR(v.stress[0][1] * V, 4 * m * a * a, 1e-9 * m * a * a);
  EXPECT_NEAR(v.stress[1][1] * V, 4 * m * a * a, 1e-9 * m * a * a);
  EXPECT_NEAR(v.stress[2][2] * V, 0, 1e-9 * m * a * a);
  EXPECT_NEAR(v.P * V, 8 * m * a * a / 3, 1e-9 * m * a * a);
  // The whole-domain value takes the same kinetic stress.
  EXPECT_NEAR(whole_domain(b).P * V, 8 * m * a * a / 3, 1e-9 * m * a * a);
}

// A sphere of a Lees–Edwards box may leave the box by less than the skin
// before the next list build wraps it. Sampled, it counts in its image
// inside the box, with its image's velocity: v_x lower by rate L. Here
// (L = 0.02 m, rate 100 1/s) two spheres move with the affine flow
// v_x = rate (y - L/2), one at y = 0.005 and one above the box at
// y = 0.0201 (v_x = 1.01 m/s; its image at 0.0001 moves at -0.99 m/s).
// Both fall in the lower of two bins, with mean v_x (-0.5 - 0.99)/2 and
// no kinetic stress (both lie on the flow line).
TEST(dem_stress_definitions, LeesEdwardsSphereOutsideTheBoxCountsAsItsImage)
{
  Scene s                = open_scene();
  const double L = 0.02, rate = 100;
  s.sim.box.periodic     = {{true, true, true}};
  s.sim.box.lees_edwards = true;
  s.sim.box.length       = {L, L, L};
  s.sim.box.shear_rate   = rate;
  s.geometry.lees_edwards_rate = rate;
  s.bin_span             = L * L;
  s.sim.particles.add({0.005, 0.005, 0.005}, 0.002, 2500, 1, free_particle, {rate * (0.005 - L / 2), 0, 0});
  s.sim.particles.add({0.015, 0.015, 0.015}, 0.002, 2500, 1, free_particle, {0, 0, 0});
  s.sim.initialize(0.0002);
  for (std::size_t i = 0; i < s.sim.particles.size(); ++i)
    if (s.sim.particles.id[i] == 2)
      {
        s.sim.particles.position[i].y = 0.0201;
        s.sim.particles.velocity[i].x = rate * (0.0201 - L / 2);
      }
  const double m = s.sim.particles.mass[0];
  const auto   b = sample_bins(s, 2, 0, L);
  const auto   v = evaluate_bins(b, s.geometry, 0.002, 2500);
  EXPECT_NEAR(b[0].mass, 2 * m, 1e-18);
  EXPECT_NEAR(v[0].velocity[0], 0.5 * (-0.5 - 0.99), 1e-12);
  EXPECT_NEAR(v[0].stress[0][0], 0, 1e-12);
}
