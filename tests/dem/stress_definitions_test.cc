// The continuum model's stress definitions on a hand-built stress tensor,
// and the box servo measuring the stress that the profiles report.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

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
// report: its measurement at a step equals the whole-domain P (mean
// pressure mode) or sigma_yy (normal-stress mode) of a sample of that
// step, up to the kinetic part's reference velocity (imposed shear flow
// for the servo, each bin's mean for the profiles; the kinetic stress is
// a few per cent of P in this compacting packing; the two agree to 1e-4 of P).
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
      const auto w        = whole_domain(sample_bins(s, 10, lo, hi));
      const double reported = mean_pressure ? w.P : w.stress[1][1];
      EXPECT_GT(reported, 0.3 * prm.pressure);
      EXPECT_NEAR(s.sim.servo.measured_stress, reported, 5e-4 * reported) << mean_pressure;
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
