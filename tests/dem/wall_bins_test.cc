// Bins next to rough walls start at the walls' surfaces, not at the
// centres of the walls' spheres.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

using namespace granulo::dem;

namespace
{
  /// Plane shear between two walls (one wall sphere layer each, added by the
  /// test), periodic in x and z over 8 mm, 14 mm high from y = -2 mm, with
  /// the thesis contact law of the given friction; bins over the 8 x 8 mm
  /// cross-section.
  Scene two_wall_box(const double friction)
  {
    omp_set_num_threads(1);
    Scene s;
    s.type           = SceneType::plane_shear_gravity;
    s.geometry       = {false, 1, 0, 0, 0};
    const double L   = 0.008;
    s.bin_span       = L * L;
    auto &sim        = s.sim;
    sim.box.periodic = {{true, false, true}};
    sim.box.lo       = {0, -0.002, 0};
    sim.box.length   = {L, 0.014, L};
    test::use_hand_made_contact_law(sim.contact, friction);
    sim.walls.resize(2);
    s.bottom_wall = 0;
    s.top_wall    = 1;
    return s;
  }
} // namespace


// Two flat rough walls of spheres (d = 2 mm, square lattice of spacing
// 2 mm, no jitter) with centres at y = 0 and y = 10 mm, periodic in x and z
// (8 mm each), and between them four layers of grains (d = 2 mm) on a
// simple cubic lattice, centres at y = 2, 4, 6, 8 mm right above the wall
// spheres (touching, not overlapping). The wall surfaces are at y = 1 and
// 9 mm, so four bins of 2 mm hold one layer each and every bin has the
// lattice's solid fraction pi/6 = 0.5236. (From the sphere centres, four
// bins of 2.5 mm would give 0.349 in the end bins: the walls' half spheres
// off the bin volume, only the grains' lower halves in it.)
TEST(dem_wall_bins, BinsRunBetweenTheWallSurfaces)
{
  Scene        s   = two_wall_box(0.5);
  const double d   = 0.002;
  auto        &sim = s.sim;
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 4; ++c)
      {
        const double x = (a + 0.5) * d, z = (c + 0.5) * d;
        sim.particles.add({x, 0, z}, d, 2500, 2, 0);
        sim.particles.add({x, 0.010, z}, d, 2500, 2, 1);
        for (int layer = 1; layer <= 4; ++layer)
          sim.particles.add({x, layer * d, z}, d, 2500, 1, free_particle);
      }
  sim.initialize(0.1 * d);
  const auto [lo, hi] = profile_bounds(s);
  EXPECT_NEAR(lo, 0.001, 1e-15);
  EXPECT_NEAR(hi, 0.009, 1e-15);
  const auto bins = evaluate_bins(sample_bins(s, 4, lo, hi), s.geometry, d, 2500);
  ASSERT_EQ(bins.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(bins[k].phi, M_PI / 6, 1e-12) << "bin " << k;
}

// The annulus: the bins run from the inner cylinder's surface (its centre
// radius plus the wall spheres' radius, d_w/2 = Small diameter / 2) to the
// outer cylinder's, wherever the outer cylinder's servo has put it.
TEST(dem_wall_bins, AnnulusBinsRunBetweenTheCylinderSurfaces)
{
  auto prm        = test::small_simple_shear("annulus-bounds");
  prm.scene       = SceneType::annular;
  prm.n_particles = 2000; // a cell more than two diameters high
  Scene s         = build_scene(prm);
  const double rw = 0.5 * prm.small_diameter;
  auto [lo, hi]   = profile_bounds(s);
  EXPECT_NEAR(lo, prm.inner_radius + rw, 1e-12);
  EXPECT_NEAR(hi, s.sim.walls[1].radius - rw, 1e-12);
  for (int k = 0; k < 200; ++k)
    s.sim.advance();
  std::tie(lo, hi) = profile_bounds(s);
  EXPECT_NEAR(hi, s.sim.walls[1].radius - rw, 1e-12);
}

// profile.csv's `displacement`: each bin's mean displacement along the flow
// over the averaging window in mean diameters, |v_flow| T / d. Two bins, two
// segments (one block each) of one sample: bin 0 moves at -0.01 m/s, bin 1
// at 0.03 m/s along the flow; over a window of T = 0.5 s with d = 2 mm
// that is 0.01 * 0.5 / 0.002 = 2.5 and 0.03 * 0.5 / 0.002 = 7.5 diameters
// (with no error: both blocks move alike). In the annulus the flow is
// theta: the same numbers from v_theta.
TEST(dem_wall_bins, DisplacementOverTheWindowInDiameters)
{
  for (const bool cylindrical : {false, true})
    {
      ProfileAccumulator acc(2, 2, 2);
      std::vector<BinSums> sample(2);
      const double         v[2] = {-0.01, 0.03};
      for (int k = 0; k < 2; ++k)
        {
          BinSums &b    = sample[k];
          b.samples     = 1;
          b.lo          = 0.02 + 0.002 * k;
          b.hi          = b.lo + 0.002;
          b.bin_volume  = 1e-6;
          b.solid_volume = 0.6e-6;
          b.mass        = 2;
          b.momentum[0] = 2 * v[k];
          for (int a = 0; a < 3; ++a)
            b.contact[a][a] = 1e-6 * 1e3;
        }
      acc.add(0, sample);
      acc.add(1, sample);
      const ProfileGeometry geometry{cylindrical, 1, 0, 0, 0};
      const std::string     file =
        test::scratch(cylindrical ? "displacement-annulus.csv" : "displacement-slab.csv");
      acc.write_csv(file, geometry, 0.002, 2500, 0, 0.5);
      const auto disp     = test::csv_column(file, "displacement");
      const auto disp_err = test::csv_column(file, "displacement_err");
      ASSERT_EQ(disp.size(), 2u) << cylindrical;
      EXPECT_NEAR(disp[0], 2.5, 1e-12) << cylindrical;
      EXPECT_NEAR(disp[1], 7.5, 1e-12) << cylindrical;
      EXPECT_NEAR(disp_err[0], 0, 1e-12);
      EXPECT_NEAR(disp_err[1], 0, 1e-12);
    }
}

