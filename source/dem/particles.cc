#include <granulo/dem/particles.h>

#include <cmath>

namespace granulo::dem
{
  void Particles::add(const Vec3 &x, double diameter, double density,
                      int type_, int wall_group_, const Vec3 &v)
  {
    const double r = 0.5 * diameter;
    const double m = density * 4.0 / 3.0 * M_PI * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    omega.push_back({});
    force.push_back({});
    torque.push_back({});
    radius.push_back(r);
    mass.push_back(m);
    const bool frozen = wall_group_ != free_particle;
    inv_mass.push_back(frozen ? 0.0 : 1.0 / m);
    inv_inertia.push_back(frozen ? 0.0 : 1.0 / (0.4 * m * r * r));
    id.push_back(static_cast<std::int64_t>(id.size()) + 1);
    type.push_back(type_);
    wall_group.push_back(wall_group_);
  }

  namespace
  {
    template <class T>
    void apply(std::vector<T> &v, const std::vector<std::uint32_t> &order)
    {
      std::vector<T> sorted(v.size());
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < order.size(); ++k)
        sorted[k] = v[order[k]];
      v.swap(sorted);
    }
  } // namespace

  void Particles::permute(const std::vector<std::uint32_t> &order)
  {
    apply(position, order);
    apply(velocity, order);
    apply(omega, order);
    apply(force, order);
    apply(torque, order);
    apply(radius, order);
    apply(mass, order);
    apply(inv_mass, order);
    apply(inv_inertia, order);
    apply(id, order);
    apply(type, order);
    apply(wall_group, order);
  }
} // namespace granulo::dem
