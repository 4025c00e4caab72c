// Time integration, wall motion and the box servo.

#include <granulo/dem/simulation.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <omp.h>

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
    return m_small == 0 ? 0 : binary_contact_time(contact, m_small);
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

  void Simulation::list_wall_particles()
  {
    wall_particles.clear();
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (!particles.is_free(i))
        wall_particles.push_back(static_cast<std::uint32_t>(i));
    wall_list_build = neighbors.n_builds;
    wall_list_size  = particles.size();
  }

  void Simulation::save_wall_particles(const Vec3 *a, const Vec3 *b,
                                       const Vec3 *c)
  {
    if (wall_list_build != neighbors.n_builds ||
        wall_list_size != particles.size())
      list_wall_particles();
    const std::size_t n_walls = wall_particles.size();
    wall_saved.resize(3 * n_walls);
    for (std::size_t k = 0; k < n_walls; ++k)
      {
        const std::uint32_t i = wall_particles[k];
        wall_saved[3 * k]     = a[i];
        wall_saved[3 * k + 1] = b[i];
        wall_saved[3 * k + 2] = c[i];
      }
  }

  std::pair<std::size_t, std::size_t> Simulation::thread_particles(int t, int nt) const
  {
    const auto       &bf = neighbors.block_first;
    const std::size_t n  = particles.size();
    const auto        tt = static_cast<std::size_t>(t), nn = static_cast<std::size_t>(nt);
    if (bf.size() < 2 || bf.back() != n)
      return {n * tt / nn, n * (tt + 1) / nn};
    const std::size_t nb = bf.size() - 1;
    return {bf[nb * tt / nn], bf[nb * (tt + 1) / nn]};
  }

  void Simulation::pack_all()
  {
    const std::size_t n = particles.size();
    list_wall_particles();
    packed.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      packed[i] = {particles.position[i].x, particles.position[i].y,
                   particles.position[i].z, particles.radius[i]};
  }

  void Simulation::move_walls_and_box()
  {
    const double dt = time_step;

    // Height servo: affine dilation of the box and of all positions along
    // y about box.lo.y. The mean shear flow v_x = shear_rate (y - centre)
    // (centre = lo + L_y/2) is carried in the velocities, so it must be
    // dilated with the positions: a sphere moved from y to
    // y' = lo + (y - lo) scale sits at y' - centre' = scale (y - centre),
    // where the flow is shear_rate scale (y - centre). Its x velocity is
    // raised by shear_rate (scale - 1)(y - centre) and the fluctuations
    // are kept. (Positions only would leave the flow of the compacted
    // packing steeper than the images impose, a velocity profile that
    // relaxes over (L_y/d)^2 I^2/mu strain units.) The y and z velocities
    // are fluctuations about a zero mean, and the dilation rate itself is
    // not put into the velocities (as the images' velocities do not carry
    // it either).
    if (servo.active)
      {
        const double scale =
          1.0 + servo.control.strain_rate(servo.measured_stress) * dt;
        const double lo = box.lo.y, centre = box.lo.y + 0.5 * box.length.y;
        const double dv = box.lees_edwards ? box.shear_rate * (scale - 1.0) : 0.0;
        box.length.y *= scale;
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < particles.size(); ++i)
          {
            const double y = particles.position[i].y;
            particles.position[i].y = lo + (y - lo) * scale;
            if (particles.is_free(i))
              particles.velocity[i].x += dv * (y - centre);
          }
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
                double &v = w.velocity[w.load_axis];
                v += 0.5 * dt * w.load_acceleration;
                if (w.max_speed > 0)
                  v = std::clamp(v, -w.max_speed, w.max_speed);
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
    // The linked plates' velocities for this step's drift.
    limit_load_link_play();
  }

  std::vector<double> Simulation::load_link_offsets() const
  {
    std::vector<double> sum(walls.size(), 0.0), count(walls.size(), 0.0);
    std::vector<char>   linked(walls.size(), 0);
    for (const auto &[a, b] : load_links)
      linked[static_cast<std::size_t>(a)] = linked[static_cast<std::size_t>(b)] = 1;
    const auto &p = particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int g = p.wall_group[i];
        if (g >= 0 && linked[static_cast<std::size_t>(g)])
          {
            const auto gg = static_cast<std::size_t>(g);
            sum[gg] += p.position[i][walls[gg].load_axis];
            count[gg] += 1;
          }
      }
    for (std::size_t g = 0; g < walls.size(); ++g)
      if (count[g] > 0)
        sum[g] = sum[g] / count[g] - (g < load_link_reference.size() ? load_link_reference[g] : 0.0);
    return sum;
  }

  void Simulation::set_load_link_reference()
  {
    load_link_reference.assign(walls.size(), 0.0);
    load_link_reference = load_link_offsets();
  }

  void Simulation::limit_load_link_play()
  {
    if (load_links.empty())
      return;
    const double dt     = time_step;
    const auto   offset = load_link_offsets();
    // Sweep until no pair is left separating beyond its play (a merge can
    // make a neighbouring pair separate again), at most walls.size() + 1
    // sweeps.
    for (std::size_t sweep = 0; sweep <= walls.size(); ++sweep)
      {
        bool merged = false;
        for (const auto &[ia, ib] : load_links)
          {
            WallGroup &a = walls[static_cast<std::size_t>(ia)], &b = walls[static_cast<std::size_t>(ib)];
            const int    ax = a.load_axis;
            double      &va = a.velocity[ax], &vb = b.velocity[ax];
            const double s  = offset[static_cast<std::size_t>(ia)] - offset[static_cast<std::size_t>(ib)] +
                             dt * (va - vb);
            if ((s > load_link_play && va > vb) || (s < -load_link_play && va < vb))
              {
                const double v = (a.total_mass * va + b.total_mass * vb) / (a.total_mass + b.total_mass);
                va = vb = v;
                merged = true;
              }
          }
        if (!merged)
          break;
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
    const int    *group = p.wall_group.data();
    const double *inv_m = p.inv_mass.data(), *inv_i = p.inv_inertia.data();
    const Vec3   *force = p.force.data(), *torque = p.torque.data();
    Vec3         *vel = p.velocity.data(), *omg = p.omega.data(), *pos = p.position.data();
    // First half kick and drift of every particle in SIMD lanes; the wall
    // particles are then put back and moved as prescribed.
    // (The particles are reordered only by list builds.)
    save_wall_particles(vel, pos, omg);
    const std::size_t n_walls = wall_particles.size();
    {
      const double *f = &force[0].x, *t = &torque[0].x;
      double       *v = &vel[0].x, *x = &pos[0].x, *w = &omg[0].x;
#pragma omp parallel
      {
        const auto range = thread_particles(omp_get_thread_num(), omp_get_num_threads());
#pragma omp simd
        for (std::size_t i = range.first; i < range.second; ++i)
        {
          const double a = dtf * inv_m[i], b = dtf * inv_i[i];
          for (int k = 0; k < 3; ++k)
            {
              const std::size_t c = 3 * i + k;
              v[c] += a * f[c];
              x[c] += dt * v[c];
              w[c] += b * t[c];
            }
        }
      }
    }
    for (std::size_t k = 0; k < n_walls; ++k)
      {
        const std::uint32_t i = wall_particles[k];
        vel[i] = wall_saved[3 * k];
        pos[i] = wall_saved[3 * k + 1];
        omg[i] = wall_saved[3 * k + 2];
        const WallGroup &w = walls[group[i]];
        if (w.motion == WallGroup::Motion::rotating)
          {
            const auto [c, s] = rotation[group[i]];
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
    // Positions for the force kernel, and the displacement since the list
    // build.
    double max_disp2 = 0;
    const double *rad = p.radius.data();
    PositionRadius *pk = packed.data();
    if (box.lees_edwards)
      {
#pragma omp parallel reduction(max : max_disp2)
        {
          const auto range = thread_particles(omp_get_thread_num(), omp_get_num_threads());
          for (std::size_t i = range.first; i < range.second; ++i)
          {
            pk[i] = {pos[i].x, pos[i].y, pos[i].z, rad[i]};
            max_disp2 = std::max(max_disp2, norm_square(non_affine_displacement(
                                              neighbors, box, pos[i], i, time + dt)));
          }
        }
      }
    else
      {
        const Vec3 *ref = neighbors.reference_position.data();
#pragma omp parallel reduction(max : max_disp2)
        {
          const auto range = thread_particles(omp_get_thread_num(), omp_get_num_threads());
#pragma omp simd reduction(max : max_disp2)
          for (std::size_t i = range.first; i < range.second; ++i)
          {
            pk[i] = {pos[i].x, pos[i].y, pos[i].z, rad[i]};
            const double d2 = norm_square(pos[i] - ref[i]);
            max_disp2 = max_disp2 > d2 ? max_disp2 : d2;
          }
        }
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
    servo_term.resize(n);
    if (incoming_forces.size() != neighbors.n_pairs() || touching.size() != neighbors.n_pairs() ||
        neighbors.n_builds != touching_build)
      {
        // New list (or restart): treat every pair as touching once, so the
        // first pass clears the springs of the pairs that do not touch.
        incoming_forces.resize(neighbors.n_pairs());
        touching.assign(neighbors.n_pairs(), 1);
        incoming_touching.assign(neighbors.n_pairs(), 1);
        touching_build = neighbors.n_builds;
      }
    if (contact.model == ContactModel::thesis)
      {
        const ThesisSpringDashpot law(contact);
        if (!servo.active)
          compute_pair_forces<ThesisSpringDashpot, 0>(law);
        else if (servo.mean_pressure)
          compute_pair_forces<ThesisSpringDashpot, 2>(law);
        else
          compute_pair_forces<ThesisSpringDashpot, 1>(law);
      }
    else
      {
        const LammpsHookeHistory law(contact);
        if (!servo.active)
          compute_pair_forces<LammpsHookeHistory, 0>(law);
        else if (servo.mean_pressure)
          compute_pair_forces<LammpsHookeHistory, 2>(law);
        else
          compute_pair_forces<LammpsHookeHistory, 1>(law);
      }
  }

  void Simulation::ContactScratch::reserve(std::size_t n)
  {
    if (n <= capacity)
      return;
    capacity = n + n / 2;
    pair.resize(capacity);
    broken.resize(capacity);
    data.resize(n_fields * capacity);
  }

  template <class Law, int virial>
  void Simulation::compute_pair_forces(const Law &law)
  {
    const ImageTable  table = images();
    const double      dt    = time_step;
    const auto       &p     = particles;
    const auto       &nl    = neighbors;
    const PositionRadius *pk = packed.data();
    const Vec3       *vel   = p.velocity.data();
    const Vec3       *omg   = p.omega.data();
    const double     *inv_m = p.inv_mass.data();
    const std::uint32_t *first   = nl.first.data();
    const std::uint32_t *partner = nl.partner.data();
    const std::uint8_t  *image   = nl.image.data();
    const std::uint32_t *owner   = nl.owner.data();
    Vec3             *hist  = neighbors.history.data();
    PairForce        *pf    = incoming_forces.data();
    std::uint8_t     *touch = touching.data();
    std::uint8_t     *in_touch = incoming_touching.data();
    const std::uint32_t *slot = nl.incoming_slot.data();
    Vec3             *acc_f = particles.force.data();
    Vec3             *acc_t = particles.torque.data();
    const std::uint32_t *block_first = nl.block_first.data();
    const bool        record = record_pair_forces;
    double           *w_servo  = servo_term.data();

    // Particles in chunks: (1) select the touching pairs of the chunk
    // (branch free), (2) gather their inputs into lanes, (3) evaluate the
    // contacts in SIMD lanes, (4) write the results back in pair order.
    constexpr std::size_t chunk    = 64;
    const std::size_t     n_blocks = nl.block_first.size() - 1;
    contact_scratch.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
    {
      ContactScratch &cs = contact_scratch[static_cast<std::size_t>(omp_get_thread_num())];
      // Blocks in the same contiguous shares as thread_particles().
      const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t t  = static_cast<std::size_t>(omp_get_thread_num());
      for (std::size_t b = n_blocks * t / nt; b < n_blocks * (t + 1) / nt; ++b)
      {
      const std::uint32_t block_begin = block_first[b], block_end = block_first[b + 1];
      for (std::size_t i = block_begin; i < block_end; ++i)
        {
          acc_f[i] = Vec3();
          acc_t[i] = Vec3();
          if constexpr (virial > 0)
            w_servo[i] = 0;
        }
      for (std::size_t i_begin = block_begin; i_begin < block_end; i_begin += chunk)
        {
          const std::size_t i_end = std::min<std::size_t>(block_end, i_begin + chunk);
          cs.reserve(first[i_end] - first[i_begin]);
          std::uint32_t *cq = cs.pair.data();
          std::uint32_t *cb = cs.broken.data();
          double *const  lane = cs.data.data();
          const std::size_t cap = cs.capacity;
          double *dx = lane, *dy = dx + cap, *dz = dy + cap, *rsq_ = dz + cap;
          double *ri_ = rsq_ + cap, *rj_ = ri_ + cap, *me_ = rj_ + cap;
          double *vx = me_ + cap, *vy = vx + cap, *vz = vy + cap;
          double *wix = vz + cap, *wiy = wix + cap, *wiz = wiy + cap;
          double *wjx = wiz + cap, *wjy = wjx + cap, *wjz = wjy + cap;
          double *hx = wjz + cap, *hy = hx + cap, *hz = hy + cap;
          double *fx = hz + cap, *fy = fx + cap, *fz = fy + cap;
          double *tx = fz + cap, *ty = tx + cap, *tz = ty + cap;

          // (1) Select, branch free over the flat pair range: a contact
          // enters the lanes, a pair that stopped touching enters the list
          // of springs to clear.
          const std::uint32_t q_begin = first[i_begin], q_end = first[i_end];
          std::size_t m = 0, n_broken = 0;
          for (std::uint32_t q = q_begin; q < q_end; ++q)
            {
              const PositionRadius &xi    = pk[owner[q]];
              const PositionRadius &xj    = pk[partner[q]];
              const Vec3           &shift = table[image[q]].position;
              const double ddx = xi.x - xj.x - shift.x;
              const double ddy = xi.y - xj.y - shift.y;
              const double ddz = xi.z - xj.z - shift.z;
              const double rsq = ddx * ddx + ddy * ddy + ddz * ddz;
              const double rs  = xi.r + xj.r;
              const std::uint8_t t = rsq < rs * rs;
              cb[n_broken] = q;
              n_broken += touch[q] & (t ^ 1);
              touch[q] = t;
              cq[m]    = q;
              m += t;
            }
          for (std::size_t k = 0; k < n_broken; ++k)
            {
              hist[cb[k]]           = Vec3();
              in_touch[slot[cb[k]]] = 0;
            }

          // (2) Gather.
          for (std::size_t k = 0; k < m; ++k)
            {
              const std::uint32_t q = cq[k], i = owner[q], j = partner[q];
              const ImageShift   &shift = table[image[q]];
              const PositionRadius &xi = pk[i], &xj = pk[j];
              dx[k]   = xi.x - xj.x - shift.position.x;
              dy[k]   = xi.y - xj.y - shift.position.y;
              dz[k]   = xi.z - xj.z - shift.position.z;
              rsq_[k] = dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k];
              const Vec3 vr = vel[i] - vel[j] - shift.velocity;
              ri_[k] = xi.r;
              rj_[k] = xj.r;
              me_[k] = inv_m[i] + inv_m[j];
              vx[k] = vr.x, vy[k] = vr.y, vz[k] = vr.z;
              wix[k] = omg[i].x, wiy[k] = omg[i].y, wiz[k] = omg[i].z;
              wjx[k] = omg[j].x, wjy[k] = omg[j].y, wjz[k] = omg[j].z;
              hx[k] = hist[q].x, hy[k] = hist[q].y, hz[k] = hist[q].z;
            }

          // (3) Evaluate.
#pragma omp simd
          for (std::size_t k = 0; k < m; ++k)
            {
              Vec3 shear{hx[k], hy[k], hz[k]}, f, tor;
              contact_force(law, Vec3{dx[k], dy[k], dz[k]}, rsq_[k], ri_[k], rj_[k],
                            Vec3{vx[k], vy[k], vz[k]}, Vec3{wix[k], wiy[k], wiz[k]},
                            Vec3{wjx[k], wjy[k], wjz[k]}, 1.0 / me_[k], dt, shear, f, tor);
              hx[k] = shear.x, hy[k] = shear.y, hz[k] = shear.z;
              fx[k] = f.x, fy[k] = f.y, fz[k] = f.z;
              tx[k] = tor.x, ty[k] = tor.y, tz[k] = tor.z;
            }

          // (4) Add the forces in pair order.
          for (std::size_t k = 0; k < m; ++k)
            {
              const std::uint32_t q = cq[k], i = owner[q], j = partner[q];
              const std::uint32_t s = slot[q];
              const Vec3 f{fx[k], fy[k], fz[k]}, tor{tx[k], ty[k], tz[k]};
              const Vec3 tor_j = rj_[k] * tor;
              hist[q] = Vec3{hx[k], hy[k], hz[k]};
              acc_f[i] += f;
              acc_t[i] -= ri_[k] * tor;
              if (j < block_end)
                {
                  acc_f[j] -= f;
                  acc_t[j] -= tor_j;
                  if (record)
                    pf[s] = {f, tor_j};
                }
              else
                {
                  pf[s]       = {f, tor_j};
                  in_touch[s] = 1;
                }
              if constexpr (virial == 1)
                w_servo[i] += f.y * dy[k];
              else if constexpr (virial == 2)
                w_servo[i] += f.x * dx[k] + f.y * dy[k] + f.z * dz[k];
            }
        }
      }
    }
  }

  void Simulation::finish_step()
  {
    auto             &p   = particles;
    const std::size_t n   = p.size();
    const double      dtf = 0.5 * time_step;
    const auto       &nl  = neighbors;
    const bool        kick = !finish_step_forces_only;
    // Pairs across blocks (the particles that have any, in pair order).
    const std::size_t n_cross = nl.cross_particles.size();
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < n_cross; ++c)
      {
        const std::uint32_t i = nl.cross_particles[c];
        Vec3 f = p.force[i], t = p.torque[i];
        for (std::uint32_t k = nl.incoming_first[i]; k < nl.incoming_cross_end[i]; ++k)
          {
            if (!incoming_touching[k])
              continue;
            f -= incoming_forces[k].force_on_i;
            t -= incoming_forces[k].torque_on_j;
          }
        p.force[i]  = f;
        p.torque[i] = t;
      }
    // Gravity and the second half kick of the free particles, in SIMD lanes
    // (selects keep the wall particles' values bit for bit).
    const double *mass = p.mass.data(), *inv_m = p.inv_mass.data(), *inv_i = p.inv_inertia.data();
    Vec3       *force = p.force.data(), *torque = p.torque.data();
    Vec3       *vel = p.velocity.data(), *omg = p.omega.data();
    double     *w_servo = servo_term.data();
    const double g[3] = {gravity.x, gravity.y, gravity.z};
    const bool  with_servo = servo.active;
    // Gravity and the second half kick of every particle in SIMD lanes; the
    // wall particles (no gravity, no kick) are then put back.
    save_wall_particles(force, vel, omg);
    const std::size_t n_walls = wall_particles.size();
    {
      double *f = &force[0].x, *v = &vel[0].x, *w = &omg[0].x;
      const double *t = &torque[0].x;
      if (kick)
        {
#pragma omp parallel
          {
            const auto range = thread_particles(omp_get_thread_num(), omp_get_num_threads());
#pragma omp simd
            for (std::size_t i = range.first; i < range.second; ++i)
            {
              const double m = mass[i], a = dtf * inv_m[i], b = dtf * inv_i[i];
              for (int k = 0; k < 3; ++k)
                {
                  const std::size_t c = 3 * i + k;
                  f[c] += m * g[k];
                  v[c] += a * f[c];
                  w[c] += b * t[c];
                }
            }
          }
        }
      else
        {
#pragma omp parallel
          {
            const auto range = thread_particles(omp_get_thread_num(), omp_get_num_threads());
#pragma omp simd
            for (std::size_t i = range.first; i < range.second; ++i)
            {
              const double m = mass[i];
              for (int k = 0; k < 3; ++k)
                f[3 * i + k] += m * g[k];
            }
          }
        }
    }
    for (std::size_t k = 0; k < n_walls; ++k)
      {
        const std::uint32_t i = wall_particles[k];
        force[i] = wall_saved[3 * k];
        vel[i]   = wall_saved[3 * k + 1];
        omg[i]   = wall_saved[3 * k + 2];
      }
    if (with_servo && !servo.mean_pressure)
      for (std::size_t i = 0; i < n; ++i)
        if (p.is_free(i))
          w_servo[i] += mass[i] * vel[i].y * vel[i].y;
    if (with_servo && servo.mean_pressure)
      {
        const Vec3  *pos    = p.position.data();
        const double centre = box.lo.y + 0.5 * box.length.y;
        for (std::size_t i = 0; i < n; ++i)
          if (p.is_free(i))
            {
              const double u = vel[i].x - box.shear_rate * (pos[i].y - centre);
              w_servo[i] += mass[i] * (u * u + vel[i].y * vel[i].y + vel[i].z * vel[i].z);
            }
      }
    if (servo.active)
      servo.measured_stress = deterministic_sum(n, servo_term.data()) /
                              (servo.mean_pressure ? 3 * box.volume() : box.volume());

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
          const int a = w.load_axis;
          w.load_acceleration =
            (w.total_force[a] - w.target_pressure * w.load_area) / w.total_mass + gravity[a];
          double &v = w.velocity[a];
          if (kick)
            v += dtf * w.load_acceleration;
          if (w.max_speed > 0)
            v = std::clamp(v, -w.max_speed, w.max_speed);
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
