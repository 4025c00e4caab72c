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
