// The bottom-driven annular cell (Scene = annular-bottom, the thesis cell as
// the thesis drives it): its walls, their motions, the load on the top
// plate and the (r, z) bins.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granulo::dem;

namespace
{
  RunParameters small_cell(const std::string &name)
  {
    auto prm                    = test::small_simple_shear(name);
    prm.scene                   = SceneType::annular_bottom;
    prm.sizes                   = SizeDistribution::bidisperse;
    prm.n_particles             = 1000;
    prm.inner_radius            = 0.01;
    prm.outer_radius            = 0.025;
    prm.bottom_angular_velocity = 3;
    prm.pressure                = 1e4;
    prm.n_bins                  = 4;
    prm.n_z_bins                = 3;
    return prm;
  }
} // namespace

// Geometry and boundary conditions as built: four wall groups (inner and
// outer cylinder with sphere centres at Inner and Outer radius, bottom and
// top plates of d_S spheres between them), every grain between the cylinder
// surfaces and between the plate surfaces, the bins spanning the grains
// (r from R_in + d_S/2 to R_out - d_S/2, z from the bottom surface to the
// top surface), the top plate carrying Confining pressure over the annulus
// between the cylinder surfaces, and the walls' motions: after 50 steps the
// bottom plate's spheres move with Omega x r (rigid rotation about the
// axis, at unchanged radius and height), the cylinders have not moved, and
// the top plate, not yet touching the loose grains, has accelerated down
// by (P A / M - g_z) per unit time.
TEST(dem_annular_bottom, WallsAndLoadAsBuilt)
{
  auto prm    = small_cell("bottom-built");
  prm.gravity = {0, 0, -9.81};
  Scene s     = build_scene(prm);
  auto &sim   = s.sim;
  const auto &p = sim.particles;
  ASSERT_EQ(sim.walls.size(), 4u);
  const double dw = prm.small_diameter, rw = 0.5 * dw;
  const double a = prm.inner_radius + rw, b = prm.outer_radius - rw;
  const auto [r_lo, r_hi] = profile_bounds(s);
  const auto [z_lo, z_hi] = profile_z_bounds(s);
  EXPECT_NEAR(r_lo, a, 1e-12);
  EXPECT_NEAR(r_hi, b, 1e-12);
  EXPECT_GT(z_hi - z_lo, 2 * prm.large_diameter);
  std::size_t n_free = 0, n_group[4] = {0, 0, 0, 0};
  std::vector<Vec3> start(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    {
      const Vec3  &x = p.position[i];
      const double r = std::hypot(x.x, x.y);
      start[static_cast<std::size_t>(p.id[i] - 1)] = x;
      if (p.is_free(i))
        {
          ++n_free;
          EXPECT_GE(r - p.radius[i], a - 1e-12);
          EXPECT_LE(r + p.radius[i], b + 1e-12);
          EXPECT_GE(x.z - p.radius[i], z_lo - 1e-12);
          EXPECT_LE(x.z + p.radius[i], z_hi + 1e-12);
          continue;
        }
      const int g = p.wall_group[i];
      ASSERT_GE(g, 0);
      ASSERT_LT(g, 4);
      ++n_group[g];
      EXPECT_NEAR(2 * p.radius[i], dw, 1e-15);
      if (g == 0)
        {
          EXPECT_NEAR(r, prm.inner_radius, 1e-12);
        }
      if (g == 1)
        {
          EXPECT_NEAR(r, prm.outer_radius, 1e-12);
        }
      if (g >= 2)
        {
          // Plates: between the cylinders, not overlapping them.
          EXPECT_GE(r, prm.inner_radius + dw - 1e-12);
          EXPECT_LE(r, prm.outer_radius - dw + 1e-12);
        }
    }
  EXPECT_EQ(n_free, prm.n_particles);
  for (int g = 0; g < 4; ++g)
    EXPECT_GT(n_group[g], 0u) << "group " << g;
  EXPECT_EQ(sim.walls[2].motion, WallGroup::Motion::rotating);
  EXPECT_EQ(sim.walls[2].angular_velocity, 3);
  const WallGroup &top = sim.walls[3];
  EXPECT_TRUE(top.load_controlled);
  EXPECT_EQ(top.load_axis, 2);
  EXPECT_NEAR(top.load_area, M_PI * (b * b - a * a), 1e-15);
  EXPECT_EQ(top.target_pressure, 1e4);

  const int steps = 50;
  for (int k = 0; k < steps; ++k)
    sim.advance();
  const double t = steps * sim.time_step;
  for (std::size_t i = 0; i < p.size(); ++i)
    {
      const int g = p.wall_group[i];
      if (g < 0)
        continue;
      const Vec3 &x0 = start[static_cast<std::size_t>(p.id[i] - 1)], &x = p.position[i];
      const Vec3 &v  = p.velocity[i];
      if (g == 2)
        {
          EXPECT_NEAR(v.x, -3 * x.y, 1e-12);
          EXPECT_NEAR(v.y, 3 * x.x, 1e-12);
          EXPECT_EQ(v.z, 0);
          EXPECT_NEAR(std::hypot(x.x, x.y), std::hypot(x0.x, x0.y), 1e-12);
          EXPECT_NEAR(std::remainder(std::atan2(x.y, x.x) - std::atan2(x0.y, x0.x) - 3 * t, 2 * M_PI),
                      0, 1e-9);
          EXPECT_EQ(x.z, x0.z);
        }
      else if (g <= 1)
        {
          EXPECT_EQ(norm_square(v), 0);
          EXPECT_EQ(norm_square(x - x0), 0);
        }
    }
  // The top plate: free fall under load and gravity (no grain touches it
  // yet: the loose packing lies below it).
  const double accel = -top.target_pressure * top.load_area / top.total_mass - 9.81;
  EXPECT_NEAR(top.velocity.z, accel * t, 1e-9 * std::abs(accel * t));
  EXPECT_EQ(top.velocity.x, 0);
  EXPECT_EQ(top.velocity.y, 0);
}

// The (r, z) grid: n_bins x n_z_bins bins, ordered by layer then radius,
// whose volumes (wall spheres' volume off, none inside the surfaces) add
// up to the annulus between the surfaces, pi (b^2 - a^2)(z_hi - z_lo), and
// whose solid volumes add up to the grains' volume (every grain lies inside).
TEST(dem_annular_bottom, GridBinsTileTheCell)
{
  auto  prm = small_cell("bottom-grid");
  Scene s   = build_scene(prm);
  const auto [r_lo, r_hi] = profile_bounds(s);
  const auto [z_lo, z_hi] = profile_z_bounds(s);
  const auto bins = sample_bins(s, prm.n_bins, r_lo, r_hi);
  ASSERT_EQ(bins.size(), 12u);
  double volume = 0, solid = 0, grains = 0;
  for (const auto &b : bins)
    {
      volume += b.bin_volume;
      solid += b.solid_volume;
    }
  for (std::size_t i = 0; i < s.sim.particles.size(); ++i)
    if (s.sim.particles.is_free(i))
      grains += 4.0 / 3.0 * M_PI * std::pow(s.sim.particles.radius[i], 3);
  // The plates' jittered spheres poke above the mean surface a little.
  EXPECT_NEAR(volume, M_PI * (r_hi * r_hi - r_lo * r_lo) * (z_hi - z_lo), 0.02 * volume);
  EXPECT_LT(volume, M_PI * (r_hi * r_hi - r_lo * r_lo) * (z_hi - z_lo));
  EXPECT_NEAR(solid, grains, 1e-9 * grains);
  const auto v = evaluate_bins(bins, s.geometry, s.mean_diameter, s.density);
  for (unsigned int kz = 0; kz < 3; ++kz)
    for (unsigned int kr = 0; kr < 4; ++kr)
      {
        const auto &o = v[kz * 4 + kr];
        EXPECT_NEAR(o.coordinate, r_lo + (kr + 0.5) * (r_hi - r_lo) / 4, 1e-12);
        EXPECT_NEAR(o.z, z_lo + (kz + 0.5) * (z_hi - z_lo) / 3, 1e-12);
      }
}
