// Motion of single spheres and of a gas against analytic mechanics.

#include "helpers.h"

#include <gtest/gtest.h>

using namespace granulo::dem;

namespace
{
  struct Fit
  {
    double slope_v, slope_w;
  };

  /// A sphere (d = 2 mm) resting on a frozen sphere of radius 100 m (a flat
  /// wall over the few millimetres travelled), gravity tilted by theta.
  /// Returns the least-squares accelerations of v_x and omega_z over the
  /// second half of the run.
  Fit incline(double theta, double friction)
  {
    Simulation   s = test::open_system(0.5, friction);
    const double d = 0.002, R = 100.0, g = 9.81;
    const double m       = 2500 * M_PI / 6 * d * d * d;
    const double overlap = m * g * std::cos(theta) / s.contact.normal_stiffness;
    s.particles.add({0, -R, 0}, 2 * R, 2500, 2, 0);
    s.particles.add({0, 0.5 * d - overlap, 0}, d, 2500, 1);
    s.walls.resize(1);
    s.gravity   = {g * std::sin(theta), -g * std::cos(theta), 0};
    s.time_step = 2e-6;
    s.initialize(0.1 * d);
    const int           n = 40000;
    std::vector<double> t, v, w;
    for (int k = 0; k < n; ++k)
      {
        s.advance();
        if (k >= n / 2)
          for (std::size_t i = 0; i < 2; ++i)
            if (s.particles.is_free(i))
              {
                t.push_back(s.time);
                v.push_back(s.particles.velocity[i].x);
                w.push_back(s.particles.omega[i].z);
              }
      }
    auto slope = [&](const std::vector<double> &y) {
      double mt = 0, my = 0;
      for (std::size_t k = 0; k < t.size(); ++k)
        {
          mt += t[k];
          my += y[k];
        }
      mt /= t.size();
      my /= t.size();
      double a = 0, b = 0;
      for (std::size_t k = 0; k < t.size(); ++k)
        {
          a += (t[k] - mt) * (y[k] - my);
          b += (t[k] - mt) * (t[k] - mt);
        }
      return a / b;
    };
    return {slope(v), slope(w)};
  }
} // namespace

// Rolling without slip (tan theta < 7/2 mu_p): a = 5/7 g sin theta and
// omega = -v / r.
TEST(dem_motion, SphereRollsDownInclineWithFiveSeventhsOfGravity)
{
  const double theta = 20 * M_PI / 180, g = 9.81, r = 0.001;
  const Fit    f     = incline(theta, 0.5);
  const double a     = 5.0 / 7.0 * g * std::sin(theta);
  EXPECT_NEAR(f.slope_v, a, 0.01 * a);
  EXPECT_NEAR(f.slope_w, -a / r, 0.01 * a / r);
}

// Sliding (tan theta > 7/2 mu_p): a = g (sin theta - mu_p cos theta), and
// friction spins the sphere up at 5 mu_p g cos theta / (2 r).
TEST(dem_motion, SphereSlidesDownInclineAgainstCoulombFriction)
{
  const double theta = 30 * M_PI / 180, g = 9.81, r = 0.001, mu = 0.1;
  const Fit    f     = incline(theta, mu);
  const double a     = g * (std::sin(theta) - mu * std::cos(theta));
  const double alpha = 5 * mu * g * std::cos(theta) / (2 * r);
  EXPECT_NEAR(f.slope_v, a, 0.01 * a);
  EXPECT_NEAR(f.slope_w, -alpha, 0.01 * alpha);
}

// Without damping and friction the contacts are conservative: velocity
// Verlet keeps kinetic plus spring energy of a dense gas within 1e-3 over
// many collisions (its error is bounded, O(dt^2)).
TEST(dem_motion, EnergyIsConservedWithoutDamping)
{
  Simulation s = test::open_system(1.0, 0.0);
  s.box.periodic = {{true, true, true}};
  const double d = 0.002, L = 8 * d;
  s.box.length   = {L, L, L};
  // Simple cubic lattice at solid fraction 0.29, random velocities.
  std::uint64_t seed = 12345;
  auto rnd = [&]() { seed = seed * 6364136223846793005ull + 1442695040888963407ull; return (seed >> 11) * 0x1.0p-53 - 0.5; };
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      for (int c = 0; c < 6; ++c)
        s.particles.add({(a + 0.5) * L / 6, (b + 0.5) * L / 6, (c + 0.5) * L / 6}, d, 2500, 1,
                        free_particle, {rnd(), rnd(), rnd()});
  s.time_step = s.contact_time() / 50;
  s.initialize(0.1 * d);
  const double e0 = test::kinetic_energy(s) + test::spring_energy(s);
  double       worst = 0;
  std::uint64_t contacts = 0;
  for (int k = 0; k < 20000; ++k)
    {
      s.advance();
      if (k % 50 == 0)
        {
          const double e = test::kinetic_energy(s) + test::spring_energy(s);
          worst          = std::max(worst, std::abs(e - e0) / e0);
          for (std::size_t q = 0; q < s.neighbors.n_pairs(); ++q)
            contacts += s.in_contact(q);
        }
    }
  EXPECT_GT(contacts, 300u); // it is a gas of colliding spheres
  EXPECT_LT(worst, 1e-3);
}
