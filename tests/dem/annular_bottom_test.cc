// The bottom-driven annular cell (Scene = annular-bottom, the thesis cell as
// the thesis drives it): its walls, their motions, the load on the top
// plate and the (r, z) bins.

#include <granulo/dem/profiles.h>
#include <granulo/dem/scene.h>

#include "run_helpers.h"

#include <granulo/core/input_error.h>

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

// A top plate of rings (Annular/Top plate rings = 3): the same spheres at
// the same places as the one-piece plate (same random draws), split by
// rows from the inside out into three wall groups of consecutive rows
// (groups 3, 4, 5, two rows each here), each ring's spheres inside the
// part of the annulus it presses on (radii midway between the rows where
// rings meet), those parts tiling the annulus between the cylinder
// surfaces, and each ring load-controlled on its own part.
TEST(dem_annular_bottom, TopPlateRingsSplitThePlate)
{
  auto prm = small_cell("bottom-rings");
  Scene one = build_scene(prm);
  prm.top_plate_rings = 3;
  Scene rings = build_scene(prm);
  const auto &p1 = one.sim.particles, &p3 = rings.sim.particles;
  ASSERT_EQ(p1.size(), p3.size());
  ASSERT_EQ(one.sim.walls.size(), 4u);
  ASSERT_EQ(rings.sim.walls.size(), 6u);
  EXPECT_EQ(rings.top_wall, 3);
  EXPECT_EQ(rings.n_top_rings, 3);
  const double dw = prm.small_diameter;
  const double a = prm.inner_radius + 0.5 * dw, b = prm.outer_radius - 0.5 * dw;
  const auto &edges = rings.top_ring_radii;
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_NEAR(edges.front(), a, 1e-15);
  EXPECT_NEAR(edges.back(), b, 1e-15);
  // rows from R_in + d_S = 12 mm to R_out - d_S = 23 mm: floor(11 / 2) = 5
  // gaps of 2.2 mm, 6 rows; rings of rows {0,1}, {2,3}, {4,5}, meeting at
  // 1.5 and 3.5 spacings: 15.3 and 19.7 mm
  EXPECT_NEAR(edges[1], 0.0153, 1e-15);
  EXPECT_NEAR(edges[2], 0.0197, 1e-15);
  std::vector<Vec3> by_id(p1.size());
  std::vector<int>  group_by_id(p1.size());
  for (std::size_t i = 0; i < p1.size(); ++i)
    {
      by_id[static_cast<std::size_t>(p1.id[i] - 1)]       = p1.position[i];
      group_by_id[static_cast<std::size_t>(p1.id[i] - 1)] = p1.wall_group[i];
    }
  std::size_t n_ring[3] = {0, 0, 0};
  double      mass[3]   = {0, 0, 0};
  for (std::size_t i = 0; i < p3.size(); ++i)
    {
      const auto k = static_cast<std::size_t>(p3.id[i] - 1);
      EXPECT_EQ(norm_square(p3.position[i] - by_id[k]), 0);
      const int g = p3.wall_group[i];
      if (group_by_id[k] != 3)
        {
          EXPECT_EQ(g, group_by_id[k]);
          continue;
        }
      ASSERT_GE(g, 3);
      ASSERT_LE(g, 5);
      EXPECT_TRUE(is_top_wall(rings, g));
      const double r = std::hypot(p3.position[i].x, p3.position[i].y);
      EXPECT_GT(r, edges[static_cast<std::size_t>(g - 3)]);
      EXPECT_LT(r, edges[static_cast<std::size_t>(g - 2)]);
      ++n_ring[g - 3];
      mass[g - 3] += p3.mass[i];
    }
  EXPECT_FALSE(is_top_wall(rings, 2));
  EXPECT_FALSE(is_top_wall(rings, 6));
  double area = 0;
  for (int k = 0; k < 3; ++k)
    {
      const WallGroup &w = rings.sim.walls[3 + static_cast<std::size_t>(k)];
      EXPECT_GT(n_ring[k], 0u);
      EXPECT_TRUE(w.load_controlled);
      EXPECT_EQ(w.load_axis, 2);
      EXPECT_EQ(w.target_pressure, prm.pressure);
      EXPECT_NEAR(w.total_mass, mass[k], 1e-12 * mass[k]);
      EXPECT_NEAR(w.load_area, M_PI * (edges[k + 1] * edges[k + 1] - edges[k] * edges[k]), 1e-18);
      const auto [lo, hi] = plate_span(rings, 3 + k);
      EXPECT_EQ(lo, edges[k]);
      EXPECT_EQ(hi, edges[k + 1]);
      area += w.load_area;
    }
  EXPECT_NEAR(area, M_PI * (b * b - a * a), 1e-12 * area);
  EXPECT_NEAR(one.sim.walls[3].load_area, M_PI * (b * b - a * a), 1e-15);
  // the bottom plate presses on the whole annulus
  const auto [lo, hi] = plate_span(rings, 2);
  EXPECT_NEAR(lo, a, 1e-12);
  EXPECT_NEAR(hi, b, 1e-12);
  // more rings than rows: refused
  prm.top_plate_rings = 8;
  EXPECT_THROW(build_scene(prm), granulo::core::InputError);
}

