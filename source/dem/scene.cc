// Scene construction: packings, rough walls of frozen spheres, controls.

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/dem/lammps_io.h>
#include <granulo/dem/scene.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace granulo::dem
{
  namespace
  {
    std::string fmt(double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    [[noreturn]] void fail(const RunParameters &prm, const std::string &entry,
                           const std::string &message)
    {
      throw core::InputError(prm.prm_file + ": " + entry + ": " + message);
    }

    /// Uniform double in [0,1) from the raw generator: the same sequence on
    /// every platform (std::uniform_real_distribution is not specified).
    double uniform(std::mt19937_64 &rng)
    {
      return static_cast<double>(rng() >> 11) * 0x1.0p-53;
    }

    /// Diameters of the mobile spheres, in random order.
    std::vector<double> make_diameters(const RunParameters &prm, std::mt19937_64 &rng)
    {
      const unsigned int  n = prm.n_particles;
      std::vector<double> d(n, prm.small_diameter);
      if (prm.sizes == SizeDistribution::bidisperse)
        {
          // Number fraction of large spheres from their volume fraction.
          const double f  = prm.large_volume_fraction;
          const double nl = f / std::pow(prm.large_diameter, 3);
          const double ns = (1 - f) / std::pow(prm.small_diameter, 3);
          const auto   n_large = static_cast<unsigned int>(std::lround(n * nl / (nl + ns)));
          for (unsigned int k = 0; k < n_large; ++k)
            d[k] = prm.large_diameter;
          for (unsigned int k = n; k > 1; --k) // Fisher–Yates
            std::swap(d[k - 1], d[rng() % k]);
        }
      else if (prm.sizes == SizeDistribution::polydisperse)
        for (auto &x : d)
          x = prm.small_diameter + (prm.large_diameter - prm.small_diameter) * uniform(rng);
      return d;
    }

    double solid_volume(const std::vector<double> &d)
    {
      double v = 0;
      for (double x : d)
        v += M_PI / 6 * x * x * x;
      return v;
    }

    double mean(const std::vector<double> &d)
    {
      double s = 0;
      for (double x : d)
        s += x;
      return s / d.size();
    }

    /// Random sequential insertion without overlap (against the spheres
    /// already in @p p too, walls included), largest spheres first.
    /// @p draw(r, q) draws a candidate centre for sphere q (in insertion
    /// order) of radius r.
    template <class Draw>
    void insert_randomly(Particles &p, const Box &box, std::vector<double> diameters,
                         double density, Draw &&draw,
                         const RunParameters &prm)
    {
      std::stable_sort(diameters.begin(), diameters.end(), std::greater<double>());
      const double d_max = std::max(diameters.empty() ? 0.0 : diameters[0],
                                    p.size() ? *std::max_element(p.radius.begin(), p.radius.end()) * 2 : 0.0);
      // Bucket grid over the bounding box of the insertion region.
      Vec3 lo = box.lo, len = box.length;
      int  n[3];
      for (int k = 0; k < 3; ++k)
        n[k] = std::max(1, static_cast<int>(len[k] / d_max));
      std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
      auto cell_coord = [&](int k, double x) {
        int c = static_cast<int>(std::floor((x - lo[k]) / len[k] * n[k]));
        return box.periodic[k] ? ((c % n[k]) + n[k]) % n[k] : std::clamp(c, 0, n[k] - 1);
      };
      auto cell_index = [&](int a, int b, int c) { return (static_cast<std::size_t>(c) * n[1] + b) * n[0] + a; };
      auto insert_in_cells = [&](std::uint32_t i) {
        const Vec3 &x = p.position[i];
        cells[cell_index(cell_coord(0, x.x), cell_coord(1, x.y), cell_coord(2, x.z))].push_back(i);
      };
      for (std::uint32_t i = 0; i < p.size(); ++i)
        insert_in_cells(i);

      for (std::size_t q = 0; q < diameters.size(); ++q)
        {
          const double d = diameters[q];
          const double r = 0.5 * d;
          bool         placed = false;
          for (int attempt = 0; attempt < 200000 && !placed; ++attempt)
            {
              const Vec3 x = draw(r, q);
              bool       ok = true;
              int        c[3] = {cell_coord(0, x.x), cell_coord(1, x.y), cell_coord(2, x.z)};
              for (int dz = -1; dz <= 1 && ok; ++dz)
                for (int dy = -1; dy <= 1 && ok; ++dy)
                  for (int dx = -1; dx <= 1 && ok; ++dx)
                    {
                      int e[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                      bool skip = false;
                      for (int k = 0; k < 3; ++k)
                        {
                          if (box.periodic[k])
                            e[k] = ((e[k] % n[k]) + n[k]) % n[k];
                          else if (e[k] < 0 || e[k] >= n[k])
                            skip = true;
                        }
                      if (skip)
                        continue;
                      for (std::uint32_t j : cells[cell_index(e[0], e[1], e[2])])
                        {
                          Vec3 s = x - p.position[j];
                          for (int k = 0; k < 3; ++k)
                            if (box.periodic[k])
                              s[k] -= std::nearbyint(s[k] / len[k]) * len[k];
                          const double rr = r + p.radius[j];
                          if (norm_square(s) < rr * rr)
                            {
                              ok = false;
                              break;
                            }
                        }
                    }
              if (ok)
                {
                  p.add(x, d, density, 1);
                  insert_in_cells(static_cast<std::uint32_t>(p.size() - 1));
                  placed = true;
                }
            }
          if (!placed)
            fail(prm, "Particles/Initial solid fraction",
                 "random insertion failed; use a lower initial solid fraction or a larger cell");
        }
      // Ids in insertion order, walls first.
      for (std::size_t i = 0; i < p.size(); ++i)
        p.id[i] = static_cast<std::int64_t>(i) + 1;
    }

    /// A rough plane of frozen spheres (diameter d) at height y, on a square
    /// lattice that fits the periodic x and z lengths, with random height
    /// jitter of a quarter diameter.
    void add_rough_plane(Particles &p, const Box &box, double y, double d, double density,
                         int group, std::mt19937_64 &rng)
    {
      const int nx = std::max(1, static_cast<int>(std::lround(box.length.x / d)));
      const int nz = std::max(1, static_cast<int>(std::lround(box.length.z / d)));
      for (int a = 0; a < nx; ++a)
        for (int c = 0; c < nz; ++c)
          p.add({box.lo.x + (a + 0.5) * box.length.x / nx,
                 y + 0.25 * d * (uniform(rng) - 0.5),
                 box.lo.z + (c + 0.5) * box.length.z / nz},
                d, density, 2, group);
    }

    /// A cylinder of frozen spheres of diameter d, centres at radius R,
    /// rows along z offset by half a spacing (rough but without gaps).
    void add_cylinder(Particles &p, const Box &box, double R, double d, double density,
                      int group)
    {
      const int n_theta = std::max(3, static_cast<int>(std::lround(2 * M_PI * R / d)));
      const int n_z     = std::max(1, static_cast<int>(std::lround(box.length.z / d)));
      for (int c = 0; c < n_z; ++c)
        for (int a = 0; a < n_theta; ++a)
          {
            const double t = 2 * M_PI * (a + 0.5 * (c % 2)) / n_theta;
            p.add({R * std::cos(t), R * std::sin(t), box.lo.z + (c + 0.5) * box.length.z / n_z},
                  d, density, 2, group);
          }
    }

    /// A rough annular disc of frozen spheres (diameter d) with centres at
    /// height z (jitter of a quarter diameter): rings from radius r_lo to
    /// r_hi at equal spacing of at least d, each with as many spheres as fit
    /// at spacing d or more, the rings at random phases.
    /// A rough disc of rows of spheres from r_lo to r_hi (centres) at
    /// height z (jitter +- d/8). With n_rings > 1 its rows are split, from
    /// the inside out, into that many consecutive runs of rows (as equal as
    /// possible), ring k in group `group + k`. Returns the radii where the
    /// rings meet (midway between their rows; empty for one ring).
    std::vector<double> add_rough_disc(Particles &p, double r_lo, double r_hi, double z, double d,
                                       double density, int group, std::mt19937_64 &rng,
                                       int n_rings = 1)
    {
      const int    n_gaps  = std::max(0, static_cast<int>(std::floor((r_hi - r_lo) / d)));
      const double spacing = n_gaps > 0 ? (r_hi - r_lo) / n_gaps : 0.0;
      const int    n_rows  = n_gaps + 1;
      auto ring_of = [&](int row) { return row * n_rings / n_rows; };
      std::vector<double> boundaries;
      for (int k = 1; k < n_rows; ++k)
        if (ring_of(k) != ring_of(k - 1))
          boundaries.push_back(r_lo + (k - 0.5) * spacing);
      for (int k = 0; k <= n_gaps; ++k)
        {
          const double r     = r_lo + k * spacing;
          const int    n     = std::max(3, static_cast<int>(std::floor(2 * M_PI * r / d)));
          const double phase = 2 * M_PI * uniform(rng);
          for (int a = 0; a < n; ++a)
            {
              const double t = phase + 2 * M_PI * a / n;
              p.add({r * std::cos(t), r * std::sin(t), z + 0.25 * d * (uniform(rng) - 0.5)}, d,
                    density, 2, group + ring_of(k));
            }
        }
      return boundaries;
    }

    void check_box(const Scene &s, const RunParameters &prm, double skin)
    {
      double d_max = 0;
      for (double r : s.sim.particles.radius)
        d_max = std::max(d_max, 2 * r);
      const double range = d_max + skin;
      for (int k = 0; k < 3; ++k)
        if (s.sim.box.periodic[k] && s.sim.box.length[k] < 2 * range)
          fail(prm, "box", std::string("periodic length along ") + "xyz"[k] + " is " +
                             fmt(s.sim.box.length[k]) + " m, smaller than two diameters plus skin (" +
                             fmt(2 * range) + " m)");
    }

    void check_time_step(const Scene &s, const RunParameters &prm)
    {
      const double tc = s.sim.contact_time();
      if (tc <= 0)
        fail(prm, "Contact", "overdamped contact: no finite contact time");
      if (tc / prm.time_step < prm.min_steps_per_contact)
        fail(prm, "Integration/Time step",
             fmt(prm.time_step) + " s resolves the contact time " + fmt(tc) + " s with only " +
               fmt(tc / prm.time_step) + " steps (need at least " + fmt(prm.min_steps_per_contact) +
               ", Integration/Minimum steps per contact)");
    }

    void check_overlaps(Scene &s, const RunParameters &prm)
    {
      const auto &sim = s.sim;
      const auto &p   = sim.particles;
      const auto &nl  = sim.neighbors;
      const auto  img = sim.images();
      for (std::uint32_t i = 0; i + 1 < nl.first.size(); ++i)
        for (std::uint32_t q = nl.first[i]; q < nl.first[i + 1]; ++q)
          {
            const std::uint32_t j  = nl.partner[q];
            const double        rr = p.radius[i] + p.radius[j];
            const double        ov = rr - norm(pair_separation(p, nl, img, i, q));
            if (ov > prm.overlap_tolerance * 2 * std::min(p.radius[i], p.radius[j]))
              fail(prm, "Particles/Overlap tolerance",
                   "initial packing: spheres " + std::to_string(p.id[i]) + " and " +
                     std::to_string(p.id[j]) + " overlap by " + fmt(ov) + " m (" +
                     fmt(ov / (2 * std::min(p.radius[i], p.radius[j]))) + " diameters)");
          }
    }
  } // namespace

  Scene build_scene(const RunParameters &prm)
  {
    Scene s;
    s.type     = prm.scene;
    s.density  = prm.density;
    auto &sim  = s.sim;
    sim.contact   = prm.contact;
    sim.time_step = prm.time_step;
    sim.gravity   = prm.gravity;
    std::mt19937_64 rng(prm.random_seed);
    const double    d_large = prm.sizes == SizeDistribution::mono ? prm.small_diameter : prm.large_diameter;
    double          skin    = prm.skin * d_large;

    if (prm.sizes != SizeDistribution::mono && prm.large_diameter < prm.small_diameter)
      fail(prm, "Particles/Large diameter", "must not be smaller than Small diameter");
    if (prm.sizes != SizeDistribution::mono && prm.large_diameter > prm.small_diameter)
      s.large_radius = 0.25 * (prm.small_diameter + prm.large_diameter);

    switch (prm.scene)
      {
        case SceneType::simple_shear:
          {
            const auto d = make_diameters(prm, rng);
            s.mean_diameter = mean(d);
            Box &box        = sim.box;
            box.periodic    = {{true, true, true}};
            box.lees_edwards = true;
            box.length.x    = prm.box_x_diameters * s.mean_diameter;
            box.length.z    = prm.box_z_diameters * s.mean_diameter;
            box.length.y    = solid_volume(d) / (prm.initial_solid_fraction * box.length.x * box.length.z);
            {
              // The Lees-Edwards neighbour grid needs three cells (largest
              // diameter + skin) along y: an error if the initial box is
              // already lower, a warning if it will be once the servo has
              // compacted it (sheared, it stays looser than random close
              // packing, 0.64).
              const double phi_rcp  = 0.64;
              const double h_packed = solid_volume(d) / (phi_rcp * box.length.x * box.length.z);
              const double stencil  = 3 * (d_large + skin);
              const std::string what =
                std::to_string(prm.n_particles) + " spheres fill the " + fmt(box.length.x) + " x " +
                fmt(box.length.z) + " m box only ";
              const std::string need = "; the Lees-Edwards neighbour stencil needs " + fmt(stencil) +
                                       " m (3 x (largest diameter + skin)): use more spheres or "
                                       "shorter Simple shear/Box length x, z";
              if (box.length.y < stencil)
                fail(prm, "Particles/Number of particles",
                     what + fmt(box.length.y) + " m high at the initial solid fraction" + need);
              if (h_packed < stencil)
                core::warn(prm.prm_file, "Particles/Number of particles",
                           what + fmt(h_packed) + " m high at solid fraction 0.64" + need +
                             " (a long run stops with 'Lees-Edwards box too small')");
            }
            const double rate = prm.impose_inertial_number ?
                                  prm.inertial_number * std::sqrt(prm.pressure / prm.density) / s.mean_diameter :
                                  prm.shear_rate;
            box.shear_rate = rate;
            // Stratified along the gradient: sphere q (largest first) lies
            // in layer q mod n_layers, layers about one large diameter
            // thick in the compacted box, so every layer starts with its
            // share of each size. A random composition along y would persist
            // (mixing across the box takes thousands of strain units) and
            // make the shear rate differ between layers.
            const double compact_height = box.length.y * prm.initial_solid_fraction / 0.6;
            const auto   n_layers = static_cast<std::size_t>(
              std::max(1.0, std::floor(compact_height / d_large)));
            insert_randomly(sim.particles, box, d, prm.density,
                            [&](double, std::size_t q) {
                              const double layer = static_cast<double>(q % n_layers);
                              return Vec3{box.length.x * uniform(rng),
                                          box.length.y * (layer + uniform(rng)) / n_layers,
                                          box.length.z * uniform(rng)};
                            },
                            prm);
            // Start from the affine shear profile.
            for (std::size_t i = 0; i < sim.particles.size(); ++i)
              sim.particles.velocity[i].x = rate * (sim.particles.position[i].y - 0.5 * box.length.y);
            sim.servo.active                  = true;
            sim.servo.mean_pressure           = prm.servo_mean_pressure;
            sim.servo.control.target_pressure = prm.pressure;
            sim.servo.control.gain_rate =
              prm.servo_gain * s.mean_diameter / (prm.contact.normal_stiffness * prm.time_step);
            sim.servo.control.max_rate = prm.servo_max_rate * rate;
            s.geometry = {false, 1, 0, 0, 0, rate};
            s.bin_span = box.length.x * box.length.z;
            break;
          }
        case SceneType::plane_shear_gravity:
          {
            const auto d = make_diameters(prm, rng);
            s.mean_diameter = mean(d);
            const double dw = prm.small_diameter;
            Box &box        = sim.box;
            box.periodic    = {{true, false, true}};
            box.length.x    = prm.plane_x_diameters * s.mean_diameter;
            box.length.z    = prm.plane_z_diameters * s.mean_diameter;
            const double fill = solid_volume(d) / (prm.initial_solid_fraction * box.length.x * box.length.z);
            box.length.y      = fill + 2 * dw;
            sim.walls.resize(2);
            s.bottom_wall = 0;
            s.top_wall    = 1;
            add_rough_plane(sim.particles, box, 0.0, dw, prm.density, 0, rng);
            add_rough_plane(sim.particles, box, fill + 1.5 * dw, dw, prm.density, 1, rng);
            WallGroup &top      = sim.walls[1];
            top.velocity        = {prm.plate_velocity, 0, 0};
            top.load_controlled = true;
            top.target_pressure = prm.pressure;
            top.load_area       = box.length.x * box.length.z;
            // Pressure-driven motion has the velocity scale sqrt(P/rho_p)
            // (I = 1 over one diameter): bound the compaction speed by it.
            top.max_speed = std::sqrt(prm.pressure / prm.density);
            insert_randomly(sim.particles, box, d, prm.density,
                            [&](double r, std::size_t) {
                              return Vec3{box.length.x * uniform(rng),
                                          0.5 * dw + r + (fill + 0.5 * dw - 2 * r) * uniform(rng),
                                          box.length.z * uniform(rng)};
                            },
                            prm);
            s.geometry = {false, 1, 0, 0, 0};
            s.bin_span = box.length.x * box.length.z;
            break;
          }
        case SceneType::annular:
          {
            const auto d = make_diameters(prm, rng);
            s.mean_diameter = mean(d);
            const double dw = prm.small_diameter;
            if (prm.outer_radius <= prm.inner_radius + 4 * d_large)
              fail(prm, "Annular/Outer radius", "must exceed Inner radius by at least four diameters");
            // Height from the number of spheres at a final packing of 0.6
            // between the walls.
            const double r_in = prm.inner_radius + 0.5 * dw, r_out = prm.outer_radius - 0.5 * dw;
            const double H    = solid_volume(d) / (0.6 * M_PI * (r_out * r_out - r_in * r_in));
            Box &box          = sim.box;
            box.periodic      = {{false, false, true}};
            box.lo            = {-prm.outer_radius, -prm.outer_radius, 0};
            box.length        = {2 * prm.outer_radius, 2 * prm.outer_radius, H};
            // Start loose: the outer wall is further out and its servo
            // compacts the packing.
            const double r_start =
              std::sqrt(r_in * r_in + solid_volume(d) / (prm.initial_solid_fraction * M_PI * H));
            const double R_start = r_start + 0.5 * dw;
            sim.walls.resize(2);
            s.inner_wall = 0;
            s.outer_wall = 1;
            add_cylinder(sim.particles, box, prm.inner_radius, dw, prm.density, 0);
            add_cylinder(sim.particles, box, R_start, dw, prm.density, 1);
            sim.walls[0].motion           = WallGroup::Motion::rotating;
            sim.walls[0].angular_velocity = prm.inner_angular_velocity;
            sim.walls[0].radius           = prm.inner_radius;
            WallGroup &outer              = sim.walls[1];
            outer.motion                  = WallGroup::Motion::radial_servo;
            outer.radius                  = R_start;
            outer.height                  = H;
            outer.servo.target_pressure   = prm.pressure;
            outer.servo.gain_rate = prm.servo_gain * s.mean_diameter / (prm.contact.normal_stiffness * prm.time_step);
            outer.servo.max_rate  = prm.servo_max_rate * prm.inner_angular_velocity;
            s.outer_radius_final  = prm.outer_wall_servo ? 0 : prm.outer_radius;
            if (H < 2 * (d_large + skin))
              fail(prm, "Particles/Number of particles",
                   "annular cell height " + fmt(H) + " m (from the number of spheres) is smaller "
                   "than two diameters plus skin");
            box.length.x = box.length.y = 2 * R_start + 2 * dw;
            box.lo.x = box.lo.y = -R_start - dw;
            insert_randomly(sim.particles, box, d, prm.density,
                            [&](double r, std::size_t) {
                              const double a = prm.inner_radius + 0.5 * dw + r, b = R_start - 0.5 * dw - r;
                              const double rr = std::sqrt(a * a + (b * b - a * a) * uniform(rng));
                              const double t  = 2 * M_PI * uniform(rng);
                              return Vec3{rr * std::cos(t), rr * std::sin(t), H * uniform(rng)};
                            },
                            prm);
            s.geometry = {true, 1, 0, 0, 0};
            s.bin_span = H;
            break;
          }
        case SceneType::annular_bottom:
          {
            // The thesis cell (Fig. 4.1): grains between stationary rough
            // cylinders (sphere centres at Inner and Outer radius) on a rough
            // bottom plate rotating at Omega, under a rough top plate that
            // carries the confining pressure. Wall spheres of diameter d_S.
            const auto d = make_diameters(prm, rng);
            s.mean_diameter = mean(d);
            const double dw = prm.small_diameter;
            const double R_in = prm.inner_radius, R_out = prm.outer_radius;
            if (R_out <= R_in + 4 * d_large)
              fail(prm, "Annular/Outer radius", "must exceed Inner radius by at least four diameters");
            // Grains between the cylinder surfaces a and b; fill height at
            // solid fraction 0.6, and the loose start at the initial one.
            const double a = R_in + 0.5 * dw, b = R_out - 0.5 * dw;
            const double area    = M_PI * (b * b - a * a);
            const double H       = solid_volume(d) / (0.6 * area);
            const double H_start = solid_volume(d) / (prm.initial_solid_fraction * area);
            if (H < 2 * (d_large + skin))
              fail(prm, "Particles/Number of particles",
                   "annular-bottom fill height " + fmt(H) + " m (from the number of spheres) is "
                   "smaller than two diameters plus skin");
            // Bottom plate centres at z = 0 (jitter +- d_w/8), grains from
            // z_floor, top plate centres at z_top.
            const double z_floor = 0.5 * dw + 0.125 * dw;
            const double z_top   = z_floor + H_start + 0.625 * dw;
            Box &box      = sim.box;
            box.periodic  = {{false, false, false}};
            box.lo        = {-R_out - dw, -R_out - dw, -dw};
            box.length    = {2 * R_out + 2 * dw, 2 * R_out + 2 * dw, z_top + 3 * dw};
            const int n_rings = static_cast<int>(prm.top_plate_rings);
            const int n_rows  = static_cast<int>(std::floor((R_out - R_in - 2 * dw) / dw)) + 1;
            if (n_rings > n_rows)
              fail(prm, "Annular/Top plate rings",
                   std::to_string(n_rings) + " rings, but the top plate has only " +
                     std::to_string(n_rows) + " rows of spheres");
            sim.walls.resize(3 + static_cast<std::size_t>(n_rings));
            s.inner_wall  = 0;
            s.outer_wall  = 1;
            s.bottom_wall = 2;
            s.top_wall    = 3;
            s.n_top_rings = n_rings;
            s.wall_normal_axis.assign(sim.walls.size(), 2);
            s.wall_normal_axis[0] = s.wall_normal_axis[1] = 1;
            add_cylinder(sim.particles, box, R_in, dw, prm.density, 0);
            add_cylinder(sim.particles, box, R_out, dw, prm.density, 1);
            add_rough_disc(sim.particles, R_in + dw, R_out - dw, 0.0, dw, prm.density, 2, rng);
            const auto meet =
              add_rough_disc(sim.particles, R_in + dw, R_out - dw, z_top, dw, prm.density, 3, rng, n_rings);
            // The part of the annulus (between the cylinder surfaces a, b)
            // each ring presses on.
            s.top_ring_radii = {a};
            s.top_ring_radii.insert(s.top_ring_radii.end(), meet.begin(), meet.end());
            s.top_ring_radii.push_back(b);
            sim.walls[0].radius = R_in;
            sim.walls[1].radius = R_out;
            if (prm.inner_cylinder_with_bottom)
              {
                sim.walls[0].motion           = WallGroup::Motion::rotating;
                sim.walls[0].angular_velocity = prm.bottom_angular_velocity;
              }
            WallGroup &bottom       = sim.walls[2];
            bottom.motion           = WallGroup::Motion::rotating;
            bottom.angular_velocity = prm.bottom_angular_velocity;
            for (int k = 0; k < n_rings; ++k)
              {
                WallGroup &top      = sim.walls[3 + static_cast<std::size_t>(k)];
                const double r0 = s.top_ring_radii[k], r1 = s.top_ring_radii[k + 1];
                top.load_controlled = true;
                top.load_axis       = 2;
                top.target_pressure = prm.pressure;
                top.load_area       = n_rings == 1 ? area : M_PI * (r1 * r1 - r0 * r0);
                top.max_speed       = std::sqrt(prm.pressure / prm.density);
              }
            for (int k = 0; k + 1 < n_rings; ++k)
              sim.load_links.emplace_back(3 + k, 4 + k);
            sim.load_link_play = prm.top_ring_play * dw;
            sim.set_load_link_reference();
            insert_randomly(sim.particles, box, d, prm.density,
                            [&](double r, std::size_t) {
                              const double lo = a + r, hi = b - r;
                              const double rr = std::sqrt(lo * lo + (hi * hi - lo * lo) * uniform(rng));
                              const double t  = 2 * M_PI * uniform(rng);
                              return Vec3{rr * std::cos(t), rr * std::sin(t),
                                          z_floor + r + (z_top - 0.625 * dw - z_floor - 2 * r) * uniform(rng)};
                            },
                            prm);
            s.geometry          = {true, 1, 0, 0, 0};
            s.geometry.n_z_bins = prm.n_z_bins;
            s.bin_span          = H;
            s.fill_height       = H;
            break;
          }
        case SceneType::lammps_data:
          {
            read_lammps_data(prm.data_file, sim.particles, sim.box, prm.frozen_type);
            sim.box.periodic = prm.periodic;
            if (sim.particles.size() == 0)
              fail(prm, "LAMMPS/Data file", "no atoms");
            bool any_frozen = false;
            double d_sum = 0, n_free = 0, r_max = 0;
            for (std::size_t i = 0; i < sim.particles.size(); ++i)
              {
                any_frozen |= !sim.particles.is_free(i);
                r_max = std::max(r_max, sim.particles.radius[i]);
                if (sim.particles.is_free(i))
                  {
                    d_sum += 2 * sim.particles.radius[i];
                    n_free += 1;
                  }
              }
            if (any_frozen)
              sim.walls.resize(1);
            s.mean_diameter = n_free > 0 ? d_sum / n_free : 2 * r_max;
            skin            = prm.skin * 2 * r_max;
            s.geometry      = {false, prm.gradient_axis, prm.flow_axis, 0, 0};
            const int g     = prm.gradient_axis;
            s.fixed_lo      = sim.box.lo[g];
            s.fixed_hi      = sim.box.lo[g] + sim.box.length[g];
            s.bin_span      = sim.box.volume() / sim.box.length[g];
            break;
          }
        case SceneType::lammps_dump:
          fail(prm, "Scene", "lammps-dump is coarse-grained frame by frame, not built as a scene");
      }

    check_box(s, prm, skin);
    check_time_step(s, prm);
    sim.initialize(skin);
    check_overlaps(s, prm);
    return s;
  }

  std::pair<double, double> profile_bounds(const Scene &s)
  {
    const auto &sim = s.sim;
    switch (s.type)
      {
        case SceneType::simple_shear:
          return {sim.box.lo.y, sim.box.lo.y + sim.box.length.y};
        case SceneType::plane_shear_gravity:
          {
            // Between the surfaces of the two rough walls: the mean centre
            // height of each wall's spheres plus (bottom) or minus (top)
            // their mean radius. From the centres, the end bins would hold
            // the walls' own interstices, which grains barely enter, and
            // report half the solid fraction of the packing.
            double y[2] = {0, 0}, r[2] = {0, 0}, n[2] = {0, 0};
            for (std::size_t i = 0; i < sim.particles.size(); ++i)
              {
                const int g = sim.particles.wall_group[i];
                if (g >= 0)
                  {
                    y[g] += sim.particles.position[i].y;
                    r[g] += sim.particles.radius[i];
                    n[g] += 1;
                  }
              }
            return {(y[0] + r[0]) / n[0], (y[1] - r[1]) / n[1]};
          }
        case SceneType::annular:
        case SceneType::annular_bottom:
          {
            // Between the cylinders' surfaces (centre radius plus or minus
            // the wall spheres' radius), as above.
            double r[2] = {0, 0}, n[2] = {0, 0};
            for (std::size_t i = 0; i < sim.particles.size(); ++i)
              {
                const int g = sim.particles.wall_group[i];
                if (g == 0 || g == 1)
                  {
                    r[g] += sim.particles.radius[i];
                    n[g] += 1;
                  }
              }
            return {sim.walls[0].radius + r[0] / n[0], sim.walls[1].radius - r[1] / n[1]};
          }
        default:
          return {s.fixed_lo, s.fixed_hi};
      }
  }

  bool is_top_wall(const Scene &s, int group)
  {
    return s.top_wall >= 0 && group >= s.top_wall && group < s.top_wall + s.n_top_rings;
  }

  std::pair<double, double> plate_span(const Scene &s, int group)
  {
    if (s.top_ring_radii.size() > 2 && is_top_wall(s, group))
      {
        const auto k = static_cast<std::size_t>(group - s.top_wall);
        return {s.top_ring_radii[k], s.top_ring_radii[k + 1]};
      }
    return profile_bounds(s);
  }

  std::pair<double, double> profile_z_bounds(const Scene &s)
  {
    if (s.type != SceneType::annular_bottom)
      return {0, 0};
    // Bottom plate surface: mean centre height plus mean radius of its
    // spheres; top plate: minus.
    double z[2] = {0, 0}, r[2] = {0, 0}, n[2] = {0, 0};
    const auto &p = s.sim.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int g = p.wall_group[i];
        if (g == s.bottom_wall || is_top_wall(s, g))
          {
            const int k = g == s.bottom_wall ? 0 : 1;
            z[k] += p.position[i].z;
            r[k] += p.radius[i];
            n[k] += 1;
          }
      }
    return {(z[0] + r[0]) / n[0], (z[1] - r[1]) / n[1]};
  }

  double scene_shear_rate(const Scene &s)
  {
    const auto [lo, hi] = profile_bounds(s);
    switch (s.type)
      {
        case SceneType::simple_shear:
          return s.sim.box.shear_rate;
        case SceneType::plane_shear_gravity:
          return s.sim.walls[1].velocity.x / (hi - lo);
        case SceneType::annular:
          return s.sim.walls[0].angular_velocity * lo / (hi - lo);
        case SceneType::annular_bottom:
          // The bottom plate's speed at mid-gap over the fill height.
          return s.sim.walls[s.bottom_wall].angular_velocity * 0.5 * (lo + hi) / s.fill_height;
        default:
          return 0;
      }
  }

  double scene_strain(const Scene &s)
  {
    switch (s.type)
      {
        case SceneType::simple_shear:
          return s.sim.strain;
        case SceneType::plane_shear_gravity:
        case SceneType::annular:
        case SceneType::annular_bottom:
          return scene_shear_rate(s) * s.sim.time;
        default:
          return 0;
      }
  }

  void update_scene_controls(Scene &s)
  {
    if (s.type == SceneType::annular && s.outer_radius_final > 0)
      {
        WallGroup &outer = s.sim.walls[1];
        if (outer.motion == WallGroup::Motion::radial_servo && outer.radius <= s.outer_radius_final)
          {
            outer.motion   = WallGroup::Motion::translating;
            outer.velocity = Vec3();
          }
      }
  }
} // namespace granulo::dem
