#ifndef GRANULO_TESTS_DEM_HELPERS_H
#define GRANULO_TESTS_DEM_HELPERS_H

#include <granulo/dem/simulation.h>

#include <cmath>
#include <omp.h>

namespace granulo::dem::test
{
  /// An open box holding nothing yet, with the thesis contact law.
  inline Simulation open_system(double restitution = 0.7, double friction = 0.5)
  {
    // A few spheres: more threads only add barrier waits (results do not
    // depend on the thread count, tested in reliability_test.cc).
    omp_set_num_threads(1);
    Simulation s;
    s.box.periodic          = {{false, false, false}};
    s.box.length            = {1, 1, 1};
    s.contact.model         = ContactModel::thesis;
    s.contact.normal_stiffness     = 1e5;
    s.contact.tangential_stiffness = 2.0 / 7.0 * 1e5;
    s.contact.restitution   = restitution;
    s.contact.friction      = friction;
    return s;
  }

  /// Elastic energy of the normal springs of all contacts.
  inline double spring_energy(const Simulation &s)
  {
    const auto   img = s.images();
    const auto  &nl  = s.neighbors;
    double       e   = 0;
    for (std::uint32_t i = 0; i + 1 < nl.first.size(); ++i)
      for (std::uint32_t q = nl.first[i]; q < nl.first[i + 1]; ++q)
        {
          const double ov = s.particles.radius[i] + s.particles.radius[nl.partner[q]] -
                            norm(pair_separation(s.particles, nl, img, i, q));
          if (ov > 0)
            e += 0.5 * s.contact.normal_stiffness * ov * ov;
        }
    return e;
  }

  inline double kinetic_energy(const Simulation &s)
  {
    double e = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (s.particles.is_free(i))
        e += 0.5 * s.particles.mass[i] * norm_square(s.particles.velocity[i]) +
             0.5 / s.particles.inv_inertia[i] * norm_square(s.particles.omega[i]);
    return e;
  }
} // namespace granulo::dem::test

#endif