// A grain-wall contact counts in the end bin with the part of its branch
// vector beyond the wall surface only. One column, periodic in x and z
// (8 mm): wall spheres (d = 2 mm) at y = 0 and 10 mm (surfaces 1 and
// 9 mm), grain A at y = 1.9 mm (0.1 mm into the bottom sphere), grain B at
// 3.8 mm (0.1 mm into A), frictionless and at rest: each contact carries
// k_n delta = 10 N along y. Both contact points lie in bin 0 (1-3 mm). The
// wall contact's branch runs from y = 0 to 1.9 mm, of which 0.9 mm lies
// beyond the surface: 10 N * 0.9 mm = 0.009 N m; the grain contact counts
// whole, 10 N * 1.9 mm = 0.019 N m; together 0.028 N m (0.038 counted
// whole). Bin 1 holds no contact.
TEST(dem_wall_bins, WallContactCountsItsBranchBeyondTheWallSurface)
{
  Scene        s   = two_wall_box(0);
  const double d   = 0.002;
  auto        &sim = s.sim;
  sim.particles.add({0.001, 0, 0.001}, d, 2500, 2, 0);
  sim.particles.add({0.001, 0.010, 0.001}, d, 2500, 2, 1);
  sim.particles.add({0.001, 0.0019, 0.001}, d, 2500, 1, free_particle);
  sim.particles.add({0.001, 0.0038, 0.001}, d, 2500, 1, free_particle);
  sim.initialize(0.1 * d);
  const auto [lo, hi] = profile_bounds(s);
  ASSERT_NEAR(lo, 0.001, 1e-15);
  ASSERT_NEAR(hi, 0.009, 1e-15);
  const auto bins = sample_bins(s, 4, lo, hi);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_NEAR(std::abs(bins[0].contact[1][1]), 0.028, 1e-12);
  EXPECT_NEAR(bins[0].contact[0][0], 0, 1e-15);
  EXPECT_NEAR(bins[1].contact[1][1], 0, 1e-15);
}

// The same along z for the plates of the bottom-driven annulus, on a
// (r, z) grid of 4 x 4 bins: cylinder spheres (d = 2 mm, one each) at
// r = 20 and 30 mm (surfaces 21 and 29 mm), a bottom-plate sphere at
// z = 0 and a top-plate sphere at z = 10 mm (surfaces 1 and 9 mm), both at
// r = 24.5 mm, and a frictionless grain at rest 0.1 mm into the bottom
// sphere (z = 1.9 mm): 10 N along z, the contact point in bin (k_z = 0,
// k_r = 1); of its branch (z = 0 .. 1.9 mm) 0.9 mm lies above the plate's
// surface: sigma_zz V = 10 N * 0.9 mm = 0.009 N m (0.019 counted whole).
TEST(dem_wall_bins, PlateContactCountsItsBranchAboveThePlateSurface)
{
  omp_set_num_threads(1);
  Scene s;
  s.type             = SceneType::annular_bottom;
  s.geometry         = {true, 1, 0, 0, 0, 0, 4};
  s.inner_wall       = 0;
  s.outer_wall       = 1;
  s.bottom_wall      = 2;
  s.top_wall         = 3;
  s.wall_normal_axis = {1, 1, 2, 2};
  auto &sim          = s.sim;
  sim.box.periodic   = {{false, false, false}};
  sim.box.lo         = {-0.04, -0.04, -0.005};
  sim.box.length     = {0.08, 0.08, 0.02};
  test::use_hand_made_contact_law(sim.contact, 0);
  sim.walls.resize(4);
  sim.walls[0].radius = 0.02;
  sim.walls[1].radius = 0.03;
  const double d = 0.002;
  sim.particles.add({0.02, 0, 0.005}, d, 2500, 2, 0);
  sim.particles.add({0.03, 0, 0.005}, d, 2500, 2, 1);
  sim.particles.add({0.0245, 0, 0}, d, 2500, 2, 2);
  sim.particles.add({0.0245, 0, 0.010}, d, 2500, 2, 3);
  sim.particles.add({0.0245, 0, 0.0019}, d, 2500, 1, free_particle);
  sim.initialize(0.1 * d);
  const auto [r_lo, r_hi] = profile_bounds(s);
  const auto [z_lo, z_hi] = profile_z_bounds(s);
  ASSERT_NEAR(r_lo, 0.021, 1e-15);
  ASSERT_NEAR(r_hi, 0.029, 1e-15);
  ASSERT_NEAR(z_lo, 0.001, 1e-15);
  ASSERT_NEAR(z_hi, 0.009, 1e-15);
  const auto bins = sample_bins(s, 4, r_lo, r_hi);
  ASSERT_EQ(bins.size(), 16u);
  EXPECT_NEAR(std::abs(bins[1].contact[2][2]), 0.009, 1e-12);
  for (std::size_t k = 0; k < bins.size(); ++k)
    {
      if (k != 1)
        {
          EXPECT_EQ(bins[k].contact[2][2], 0) << k;
        }
    }
}