// The rings move on their own: a grain pressed up into one sphere of the
// inner ring by an overlap delta (at rest, so the contact force is
// k_n delta along the line of centres) pushes that ring only. After the
// force pass the ring feels k_n delta along z (times the cosine of the
// line of centres, here vertical) and accelerates at
// (k_n delta - P A_0) / M_0 - g, the two other rings in free fall at
// -P A_k / M_k - g, and the wall sample gives each ring its own area.
TEST(dem_annular_bottom, TopPlateRingsMoveOnTheirOwn)
{
  auto prm            = small_cell("bottom-rings-move");
  prm.gravity         = {0, 0, -9.81};
  prm.top_plate_rings = 3;
  Scene s             = build_scene(prm);
  auto &sim = s.sim;
  auto &p   = sim.particles;
  // the inner ring's sphere and the free grain nearest to it in the plane
  std::size_t wall = p.size(), grain = p.size();
  for (std::size_t i = 0; i < p.size() && wall == p.size(); ++i)
    if (p.wall_group[i] == 3)
      wall = i;
  ASSERT_LT(wall, p.size());
  for (std::size_t i = 0; i < p.size() && grain == p.size(); ++i)
    if (p.is_free(i))
      grain = i;
  const double delta = 1e-5;
  const Vec3   xw    = p.position[wall];
  p.position[grain]  = {xw.x, xw.y, xw.z - (p.radius[wall] + p.radius[grain] - delta)};
  p.velocity[grain]  = Vec3();
  p.omega[grain]     = Vec3();
  // (no other grain touches the top plate: the loose packing lies below it)
  sim.initialize(prm.skin * prm.large_diameter);
  const double g = 9.81;
  for (int k = 0; k < 3; ++k)
    {
      const WallGroup &w = sim.walls[3 + static_cast<std::size_t>(k)];
      const double     f = k == 0 ? prm.contact.normal_stiffness * delta : 0.0;
      EXPECT_NEAR(w.total_force.z, f, 1e-9 * prm.contact.normal_stiffness * delta) << "ring " << k;
      EXPECT_NEAR(w.load_acceleration, (f - prm.pressure * w.load_area) / w.total_mass - g,
                  1e-9 * prm.pressure * w.load_area / w.total_mass)
        << "ring " << k;
    }
  const auto sample = sample_walls(s);
  ASSERT_EQ(sample.size(), 6u);
  for (int k = 0; k < 3; ++k)
    {
      const auto [lo, hi] = plate_span(s, 3 + k);
      EXPECT_NEAR(sample[3 + static_cast<std::size_t>(k)].area, M_PI * (hi * hi - lo * lo), 1e-18);
    }
  EXPECT_NEAR(sample[3].normal_force, prm.contact.normal_stiffness * delta, 1e-6);
  EXPECT_EQ(sample[4].normal_force, 0);
}

