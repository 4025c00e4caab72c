// Time integration, wall motion and the box servo.

#include <granulo/dem/simulation.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace granulo::dem
{
  double deterministic_sum(std::size_t n, const double *values)
  {
    constexpr std::size_t block    = 2048;
    const std::size_t     n_blocks = (n + block - 1) / block;
    std::vector<double>   partial(n_blocks, 0.0);
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < n_blocks; ++b)
      {
        double s = 0;
        for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i)
          s += values[i];
        partial[b] = s;
      }
    double s = 0;
    for (double v : partial)
      s += v;
    return s;
  }

  double Simulation::contact_time() const
  {
    double m_small = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.is_free(i) && (m_small == 0 || particles.mass[i] < m_small))
        m_small = particles.mass[i];
    if (m_small == 0)
      return 0;
    const double m_eff = 0.5 * m_small;
    const double k     = contact.normal_stiffness;
    const double gamma = contact.model == ContactModel::thesis ?
                           damping_for_restitution(contact.restitution, k, m_eff) :
                           m_eff * contact.normal_damping_rate;
    const double w2 = k / m_eff - std::pow(gamma / (2 * m_eff), 2);
    return w2 > 0 ? M_PI / std::sqrt(w2) : 0;
  }

  void Simulation::initialize(double skin)
  {
    neighbors.skin = skin;
    for (auto &w : walls)
      w.total_mass = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.wall_group[i] >= 0)
        walls[particles.wall_group[i]].total_mass += particles.mass[i];
    rebuild_neighbor_list(particles, box, neighbors, time, &lees_edwards_momentum);
    pack_all();
    compute_forces();
    finish_step_forces_only = true;
    finish_step();
    finish_step_forces_only = false;
  }

  void Simulation::pack_all()
  {
    const std::size_t n = particles.size();
    packed.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      packed[i] = {particles.position[i].x, particles.position[i].y,
                   particles.position[i].z, particles.radius[i]};
  }

  void Simulation::move_walls_and_box()
  {
    const double dt = time_step;

    // Height servo: affine dilation of the box and of all positions.
    if (servo.active)
      {
        const double scale =
          1.0 + servo.control.strain_rate(servo.measured_syy) * dt;
        box.length.y *= scale;
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < particles.size(); ++i)
          particles.position[i].y =
            box.lo.y + (particles.position[i].y - box.lo.y) * scale;
      }
    if (box.lees_edwards)
      {
        box.shear_offset += box.shear_velocity() * dt;
        strain += box.shear_rate * dt;
      }

    for (std::size_t g = 0; g < walls.size(); ++g)
      {
      WallGroup &w = walls[g];
      switch (w.motion)
        {
          case WallGroup::Motion::translating:
            if (w.load_controlled)
              {
                w.velocity.y += 0.5 * dt * w.load_acceleration;
                if (w.max_speed > 0)
                  w.velocity.y = std::clamp(w.velocity.y, -w.max_speed, w.max_speed);
              }
            break;
          case WallGroup::Motion::radial_servo:
            {
              // Outward force of the grains on the cylinder over its area.
              const double area = 2 * M_PI * w.radius * w.height;
              double       f_r  = 0;
              for (std::size_t i = 0; i < particles.size(); ++i)
                if (particles.wall_group[i] == static_cast<int>(g))
                  {
                    const Vec3 &x = particles.position[i];
                    const double rx = x.x - w.axis_x, ry = x.y - w.axis_y;
                    const double r  = std::sqrt(rx * rx + ry * ry);
                    f_r += (particles.force[i].x * rx + particles.force[i].y * ry) / r;
                  }
              const double scale = 1.0 + w.servo.strain_rate(f_r / area) * dt;
              w.radius *= scale;
              for (std::size_t i = 0; i < particles.size(); ++i)
                if (particles.wall_group[i] == static_cast<int>(g))
                  {
                    Vec3 &x = particles.position[i];
                    x.x     = w.axis_x + (x.x - w.axis_x) * scale;
                    x.y     = w.axis_y + (x.y - w.axis_y) * scale;
                  }
              break;
            }
          default:
            break;
        }
      }
  }

  void Simulation::advance()
  {
    const double dt  = time_step;
    const double dtf = 0.5 * dt;
    move_walls_and_box();

    // Rotation of the rotating walls in this step.
    std::vector<std::pair<double, double>> rotation(walls.size(), {1.0, 0.0});
    for (std::size_t g = 0; g < walls.size(); ++g)
      if (walls[g].motion == WallGroup::Motion::rotating)
        rotation[g] = {std::cos(walls[g].angular_velocity * dt),
                       std::sin(walls[g].angular_velocity * dt)};

    auto &p = particles;
    const std::size_t n = p.size();
    double max_disp2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_disp2)
    for (std::size_t i = 0; i < n; ++i)
      {
        const int g = p.wall_group[i];
        if (g == free_particle)
          {
            p.velocity[i] += (dtf * p.inv_mass[i]) * p.force[i];
            p.position[i] += dt * p.velocity[i];
            p.omega[i] += (dtf * p.inv_inertia[i]) * p.torque[i];
          }
        else
          {
            const WallGroup &w = walls[g];
            if (w.motion == WallGroup::Motion::rotating)
              {
                const auto [c, s] = rotation[g];
                Vec3 &x  = p.position[i];
                const double rx = x.x - w.axis_x, ry = x.y - w.axis_y;
                x.x = w.axis_x + c * rx - s * ry;
                x.y = w.axis_y + s * rx + c * ry;
                p.velocity[i] = {-w.angular_velocity * (x.y - w.axis_y),
                                 w.angular_velocity * (x.x - w.axis_x), 0.0};
                p.omega[i] = {0.0, 0.0, w.angular_velocity};
              }
            else if (w.motion == WallGroup::Motion::translating)
              {
                p.velocity[i] = w.velocity;
                p.position[i] += dt * w.velocity;
              }
          }
        packed[i] = {p.position[i].x, p.position[i].y, p.position[i].z, p.radius[i]};
        max_disp2 = std::max(max_disp2, norm_square(non_affine_displacement(
                                          neighbors, box, p.position[i], i, time + dt)));
      }

    if (neighbor_list_is_stale(neighbors, box, std::sqrt(max_disp2), time + dt))
      {
        rebuild_neighbor_list(particles, box, neighbors, time + dt, &lees_edwards_momentum);
        pack_all();
      }
    compute_forces();
    finish_step();
    ++step;
    time += dt;
  }

  void Simulation::compute_forces()
  {
    const std::size_t n = particles.size();
    own_force.resize(n);
    own_torque.resize(n);
    servo_term.resize(n);
    if (pair_forces.size() != neighbors.n_pairs() || touching.size() != neighbors.n_pairs() ||
        neighbors.n_builds != touching_build)
      {
        // New list (or restart): treat every pair as touching once, so the
        // first pass clears the springs of the pairs that do not touch.
        pair_forces.resize(neighbors.n_pairs());
        touching.assign(neighbors.n_pairs(), 1);
        touching_build = neighbors.n_builds;
      }
    if (contact.model == ContactModel::thesis)
      {
        const ThesisSpringDashpot law(contact);
        if (servo.active)
          compute_pair_forces<ThesisSpringDashpot, true>(law);
        else
          compute_pair_forces<ThesisSpringDashpot, false>(law);
      }
    else
      {
        const LammpsHookeHistory law(contact);
        if (servo.active)
          compute_pair_forces<LammpsHookeHistory, true>(law);
        else
          compute_pair_forces<LammpsHookeHistory, false>(law);
      }
  }

  template <class Law, bool with_virial>
  void Simulation::compute_pair_forces(const Law &law)
  {
    const ImageTable  table = images();
    const double      dt    = time_step;
    const auto       &p     = particles;
    const auto       &nl    = neighbors;
    const std::size_t n     = p.size();
    const Vec3       *pos   = p.position.data();
    const PositionRadius *pk = packed.data();
    const Vec3       *vel   = p.velocity.data();
    const Vec3       *omg   = p.omega.data();
    const double     *rad   = p.radius.data();
    const double     *inv_m = p.inv_mass.data();
    Vec3             *hist  = neighbors.history.data();
    PairForce        *pf    = pair_forces.data();
    std::uint8_t     *touch = touching.data();

#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      {
        const Vec3   xi = pos[i], vi = vel[i], wi = omg[i];
        const double ri = rad[i], inv_mi = inv_m[i];
        Vec3         fi, ti;
        double       w_yy = 0;
        for (std::uint32_t q = nl.first[i]; q < nl.first[i + 1]; ++q)
          {
            const std::uint32_t   j     = nl.partner[q];
            const ImageShift     &shift = table[nl.image[q]];
            const PositionRadius &xj    = pk[j];
            const Vec3 d{xi.x - xj.x - shift.position.x, xi.y - xj.y - shift.position.y,
                         xi.z - xj.z - shift.position.z};
            const double rsq = norm_square(d);
            const double rs  = ri + xj.r;
            if (rsq >= rs * rs)
              {
                if (touch[q])
                  {
                    hist[q]  = Vec3();
                    touch[q] = 0;
                  }
                continue;
              }
            touch[q] = 1;
            const Vec3   vr    = vi - vel[j] - shift.velocity;
            const double m_eff = 1.0 / (inv_mi + inv_m[j]);
            Vec3         f, tor;
            contact_force(law, d, rsq, ri, rad[j], vr, wi, omg[j], m_eff, dt,
                          hist[q], f, tor);
            fi += f;
            ti -= ri * tor;
            pf[q].force_on_i  = f;
            pf[q].torque_on_j = rad[j] * tor;
            if constexpr (with_virial)
              w_yy += f.y * d.y;
          }
        own_force[i]  = fi;
        own_torque[i] = ti;
        if constexpr (with_virial)
          servo_term[i] = w_yy;
      }
  }

  void Simulation::finish_step()
  {
    auto             &p   = particles;
    const std::size_t n   = p.size();
    const double      dtf = 0.5 * time_step;
    const auto       &nl  = neighbors;
    const bool        kick = !finish_step_forces_only;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      {
        Vec3 f = own_force[i], t = own_torque[i];
        for (std::uint32_t k = nl.incoming_first[i]; k < nl.incoming_first[i + 1]; ++k)
          {
            const std::uint32_t q = nl.incoming_pair[k];
            if (!touching[q])
              continue;
            f -= pair_forces[q].force_on_i;
            t -= pair_forces[q].torque_on_j;
          }
        if (p.wall_group[i] == free_particle)
          {
            f += p.mass[i] * gravity;
            if (kick)
              {
                p.velocity[i] += (dtf * p.inv_mass[i]) * f;
                p.omega[i] += (dtf * p.inv_inertia[i]) * t;
              }
            if (servo.active)
              servo_term[i] += p.mass[i] * p.velocity[i].y * p.velocity[i].y;
          }
        p.force[i]  = f;
        p.torque[i] = t;
      }
    if (servo.active)
      servo.measured_syy = deterministic_sum(n, servo_term.data()) / box.volume();

    // Group forces (the load-controlled plates, second half kick, and the
    // radial servo need them; fixed walls do not).
    bool need_group_forces = false;
    for (auto &w : walls)
      {
        w.total_force = Vec3();
        need_group_forces |= w.load_controlled || w.motion == WallGroup::Motion::radial_servo;
      }
    if (need_group_forces)
      for (std::size_t i = 0; i < n; ++i)
        if (p.wall_group[i] >= 0)
          walls[p.wall_group[i]].total_force += p.force[i];
    for (auto &w : walls)
      if (w.motion == WallGroup::Motion::translating && w.load_controlled)
        {
          w.load_acceleration =
            (w.total_force.y - w.target_pressure * w.load_area) / w.total_mass + gravity.y;
          if (kick)
            w.velocity.y += dtf * w.load_acceleration;
          if (w.max_speed > 0)
            w.velocity.y = std::clamp(w.velocity.y, -w.max_speed, w.max_speed);
        }
  }

  std::uint64_t Simulation::state_hash() const
  {
    std::uint64_t h   = 1469598103934665603ull;
    auto          mix = [&](const void *data, std::size_t bytes) {
      const auto *c = static_cast<const unsigned char *>(data);
      for (std::size_t k = 0; k < bytes; ++k)
        h = (h ^ c[k]) * 1099511628211ull;
    };
    mix(particles.position.data(), particles.size() * sizeof(Vec3));
    mix(particles.velocity.data(), particles.size() * sizeof(Vec3));
    mix(particles.omega.data(), particles.size() * sizeof(Vec3));
    mix(particles.id.data(), particles.size() * sizeof(std::int64_t));
    mix(neighbors.history.data(), neighbors.n_pairs() * sizeof(Vec3));
    mix(&box.length, sizeof(Vec3));
    mix(&box.shear_offset, sizeof(double));
    return h;
  }
} // namespace granulo::dem
