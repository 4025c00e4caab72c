// Lees–Edwards boundaries: momentum balance across the sheared images.

#include "helpers.h"

#include <gtest/gtest.h>

using namespace granulo::dem;

// Pair forces act equally and oppositely also between a sphere and the
// sheared image of another, so total momentum is conserved once the
// velocity jump of spheres crossing the boundary (-/+ shear velocity) is
// accounted for.
TEST(dem_lees_edwards, MomentumIsConservedAcrossShearedImages)
{
  Simulation s     = test::open_system(0.7, 0.5);
  s.box.periodic   = {{true, true, true}};
  s.box.lees_edwards = true;
  const double d = 0.002, L = 8 * d;
  s.box.length     = {L, L, L};
  s.box.shear_rate = 200;
  std::uint64_t seed = 99;
  auto rnd = [&]() { seed = seed * 6364136223846793005ull + 1442695040888963407ull; return (seed >> 11) * 0x1.0p-53 - 0.5; };
  for (int a = 0; a < 7; ++a)
    for (int b = 0; b < 7; ++b)
      for (int c = 0; c < 7; ++c)
        {
          const double y = (b + 0.5) * L / 7;
          s.particles.add({(a + 0.5) * L / 7, y, (c + 0.5) * L / 7}, d, 2500, 1, free_particle,
                          {200 * (y - 0.5 * L) + rnd(), rnd(), rnd()});
        }
  s.time_step = s.contact_time() / 30;
  s.initialize(0.1 * d);
  auto momentum = [&]() {
    Vec3 p;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      p += s.particles.mass[i] * s.particles.velocity[i];
    p.x += s.lees_edwards_momentum;
    return p;
  };
  const Vec3   p0    = momentum();
  const double scale = s.particles.size() * s.particles.mass[0] * 200 * L;
  std::uint64_t across = 0;
  for (int k = 0; k < 20000; ++k)
    {
      s.advance();
      for (std::uint32_t q = 0; q < s.neighbors.n_pairs(); ++q)
        if (s.neighbors.image[q] / 3 % 3 != 1 && s.in_contact(q))
          ++across; // a contact with an image above or below
    }
  const Vec3 p1 = momentum();
  EXPECT_GT(across, 100u);
  EXPECT_NE(s.lees_edwards_momentum, 0.0); // spheres did cross
  EXPECT_NEAR(p1.x, p0.x, 1e-12 * scale);
  EXPECT_NEAR(p1.y, p0.y, 1e-12 * scale);
  EXPECT_NEAR(p1.z, p0.z, 1e-12 * scale);
}

// The box servo dilates the height of a Lees–Edwards box and every
// position along y about the bottom of the box. The mean shear flow
// v_x = shear_rate (y - centre) must follow the positions, or a compacting
// packing keeps the flow of its old positions: a steeper profile than the
// images impose, which then relaxes only over (L_y/d)^2 I^2/mu strain
// units. Here spheres far apart (no contacts) move with the affine flow
// plus their own x fluctuation (none along y, so that no sphere changes
// its layer by itself), and the servo compacts the box at its bounded
// rate 3 1/s for 0.1 s (the measured stress is far below the target):
// L_y scales by exp(-0.3) = 0.741. Afterwards the x velocity of every
// sphere is still the flow at its new position plus its own fluctuation,
// to round-off (without the velocity dilation it is off by
// rate (1 - 0.741)(y - centre), up to 0.16 m/s here).
TEST(dem_lees_edwards, ServoDilationCarriesTheMeanShearFlow)
{
  Simulation s       = test::open_system(0.7, 0.5);
  s.box.periodic     = {{true, true, true}};
  s.box.lees_edwards = true;
  const double d = 0.002, L = 16 * d, rate = 50;
  s.box.lo           = {-0.1, 0.3, 0.05}; // the dilation is about lo.y, not 0
  s.box.length       = {L, L, L};
  s.box.shear_rate   = rate;
  s.servo.active     = true;
  s.servo.control.target_pressure = 1e4;
  s.servo.control.gain_rate       = 1;
  s.servo.control.max_rate        = 3; // 1/s
  std::vector<Vec3> fluctuation;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c)
        {
          const Vec3 x{s.box.lo.x + (a + 0.5) * L / 4, s.box.lo.y + (b + 0.5) * L / 4,
                       s.box.lo.z + (c + 0.5) * L / 4};
          const Vec3 u{1e-3 * (a + 2 * b + 3 * c - 6), 0, 0};
          fluctuation.push_back(u);
          s.particles.add(x, d, 2500, 1, free_particle,
                          {rate * (x.y - s.box.lo.y - 0.5 * L) + u.x, u.y, u.z});
        }
  s.time_step = 1e-5;
  s.initialize(0.1 * d);
  const double height0 = s.box.length.y;
  for (int k = 0; k < 10000; ++k)
    s.advance();
  ASSERT_NEAR(s.box.length.y / height0, std::exp(-0.3), 1e-4);
  const double centre = s.box.lo.y + 0.5 * s.box.length.y;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    {
      const Vec3 &x = s.particles.position[i], &v = s.particles.velocity[i];
      const Vec3 &u = fluctuation[static_cast<std::size_t>(s.particles.id[i] - 1)];
      EXPECT_NEAR(v.x, rate * (x.y - centre) + u.x, 1e-12) << "sphere " << s.particles.id[i];
      EXPECT_EQ(v.y, u.y);
      EXPECT_EQ(v.z, u.z);
    }
}