// Neighbouring rings move apart along z by at most Top ring play small
// diameters. Three rings, no load, no gravity, no grain touching them (the
// loose packing lies below), started upward at 5, 2 and 0 m/s: free, the
// inner pair would part by 3 m/s x 1 ms = 3 mm; with a play of 0.5 d_S =
// 1 mm each pair moves together once it reaches its play, so that after
// 1 ms every pair is within its play (to one step's relative travel), all
// three move at the common velocity total momentum / total mass (the
// merges are perfectly inelastic, momentum kept to rounding), and the
// inner pair sits 1 mm apart, the outer pair in between. The same start
// with a play of 100 d_S moves freely: 3 mm and 2 mm apart.
TEST(dem_annular_bottom, TopRingsMoveApartOnlyByTheirPlay)
{
  for (const double play : {0.5, 100.0})
    {
      auto prm            = small_cell(play < 1 ? "bottom-ring-play" : "bottom-ring-free");
      prm.top_plate_rings = 3;
      prm.top_ring_play   = play;
      Scene s             = build_scene(prm);
      auto &sim           = s.sim;
      ASSERT_EQ(sim.load_links.size(), 2u);
      EXPECT_EQ(sim.load_links[0], std::make_pair(3, 4));
      EXPECT_EQ(sim.load_links[1], std::make_pair(4, 5));
      EXPECT_EQ(sim.load_link_play, play * prm.small_diameter);
      const double v0[3] = {5, 2, 0};
      for (int k = 0; k < 3; ++k)
        {
          WallGroup &w      = sim.walls[3 + static_cast<std::size_t>(k)];
          w.target_pressure = 0;
          w.max_speed       = 0;
          w.velocity        = {0, 0, v0[k]};
        }
      sim.initialize(prm.skin * prm.large_diameter);
      double momentum = 0, mass = 0;
      for (int k = 0; k < 3; ++k)
        {
          const WallGroup &w = sim.walls[3 + static_cast<std::size_t>(k)];
          EXPECT_EQ(w.total_force.z, 0) << "ring " << k << " touches a grain";
          momentum += w.total_mass * v0[k];
          mass += w.total_mass;
        }
      const auto start = sim.load_link_offsets();
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(start[3 + static_cast<std::size_t>(k)], 0, 1e-15);
      const int steps = static_cast<int>(std::lround(1e-3 / sim.time_step));
      for (int n = 0; n < steps; ++n)
        sim.advance();
      const auto   z  = sim.load_link_offsets();
      const double s0 = z[3] - z[4], s1 = z[4] - z[5];
      double       p  = 0;
      for (int k = 0; k < 3; ++k)
        p += sim.walls[3 + static_cast<std::size_t>(k)].total_mass *
             sim.walls[3 + static_cast<std::size_t>(k)].velocity.z;
      EXPECT_NEAR(p, momentum, 1e-12 * momentum);
      if (play < 1)
        {
          const double limit = play * prm.small_diameter, step = 5 * sim.time_step;
          EXPECT_LE(s0, limit + 1e-15);
          EXPECT_GT(s0, limit - step);
          EXPECT_LE(s1, limit + 1e-15);
          EXPECT_GT(s1, 0);
          for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(sim.walls[3 + static_cast<std::size_t>(k)].velocity.z, momentum / mass,
                        1e-12 * momentum / mass)
              << "ring " << k;
        }
      else
        {
          EXPECT_NEAR(s0, 3e-3, 1e-12);
          EXPECT_NEAR(s1, 2e-3, 1e-12);
          for (int k = 0; k < 3; ++k)
            EXPECT_EQ(sim.walls[3 + static_cast<std::size_t>(k)].velocity.z, v0[k]);
        }
    }
}
