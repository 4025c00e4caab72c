// Contact law against analytic values: binary collision (restitution and
// duration of the linear spring-dashpot) and the Coulomb threshold.

#include <granulo/dem/contact_law.h>

#include "helpers.h"

#include <gtest/gtest.h>

using namespace granulo::dem;

namespace
{
  struct CollisionResult
  {
    double restitution, duration;
  };

  /// Head-on collision of two equal spheres approaching at relative speed v0.
  CollisionResult collide(Simulation s, double v0, double dt)
  {
    const double d = 0.002, gap = 1e-8;
    s.particles.add({-0.5 * (d + gap), 0, 0}, d, 2500, 1, free_particle, {0.5 * v0, 0, 0});
    s.particles.add({0.5 * (d + gap), 0, 0}, d, 2500, 1, free_particle, {-0.5 * v0, 0, 0});
    s.time_step = dt;
    s.initialize(0.1 * d);
    int    touching = 0;
    bool   started = false, ended = false;
    for (int k = 0; k < 200000 && !ended; ++k)
      {
        s.advance();
        const bool force = norm_square(s.particles.force[0]) > 0;
        started |= force;
        if (force)
          ++touching;
        ended = started && !force;
      }
    EXPECT_TRUE(ended);
    // Velocities are in the particle order after sorting: use the sign.
    const double v_rel = std::abs(s.particles.velocity[0].x - s.particles.velocity[1].x);
    return {v_rel / v0, touching * dt};
  }
} // namespace

// Thesis law (no tension): the spheres part when k_n delta + gamma_n
// d(delta)/dt = 0, before the overlap vanishes. The analytic solution
// delta = v0/w exp(-beta t) sin(w t) gives that instant t* and the outgoing
// speed (Schwager & Poeschel 2007).
TEST(dem_contact, ThesisCollisionMatchesAnalyticSpringDashpot)
{
  for (double e : {0.3, 0.7, 0.95})
    {
      Simulation   s     = test::open_system(e, 0.5);
      const double m     = 2500 * M_PI / 6 * std::pow(0.002, 3);
      const double m_eff = 0.5 * m;
      const double k     = 1e5;
      const double gamma = damping_for_restitution(e, k, m_eff);
      const double beta  = gamma / (2 * m_eff);
      const double w     = std::sqrt(k / m_eff - beta * beta);
      const double v0    = 0.1;
      auto rate  = [&](double t) { return v0 * std::exp(-beta * t) * (std::cos(w * t) - beta / w * std::sin(w * t)); };
      auto force = [&](double t) { return k * v0 / w * std::exp(-beta * t) * std::sin(w * t) + gamma * rate(t); };
      double a = 0.5 * M_PI / w, b = M_PI / w;
      for (int it = 0; it < 200; ++it)
        (force(0.5 * (a + b)) > 0 ? a : b) = 0.5 * (a + b);
      const double t_star = 0.5 * (a + b);
      const double e_star = -rate(t_star) / v0;

      const double dt = (M_PI / w) / 1000;
      const auto   r  = collide(s, v0, dt);
      EXPECT_NEAR(r.restitution, e_star, 2e-3 * e_star) << "e = " << e;
      EXPECT_NEAR(r.duration, t_star, 2 * dt) << "e = " << e;
      // The restitution parameter is that of the unclamped oscillator: the
      // clamped law gives a slightly larger value.
      EXPECT_GE(r.restitution, e - 1e-3);
    }
}

// LAMMPS gran/hooke/history (tension allowed): e = exp(-beta pi / w) and
// duration pi / w with beta = gamma_n / 2.
TEST(dem_contact, LammpsHookeCollisionMatchesAnalyticOscillator)
{
  Simulation s              = test::open_system();
  s.contact.model           = ContactModel::lammps_hooke_history;
  s.contact.normal_damping_rate = 5000;
  const double m_eff        = 0.5 * 2500 * M_PI / 6 * std::pow(0.002, 3);
  const double beta         = 0.5 * 5000;
  const double w            = std::sqrt(1e5 / m_eff - beta * beta);
  const double dt           = (M_PI / w) / 1000;
  const auto   r            = collide(s, 0.1, dt);
  EXPECT_NEAR(r.restitution, std::exp(-beta * M_PI / w), 2e-3);
  EXPECT_NEAR(r.duration, M_PI / w, 2 * dt);
}

// Fixed overlap, steady tangential sliding of the contact points: the
// tangential force is k_t xi while below mu_p |F_n| and stays at mu_p |F_n|
// after, with the spring shortened to mu_p |F_n| / k_t.
TEST(dem_contact, TangentialForceSticksThenSlipsAtCoulombThreshold)
{
  ContactParameters p;
  p.normal_stiffness         = 1e5;
  p.tangential_stiffness     = 2.0 / 7.0 * 1e5;
  p.friction                 = 0.5;
  p.restitution              = 0.5;
  p.tangential_damping_ratio = 0.0;
  const ThesisSpringDashpot law(p);
  const double r = 0.001, overlap = 1e-5, vt = 0.1, dt = 1e-7;
  const Vec3   d{2 * r - overlap, 0, 0};
  const double fn = p.normal_stiffness * overlap;
  Vec3         shear;
  bool         slipped = false;
  for (int k = 1; k <= 4000; ++k)
    {
      Vec3 f, tor;
      contact_force(law, d, norm_square(d), r, r, {0, vt, 0}, {}, {}, 1e-5, dt, shear, f, tor);
      EXPECT_NEAR(f.x, fn, 1e-9 * fn);
      const double stick = p.tangential_stiffness * vt * dt * k;
      const double expected = std::min(stick, p.friction * fn);
      EXPECT_NEAR(-f.y, expected, 1e-9 * fn) << "step " << k;
      slipped |= stick > p.friction * fn;
    }
  EXPECT_TRUE(slipped);
  EXPECT_NEAR(norm(shear), p.friction * fn / p.tangential_stiffness, 1e-12);

  // With tangential damping the capped total (spring plus dashpot) is
  // still mu_p |F_n|.
  p.tangential_damping_ratio = 1.0;
  const ThesisSpringDashpot damped(p);
  shear = Vec3();
  Vec3 f, tor;
  for (int k = 0; k < 4000; ++k)
    contact_force(damped, d, norm_square(d), r, r, {0, vt, 0}, {}, {}, 1e-5, dt, shear, f, tor);
  EXPECT_NEAR(std::hypot(f.y, f.z), p.friction * fn, 1e-9 * fn);
}
