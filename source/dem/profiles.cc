// Coarse-grained profiles: binning, stresses and block error bars.

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/dem/profiles.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <functional>
#include <limits>
#include <stdexcept>

namespace granulo::dem
{
  void BinSums::add(const BinSums &o)
  {
    samples += o.samples;
    lo += o.lo;
    hi += o.hi;
    z_lo += o.z_lo;
    z_hi += o.z_hi;
    bin_volume += o.bin_volume;
    solid_volume += o.solid_volume;
    mass += o.mass;
    solid_volume_large += o.solid_volume_large;
    mass_large += o.mass_large;
    for (int a = 0; a < 3; ++a)
      {
        momentum[a] += o.momentum[a];
        momentum_large[a] += o.momentum_large[a];
        for (int b = 0; b < 3; ++b)
          {
            mvv[a][b] += o.mvv[a][b];
            contact[a][b] += o.contact[a][b];
          }
        for (int c = 0; c < 2; ++c)
          mv_delta[a][c] += o.mv_delta[a][c];
      }
    for (int c = 0; c < 2; ++c)
      {
        m_delta[c] += o.m_delta[c];
        for (int e = 0; e < 2; ++e)
          m_delta2[c][e] += o.m_delta2[c][e];
      }
  }

  void kinetic_stress(const BinSums &s, double kinetic[3][3])
  {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        kinetic[a][b] = 0;
    if (s.mass <= 0)
      return;
    const double M = s.mass;
    double       C[3][2], D[2][2];
    for (int c = 0; c < 2; ++c)
      {
        for (int a = 0; a < 3; ++a)
          C[a][c] = s.mv_delta[a][c] - s.momentum[a] * s.m_delta[c] / M;
        for (int e = 0; e < 2; ++e)
          D[c][e] = s.m_delta2[c][e] - s.m_delta[c] * s.m_delta[e] / M;
      }
    // D^-1 of the coordinates that vary in the bin (a 1D bin has none
    // along the second; a bin with one sphere position has none at all).
    double       Dinv[2][2] = {};
    const double tiny       = 1e-12 * (std::abs(D[0][0]) + std::abs(D[1][1]));
    const double det        = D[0][0] * D[1][1] - D[0][1] * D[1][0];
    if (D[1][1] <= tiny && D[0][0] > tiny)
      Dinv[0][0] = 1 / D[0][0];
    else if (D[0][0] <= tiny && D[1][1] > tiny)
      Dinv[1][1] = 1 / D[1][1];
    else if (D[0][0] > tiny && D[1][1] > tiny && det > 1e-9 * D[0][0] * D[1][1])
      {
        Dinv[0][0] = D[1][1] / det;
        Dinv[1][1] = D[0][0] / det;
        Dinv[0][1] = Dinv[1][0] = -D[0][1] / det;
      }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        {
          double fit = 0;
          for (int c = 0; c < 2; ++c)
            for (int e = 0; e < 2; ++e)
              fit += C[a][c] * Dinv[c][e] * C[b][e];
          kinetic[a][b] = s.mvv[a][b] - s.momentum[a] * s.momentum[b] / M - fit;
        }
  }

  void WallSums::add(const WallSums &o)
  {
    samples += o.samples;
    surface += o.surface;
    area += o.area;
    arm += o.arm;
    normal_force += o.normal_force;
    flow_force += o.flow_force;
    torque += o.torque;
    grains += o.grains;
    grain_mass += o.grain_mass;
    grain_momentum += o.grain_momentum;
    wall_momentum += o.wall_momentum;
  }

  namespace
  {
    /// Local orthonormal basis (flow, gradient, neutral) at point x.
    struct Basis
    {
      Vec3 e[3];
      Vec3 to_local(const Vec3 &v) const { return {dot(v, e[0]), dot(v, e[1]), dot(v, e[2])}; }
    };

    Vec3 unit(int axis)
    {
      Vec3 e;
      e[axis] = 1;
      return e;
    }

    Basis basis_at(const ProfileGeometry &g, const Vec3 &x, double &coordinate)
    {
      Basis b;
      if (g.cylindrical)
        {
          const double rx = x.x - g.axis_x, ry = x.y - g.axis_y;
          const double r  = std::sqrt(rx * rx + ry * ry);
          coordinate      = r;
          const double inv = r > 0 ? 1.0 / r : 0.0;
          b.e[1]          = {rx * inv, ry * inv, 0};
          b.e[0]          = {-ry * inv, rx * inv, 0};
          b.e[2]          = {0, 0, 1};
        }
      else
        {
          coordinate = x[g.gradient_axis];
          b.e[0]     = unit(g.flow_axis);
          b.e[1]     = unit(g.gradient_axis);
          b.e[2]     = unit(3 - g.flow_axis - g.gradient_axis);
        }
      return b;
    }

    const char *axis_name(int a) { return a == 0 ? "x" : (a == 1 ? "y" : "z"); }
  } // namespace

  std::vector<BinSums> sample_bins(const Scene &scene, unsigned int n_bins,
                                   double lo, double hi)
  {
    const Simulation      &sim = scene.sim;
    const Particles       &p   = sim.particles;
    const ProfileGeometry &g   = scene.geometry;
    const unsigned int     n_z = g.cylindrical ? std::max(1u, g.n_z_bins) : 1u;
    const bool             grid = n_z > 1;
    std::vector<BinSums>   bins(static_cast<std::size_t>(n_bins) * n_z);
    const double           width = (hi - lo) / n_bins;
    // The plates' surfaces of the bottom-driven annulus (also without a
    // grid: the bins then span the height between them).
    const bool plates = !scene.wall_normal_axis.empty();
    const auto [z_lo, z_hi] =
      grid || plates ? profile_z_bounds(scene) : std::pair<double, double>{0, 0};
    const double           z_width = (z_hi - z_lo) / n_z;
    for (unsigned int kz = 0; kz < n_z; ++kz)
      for (unsigned int k = 0; k < n_bins; ++k)
        {
          auto &b   = bins[kz * n_bins + k];
          b.samples = 1;
          b.lo      = lo + k * width;
          b.hi      = lo + (k + 1) * width;
          b.z_lo    = z_lo + kz * z_width;
          b.z_hi    = z_lo + (kz + 1) * z_width;
          const double span = grid ? z_width : scene.bin_span;
          b.bin_volume = g.cylindrical ? M_PI * (b.hi * b.hi - b.lo * b.lo) * span :
                                         width * span;
        }
    // Layer of a height z (grids only), the end layers taking what lies
    // between a plate's sphere centres and its surface.
    auto layer_of = [&](double z) -> int {
      return grid ? std::clamp(static_cast<int>(std::floor((z - z_lo) / z_width)), 0,
                               static_cast<int>(n_z) - 1) :
                    0;
    };
    // Periodic gradient direction (Lees–Edwards): fold into the box.
    const bool   fold   = !g.cylindrical && sim.box.periodic[g.gradient_axis];
    const double period = sim.box.length[g.gradient_axis];
    auto bin_of = [&](double c) -> int {
      if (fold)
        c = lo + (c - lo) - std::floor((c - lo) / period) * period;
      const int k = static_cast<int>(std::floor((c - lo) / width));
      if (!fold)
        // Bounded by walls: the bins run between the wall surfaces, and a
        // grain centre or contact point between a wall's sphere centres
        // and its surface belongs to the end bin.
        return std::clamp(k, 0, static_cast<int>(n_bins) - 1);
      return (k >= 0 && k < static_cast<int>(n_bins)) ? k : -1;
    };
    // Lees–Edwards: a sphere that has left the box by less than the skin
    // (wrapped only at list builds) is counted in its image inside the
    // box, whose flow velocity differs by -n_periods * rate * L.
    auto periods_out = [&](double c) { return fold ? std::floor((c - lo) / period) : 0.0; };
    const double image_velocity = g.lees_edwards_rate * period;

    // Volume of a sphere (centre coordinate c, radius r) in each bin it
    // overlaps, by slicing it with the bin faces (planes; cylinders are
    // taken as planes at the centre's radius, exact to O((r/R)^2)).
    auto spread_volume = [&](double c, double z, double r, auto &&add) {
      auto below = [r](double u) { // volume below centre offset u
        u = std::clamp(u, -r, r);
        return M_PI * (r * r * (u + r) - (u * u * u + r * r * r) / 3);
      };
      // Fractions of the sphere in the z layers it overlaps (one layer of
      // fraction 1 without a grid).
      int    layer_first = 0, n_layers = 1;
      double layer_fraction[16] = {1};
      if (grid)
        {
          const double whole = 4.0 / 3.0 * M_PI * r * r * r;
          const int    l0    = static_cast<int>(std::floor((z - r - z_lo) / z_width));
          const int    l1    = static_cast<int>(std::floor((z + r - z_lo) / z_width));
          layer_first = l0;
          n_layers    = std::min(16, l1 - l0 + 1);
          for (int l = 0; l < n_layers; ++l)
            layer_fraction[l] =
              (below(z_lo + (l0 + l + 1) * z_width - z) - below(z_lo + (l0 + l) * z_width - z)) / whole;
        }
      const int k0 = static_cast<int>(std::floor((c - r - lo) / width));
      const int k1 = static_cast<int>(std::floor((c + r - lo) / width));
      for (int k = k0; k <= k1; ++k)
        {
          const double part = below(lo + (k + 1) * width - c) - below(lo + k * width - c);
          int          kk   = k;
          if (fold)
            kk = ((k % static_cast<int>(n_bins)) + static_cast<int>(n_bins)) % static_cast<int>(n_bins);
          if (kk < 0 || kk >= static_cast<int>(n_bins) || part <= 0)
            continue;
          for (int l = 0; l < n_layers; ++l)
            {
              const int kz = layer_first + l;
              if (kz >= 0 && kz < static_cast<int>(n_z) && layer_fraction[l] > 0)
                add(bins[static_cast<std::size_t>(kz) * n_bins + kk], part * layer_fraction[l]);
            }
        }
    };
    if (fold && std::abs(period - (hi - lo)) > 1e-9 * period)
      throw std::logic_error("sample_bins: a periodic gradient needs bins spanning the period");

    for (std::size_t i = 0; i < p.size(); ++i)
      {
        double       c;
        const Basis  basis = basis_at(g, p.position[i], c);
        const double r     = p.radius[i];
        if (!p.is_free(i))
          {
            // Glued wall spheres: their volume is not available to the
            // grains, nor part of the volume over which stresses average.
            spread_volume(c, p.position[i].z, r, [](BinSums &b, double part) { b.bin_volume -= part; });
            continue;
          }
        const bool large = r > scene.large_radius;
        spread_volume(c, p.position[i].z, r, [large](BinSums &b, double part) {
          b.solid_volume += part;
          if (large)
            b.solid_volume_large += part;
        });
        const int k = bin_of(c);
        if (k < 0)
          continue;
        const int    kz = layer_of(p.position[i].z);
        auto        &b = bins[static_cast<std::size_t>(kz) * n_bins + k];
        const double n_out = periods_out(c);
        Vec3         v     = basis.to_local(p.velocity[i]);
        v[0] -= n_out * image_velocity;
        const double m     = p.mass[i];
        const double delta[2] = {c - n_out * period - lo - (k + 0.5) * width,
                                 grid ? p.position[i].z - z_lo - (kz + 0.5) * z_width : 0.0};
        b.mass += m;
        if (large)
          b.mass_large += m;
        for (int e = 0; e < 2; ++e)
          {
            b.m_delta[e] += m * delta[e];
            for (int f = 0; f < 2; ++f)
              b.m_delta2[e][f] += m * delta[e] * delta[f];
          }
        for (int a = 0; a < 3; ++a)
          {
            b.momentum[a] += m * v[a];
            if (large)
              b.momentum_large[a] += m * v[a];
            for (int e = 0; e < 3; ++e)
              b.mvv[a][e] += m * v[a] * v[e];
            for (int e = 0; e < 2; ++e)
              b.mv_delta[a][e] += m * v[a] * delta[e];
          }
      }

    // Fraction of a contact's branch vector (centre to centre) inside the
    // bins: along the gradient between lo and hi (walled scenes; the bins
    // start at the walls' surfaces) times, for the plates of the
    // bottom-driven annulus, along z between their surfaces. The box-kernel
    // coarse graining: a contact adds f (x) d times the fraction of d inside
    // the region. A contact between a grain and a wall sphere thus counts
    // from the wall surface to the grain's centre only (the rest lies in the
    // wall); counted whole it raised the end bins' normal stress by about the
    // wall's normal stress times its sphere radius over the bin width
    // (+17 % in 6 mm bins, +60-70 % in 1.8 mm bins). Grains whose centres
    // sit between a wall's sphere centres and its surface count likewise.
    auto clipped = [](double a, double b, double lower, double upper) {
      const double lo_ab = std::min(a, b), hi_ab = std::max(a, b);
      if (hi_ab <= lo_ab)
        return lo_ab >= lower && lo_ab <= upper ? 1.0 : 0.0;
      return std::max(0.0, std::min(hi_ab, upper) - std::max(lo_ab, lower)) / (hi_ab - lo_ab);
    };
    auto inside_fraction = [&](std::uint32_t i, std::uint32_t j) {
      double ci, cj;
      basis_at(g, p.position[i], ci);
      basis_at(g, p.position[j], cj);
      double w = clipped(ci, cj, lo, hi);
      if (plates)
        w *= clipped(p.position[i].z, p.position[j].z, z_lo, z_hi);
      return w;
    };

    // Contact stress of one contact at its contact point, with the part of
    // its branch vector inside the bins.
    auto add_contact = [&](std::uint32_t i, std::uint32_t j, const Vec3 &f, const Vec3 &d) {
      const double ri = p.radius[i], rj = p.radius[j];
      const Vec3   xc = p.position[i] - d * (ri / (ri + rj));
      double       c;
      const Basis  basis = basis_at(g, xc, c);
      const int    k     = bin_of(c);
      if (k < 0)
        return;
      const double weight = fold ? 1.0 : inside_fraction(i, j);
      auto      &b  = bins[static_cast<std::size_t>(layer_of(xc.z)) * n_bins + k];
      const Vec3 fl = basis.to_local(f), dl = basis.to_local(d);
      for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e)
          b.contact[a][e] += weight * fl[a] * dl[e];
    };
    if (scene.has_dump_contacts)
      {
        for (const auto &cnt : scene.dump_contacts)
          {
            Vec3 d = p.position[cnt.i] - p.position[cnt.j];
            for (int a = 0; a < 3; ++a)
              if (sim.box.periodic[a])
                d[a] -= std::nearbyint(d[a] / sim.box.length[a]) * sim.box.length[a];
            add_contact(cnt.i, cnt.j, cnt.force_on_i, d);
          }
        return bins;
      }
    if (scene.atom_stress)
      {
        // LAMMPS stress/atom is minus stress times volume (virial part with
        // 'NULL virial'); rotate it into the local basis.
        const auto &st = *scene.atom_stress;
        for (std::size_t i = 0; i < p.size(); ++i)
          {
            double      c;
            const Basis basis = basis_at(g, p.position[i], c);
            const int   k     = bin_of(c) + static_cast<int>(n_bins) * layer_of(p.position[i].z);
            if (k < 0)
              continue;
            const double s[3][3] = {{st[i][0], st[i][3], st[i][4]},
                                    {st[i][3], st[i][1], st[i][5]},
                                    {st[i][4], st[i][5], st[i][2]}};
            for (int a = 0; a < 3; ++a)
              for (int e = 0; e < 3; ++e)
                {
                  double v = 0;
                  for (int m = 0; m < 3; ++m)
                    for (int n = 0; n < 3; ++n)
                      v += basis.e[a][m] * s[m][n] * basis.e[e][n];
                  bins[k].contact[a][e] -= v;
                }
          }
        return bins;
      }
    const ImageTable images = sim.images();
    const auto      &nl     = sim.neighbors;
    for (std::uint32_t i = 0; i + 1 < nl.first.size(); ++i)
      for (std::uint32_t q = nl.first[i]; q < nl.first[i + 1]; ++q)
        {
          if (!sim.in_contact(q))
            continue;
          add_contact(i, nl.partner[q], sim.pair_force_on_i(q),
                      pair_separation(p, nl, images, i, q));
        }
    return bins;
  }

  StressMeasures stress_measures(const double stress[3][3], bool two_dimensional)
  {
    double s[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        s[a][b] = 0.5 * (stress[a][b] + stress[b][a]);
    StressMeasures m;
    m.P   = (s[0][0] + s[1][1] + s[2][2]) / 3;
    m.tau = two_dimensional ? std::hypot(s[0][1], s[0][2]) : std::abs(s[0][1]);
    m.mu  = m.tau / m.P;
    double dev2 = 0; // sigma':sigma'
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        {
          const double d = s[a][b] - (a == b ? m.P : 0.0);
          dev2 += d * d;
        }
    m.tau_bar   = std::sqrt(0.5 * dev2);
    m.mu_normal = m.tau / s[1][1];
    m.N_1       = s[0][0] - s[1][1];
    m.N_2       = s[1][1] - s[2][2];
    return m;
  }

  std::vector<WallSums> sample_walls(const Scene &scene)
  {
    const Simulation      &sim = scene.sim;
    const Particles       &p   = sim.particles;
    const ProfileGeometry &g   = scene.geometry;
    const std::size_t      n_walls = sim.walls.size();
    std::vector<WallSums>  out(n_walls);
    const auto            &nl = sim.neighbors;
    if (n_walls == 0 || nl.first.size() != p.size() + 1)
      return out;
    // Mean centre position (along the wall's normal axis: the gradient, or
    // z for the plates of the bottom-driven annulus), sphere radius and
    // the grains' side of each wall: the walls' own spheres.
    std::vector<double> centre(n_walls, 0), radius(n_walls, 0), count(n_walls, 0);
    auto axis_of = [&](std::size_t w) {
      return w < scene.wall_normal_axis.size() ? scene.wall_normal_axis[w] : 1;
    };
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.is_free(i))
        {
          const auto w = static_cast<std::size_t>(p.wall_group[i]);
          double     c;
          const Basis basis = basis_at(g, p.position[i], c);
          const Vec3  f     = basis.to_local(p.force[i]);
          const int   axis  = axis_of(w);
          centre[w] += axis == 1 ? c : p.position[i].z;
          radius[w] += p.radius[i];
          count[w] += 1;
          out[w].flow_force += f[0];
          out[w].normal_force += f[axis]; // along +axis, signed below
          if (g.cylindrical)
            {
              const Vec3 rel{p.position[i].x - g.axis_x, p.position[i].y - g.axis_y, 0};
              out[w].torque += rel.x * p.force[i].y - rel.y * p.force[i].x + p.torque[i].z;
            }
        }
    // Middle of the walls along each normal axis (the mean of their
    // sphere centres).
    double mid[3] = {0, 0, 0}, n_all[3] = {0, 0, 0};
    for (std::size_t w = 0; w < n_walls; ++w)
      {
        mid[axis_of(w)] += centre[w];
        n_all[axis_of(w)] += count[w];
      }
    for (int a = 0; a < 3; ++a)
      mid[a] = n_all[a] > 0 ? mid[a] / n_all[a] : 0;
    // The grains' extent between the walls along r and z (bottom-driven
    // annulus: the cylinders' area is over the grains' height, the plates'
    // between the cylinders).
    const bool plates = !scene.wall_normal_axis.empty();
    const auto [z_lo, z_hi] = plates ? profile_z_bounds(scene) : std::pair<double, double>{0, 0};
    for (std::size_t w = 0; w < n_walls; ++w)
      {
        auto &o = out[w];
        o.samples = 1;
        if (count[w] == 0)
          continue;
        centre[w] /= count[w];
        radius[w] /= count[w];
        // Grains lie towards the middle of the walls: the surface is one
        // sphere radius from the centres on that side, and the normal
        // pointing away from the grains is the outward one.
        const int    axis = axis_of(w);
        const double side = centre[w] <= mid[axis] ? 1.0 : -1.0;
        o.surface      = centre[w] + side * radius[w];
        o.normal_force = -side * o.normal_force;
        if (axis == 2)
          {
            const auto [r_lo, r_hi] = plate_span(scene, static_cast<int>(w));
            o.area = M_PI * (r_hi * r_hi - r_lo * r_lo);
            o.arm  = 2.0 / 3.0 * (r_hi * r_hi * r_hi - r_lo * r_lo * r_lo) / (r_hi * r_hi - r_lo * r_lo);
          }
        else
          {
            const double span = plates ? z_hi - z_lo : scene.bin_span;
            o.area = g.cylindrical ? 2 * M_PI * o.surface * span : span;
            o.arm  = g.cylindrical ? o.surface : 0;
          }
      }
    // Grains touching each wall (each grain counted once per wall).
    std::vector<std::int8_t> touches(p.size() * n_walls, 0);
    for (std::uint32_t i = 0; i + 1 < nl.first.size(); ++i)
      for (std::uint32_t q = nl.first[i]; q < nl.first[i + 1]; ++q)
        {
          if (!sim.in_contact(q))
            continue;
          const std::uint32_t j = nl.partner[q];
          if (p.is_free(i) != p.is_free(j))
            {
              const std::uint32_t grain = p.is_free(i) ? i : j;
              const int           wall  = p.is_free(i) ? p.wall_group[j] : p.wall_group[i];
              touches[grain * n_walls + static_cast<std::size_t>(wall)] = 1;
            }
        }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t w = 0; w < n_walls; ++w)
        if (touches[i * n_walls + w])
          {
            double          c;
            const Basis     basis = basis_at(g, p.position[i], c);
            const WallGroup &wall = sim.walls[w];
            double          v_wall = 0;
            if (wall.motion == WallGroup::Motion::rotating)
              v_wall = wall.angular_velocity * c;
            else if (wall.motion == WallGroup::Motion::translating)
              v_wall = basis.to_local(wall.velocity)[0];
            const double m = p.mass[i];
            auto        &o = out[w];
            o.grains += 1;
            o.grain_mass += m;
            o.grain_momentum += m * basis.to_local(p.velocity[i])[0];
            o.wall_momentum += m * v_wall;
          }
    return out;
  }

  std::vector<BinValues> evaluate_bins(const std::vector<BinSums> &sums,
                                       const ProfileGeometry     &geometry,
                                       double mean_diameter, double density)
  {
    const double           nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<BinValues> out(sums.size());
    for (std::size_t k = 0; k < sums.size(); ++k)
      {
        const BinSums &s = sums[k];
        BinValues     &o = out[k];
        o.coordinate     = 0.5 * (s.lo + s.hi) / s.samples;
        o.z              = 0.5 * (s.z_lo + s.z_hi) / s.samples;
        o.phi            = s.solid_volume / s.bin_volume;
        for (int a = 0; a < 3; ++a)
          {
            o.velocity[a]    = s.mass > 0 ? s.momentum[a] / s.mass : nan;
            o.fluctuation[a] = s.mass > 0 ? std::sqrt(std::max(0.0, s.mvv[a][a] / s.mass -
                                                                o.velocity[a] * o.velocity[a])) :
                                            nan;
          }
        o.phi_large = s.solid_volume_large / s.bin_volume;
        o.c_large   = s.solid_volume > 0 ? s.solid_volume_large / s.solid_volume : nan;
        {
          const double m_small = s.mass - s.mass_large;
          const double v_mix   = s.mass > 0 ? s.momentum[1] / s.mass : nan;
          o.w_large = s.mass_large > 0 ? s.momentum_large[1] / s.mass_large - v_mix : nan;
          o.w_small = m_small > 0 ? (s.momentum[1] - s.momentum_large[1]) / m_small - v_mix : nan;
        }
        double kinetic[3][3];
        kinetic_stress(s, kinetic);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            o.stress[a][b] = (s.contact[a][b] + kinetic[a][b]) / s.bin_volume;
        const StressMeasures m = stress_measures(o.stress, geometry.n_z_bins > 1);
        o.P         = m.P;
        o.tau       = m.tau;
        o.mu        = m.mu;
        o.tau_bar   = m.tau_bar;
        o.mu_normal = m.mu_normal;
        o.N_1       = m.N_1;
        o.N_2       = m.N_2;
      }
    if (geometry.cylindrical && geometry.n_z_bins > 1)
      {
        // (r, z) grid: gamma_dot = r |grad omega| from central differences
        // of omega = v_theta / r along r within a layer and along z within
        // a column (one-sided at the grid's edges).
        const std::size_t nz = geometry.n_z_bins, nr = out.size() / nz;
        auto omega = [&](std::size_t kr, std::size_t kz) {
          const auto &o = out[kz * nr + kr];
          return o.velocity[0] / o.coordinate;
        };
        for (std::size_t kz = 0; kz < nz; ++kz)
          for (std::size_t kr = 0; kr < nr; ++kr)
            {
              auto             &o  = out[kz * nr + kr];
              const std::size_t ra = kr > 0 ? kr - 1 : kr, rb = kr + 1 < nr ? kr + 1 : kr;
              const std::size_t za = kz > 0 ? kz - 1 : kz, zb = kz + 1 < nz ? kz + 1 : kz;
              const double d_r = rb > ra ? (omega(rb, kz) - omega(ra, kz)) /
                                             (out[kz * nr + rb].coordinate - out[kz * nr + ra].coordinate) :
                                           0.0;
              const double d_z = zb > za ? (omega(kr, zb) - omega(kr, za)) /
                                             (out[zb * nr + kr].z - out[za * nr + kr].z) :
                                           0.0;
              const double rate = nr > 1 || nz > 1 ? o.coordinate * std::hypot(d_r, d_z) : nan;
              o.gamma_dot = rate;
              o.I         = rate * mean_diameter / std::sqrt(o.P / density);
              o.g         = rate / o.mu;
            }
        return out;
      }
    // Shear rate from the mean flow profile: dv/dy, or r d(v_theta/r)/dr,
    // by central differences; one-sided at walls, and across the periodic
    // boundary of a Lees–Edwards box with the image bin (one period L away,
    // its velocity shifted by lees_edwards_rate L).
    const std::size_t n = out.size();
    auto flow = [&](std::size_t k) {
      return geometry.cylindrical ? out[k].velocity[0] / out[k].coordinate : out[k].velocity[0];
    };
    const bool   periodic = geometry.lees_edwards_rate != 0 && n > 1;
    const double period   = n > 0 ? (sums[n - 1].hi - sums[0].lo) / sums[0].samples : 0;
    const double shift    = geometry.lees_edwards_rate * period;
    for (std::size_t k = 0; k < n; ++k)
      {
        double rate = nan;
        if (n > 1)
          {
            double ya, va, yb, vb;
            if (k == 0 && periodic)
              {
                ya = out[n - 1].coordinate - period;
                va = flow(n - 1) - shift;
              }
            else
              {
                const std::size_t a = k == 0 ? 0 : k - 1;
                ya = out[a].coordinate;
                va = flow(a);
              }
            if (k + 1 == n && periodic)
              {
                yb = out[0].coordinate + period;
                vb = flow(0) + shift;
              }
            else
              {
                const std::size_t b = k + 1 == n ? k : k + 1;
                yb = out[b].coordinate;
                vb = flow(b);
              }
            rate = (vb - va) / (yb - ya);
            if (geometry.cylindrical)
              rate *= out[k].coordinate;
          }
        auto &o      = out[k];
        o.gamma_dot  = rate;
        o.I          = std::abs(rate) * mean_diameter / std::sqrt(o.P / density);
        o.g          = std::abs(rate) / o.mu;
      }
    return out;
  }

  BinValues whole_domain(const std::vector<BinSums> &sums)
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    BinValues    o{};
    double       volume = 0, solid = 0, solid_large = 0, stress[3][3] = {};
    for (const BinSums &s : sums)
      {
        volume += s.bin_volume;
        solid += s.solid_volume;
        solid_large += s.solid_volume_large;
        double kinetic[3][3];
        kinetic_stress(s, kinetic);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            stress[a][b] += s.contact[a][b] + kinetic[a][b];
      }
    o.coordinate = o.z = nan;
    o.phi        = solid / volume;
    for (int a = 0; a < 3; ++a)
      {
        o.velocity[a] = o.fluctuation[a] = nan;
        for (int b = 0; b < 3; ++b)
          o.stress[a][b] = stress[a][b] / volume;
      }
    const StressMeasures m = stress_measures(o.stress);
    o.P         = m.P;
    o.tau       = m.tau;
    o.mu        = m.mu;
    o.tau_bar   = m.tau_bar;
    o.mu_normal = m.mu_normal;
    o.N_1       = m.N_1;
    o.N_2       = m.N_2;
    o.gamma_dot = o.I = o.g = nan;
    o.phi_large = solid_large / volume;
    o.c_large   = solid > 0 ? solid_large / solid : nan;
    o.w_large = o.w_small = nan;
    return o;
  }

  MeanError block_mean(const std::vector<double> &values, unsigned int n_blocks)
  {
    MeanError r;
    if (values.empty())
      return r;
    const std::size_t nb = std::max<std::size_t>(1, std::min<std::size_t>(n_blocks, values.size()));
    std::vector<double> blocks(nb, 0.0);
    std::vector<double> counts(nb, 0.0);
    double total = 0;
    for (std::size_t k = 0; k < values.size(); ++k)
      {
        const std::size_t b = k * nb / values.size();
        blocks[b] += values[k];
        counts[b] += 1;
        total += values[k];
      }
    r.mean = total / values.size();
    if (nb > 1)
      {
        double var = 0;
        for (std::size_t b = 0; b < nb; ++b)
          var += std::pow(blocks[b] / counts[b] - r.mean, 2);
        r.error = std::sqrt(var / (nb - 1) / nb);
      }
    return r;
  }

  Trend linear_trend(const std::vector<double> &y)
  {
    Trend        t;
    const double n = static_cast<double>(y.size());
    if (y.empty())
      return t;
    double sy = 0;
    for (double v : y)
      sy += v;
    t.mean = sy / n;
    if (y.size() < 3)
      return t;
    const double xm = 0.5 * (n - 1);
    double       sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < y.size(); ++k)
      {
        sxx += (k - xm) * (k - xm);
        sxy += (k - xm) * (y[k] - t.mean);
      }
    const double slope = sxy / sxx;
    double       rss   = 0;
    for (std::size_t k = 0; k < y.size(); ++k)
      rss += std::pow(y[k] - t.mean - slope * (k - xm), 2);
    const double slope_error = std::sqrt(rss / (n - 2) / sxx);
    t.drift  = slope * (n - 1);
    t.error  = slope_error * (n - 1);
    t.steady = std::abs(t.drift) <= 2 * t.error;
    return t;
  }

  ProfileAccumulator::ProfileAccumulator(unsigned int bins, unsigned int blocks,
                                         unsigned int segments)
    : n_bins(bins), n_blocks(blocks), n_segments(std::max(1u, segments)),
      sums(static_cast<std::size_t>(bins) * std::max(1u, segments))
  {}

  void ProfileAccumulator::add(unsigned int segment, const std::vector<BinSums> &sample)
  {
    for (unsigned int k = 0; k < n_bins; ++k)
      sums[static_cast<std::size_t>(segment) * n_bins + k].add(sample[k]);
  }

  void ProfileAccumulator::add_walls(unsigned int segment, const std::vector<WallSums> &sample)
  {
    if (n_walls == 0 && walls.empty())
      {
        n_walls = static_cast<unsigned int>(sample.size());
        walls.resize(static_cast<std::size_t>(n_walls) * n_segments);
      }
    for (unsigned int w = 0; w < n_walls && w < sample.size(); ++w)
      walls[static_cast<std::size_t>(segment) * n_walls + w].add(sample[w]);
  }

  std::vector<std::vector<WallSums>> ProfileAccumulator::window_wall_blocks(unsigned int first) const
  {
    std::vector<std::vector<WallSums>> blocks;
    const unsigned int m  = n_segments > first ? n_segments - first : 0;
    const unsigned int nb = std::max(1u, std::min(n_blocks, m));
    for (unsigned int b = 0; b < nb && m > 0 && n_walls > 0; ++b)
      {
        std::vector<WallSums> block(n_walls);
        for (unsigned int q = first + b * m / nb; q < first + (b + 1) * m / nb; ++q)
          for (unsigned int w = 0; w < n_walls; ++w)
            block[w].add(walls[static_cast<std::size_t>(q) * n_walls + w]);
        if (block[0].samples > 0)
          blocks.push_back(std::move(block));
      }
    return blocks;
  }

  bool ProfileAccumulator::empty() const
  {
    for (const auto &s : sums)
      if (s.samples > 0)
        return false;
    return true;
  }

  std::vector<std::vector<BinSums>> ProfileAccumulator::window_blocks(unsigned int first) const
  {
    std::vector<std::vector<BinSums>> blocks;
    const unsigned int m = n_segments > first ? n_segments - first : 0;
    const unsigned int nb = std::max(1u, std::min(n_blocks, m));
    for (unsigned int b = 0; b < nb && m > 0; ++b)
      {
        std::vector<BinSums> block(n_bins);
        for (unsigned int q = first + b * m / nb; q < first + (b + 1) * m / nb; ++q)
          for (unsigned int k = 0; k < n_bins; ++k)
            block[k].add(sums[static_cast<std::size_t>(q) * n_bins + k]);
        if (block[0].samples > 0)
          blocks.push_back(std::move(block));
      }
    return blocks;
  }

  WindowChoice choose_steady_window(const ProfileAccumulator &profile, unsigned int min_segments)
  {
    WindowChoice c;
    const unsigned int last_start =
      profile.n_segments > min_segments ? profile.n_segments - min_segments : 0;
    for (unsigned int first = 0; first <= last_start; ++first)
      {
        const auto blocks = profile.window_blocks(first);
        std::vector<double> phi, P, mu;
        for (const auto &b : blocks)
          {
            const BinValues w = whole_domain(b);
            phi.push_back(w.phi);
            P.push_back(w.P);
            mu.push_back(w.mu);
          }
        c.first  = first;
        c.tested = blocks.size() >= 3;
        c.phi    = linear_trend(phi);
        c.P      = linear_trend(P);
        c.mu     = linear_trend(mu);
        c.steady = c.phi.steady && c.P.steady && c.mu.steady;
        if (c.steady || !c.tested)
          break;
      }
    return c;
  }

  void ProfileAccumulator::write_csv(const std::string &file, const ProfileGeometry &geometry,
                                     double mean_diameter, double density, unsigned int first,
                                     double window_duration) const
  {
    std::vector<BinSums> total(n_bins);
    std::vector<std::vector<BinValues>> per_block;
    for (const auto &block : window_blocks(first))
      {
        for (unsigned int k = 0; k < n_bins; ++k)
          total[k].add(block[k]);
        per_block.push_back(evaluate_bins(block, geometry, mean_diameter, density));
      }
    const auto mean = evaluate_bins(total, geometry, mean_diameter, density);

    // Names of the local components.
    std::string comp[3];
    std::string coord;
    if (geometry.cylindrical)
      {
        comp[0] = "theta"; comp[1] = "r"; comp[2] = "z"; coord = "r";
      }
    else
      {
        comp[0] = axis_name(geometry.flow_axis);
        comp[1] = axis_name(geometry.gradient_axis);
        comp[2] = axis_name(3 - geometry.flow_axis - geometry.gradient_axis);
        coord   = comp[1];
      }
    auto sname = [&](int a, int b) {
      auto s = [&](int k) { return geometry.cylindrical && k == 0 ? std::string("t") : comp[k]; };
      return "s_" + s(a) + s(b);
    };
    std::vector<std::string> names = {"phi"};
    std::vector<std::function<double(const BinValues &)>> get = {[](const BinValues &v) { return v.phi; }};
    for (int a = 0; a < 3; ++a)
      {
        names.push_back("v_" + comp[a]);
        get.push_back([a](const BinValues &v) { return v.velocity[a]; });
      }
    for (int a = 0; a < 3; ++a)
      {
        names.push_back("dv_" + comp[a]);
        get.push_back([a](const BinValues &v) { return v.fluctuation[a]; });
      }
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (const auto &ab : pairs)
      {
        const int a = ab[0], b = ab[1];
        names.push_back(sname(a, b));
        get.push_back([a, b](const BinValues &v) { return 0.5 * (v.stress[a][b] + v.stress[b][a]); });
      }
    names.insert(names.end(), {"P", "mu", "gamma_dot", "I", "g", "tau", "tau_bar", "mu_normal",
                               "N_1", "N_2"});
    get.push_back([](const BinValues &v) { return v.P; });
    get.push_back([](const BinValues &v) { return v.mu; });
    get.push_back([](const BinValues &v) { return v.gamma_dot; });
    get.push_back([](const BinValues &v) { return v.I; });
    get.push_back([](const BinValues &v) { return v.g; });
    get.push_back([](const BinValues &v) { return v.tau; });
    get.push_back([](const BinValues &v) { return v.tau_bar; });
    get.push_back([](const BinValues &v) { return v.mu_normal; });
    get.push_back([](const BinValues &v) { return v.N_1; });
    get.push_back([](const BinValues &v) { return v.N_2; });
    names.insert(names.end(), {"phi_large", "c_large", "w_large", "w_small"});
    get.push_back([](const BinValues &v) { return v.phi_large; });
    get.push_back([](const BinValues &v) { return v.c_large; });
    get.push_back([](const BinValues &v) { return v.w_large; });
    get.push_back([](const BinValues &v) { return v.w_small; });
    // Mean displacement along the flow over the window, in mean diameters
    // (a fit can drop bins whose grains did not move a diameter).
    names.push_back("displacement");
    get.push_back([window_duration, mean_diameter](const BinValues &v) {
      return std::abs(v.velocity[0]) * window_duration / mean_diameter;
    });

    std::ofstream out(file);
    if (!out)
      throw core::InputError("cannot write " + file);
    const bool grid = geometry.cylindrical && geometry.n_z_bins > 1;
    out << std::setprecision(10) << coord << (grid ? ",z" : "");
    for (const auto &nm : names)
      out << ',' << nm << ',' << nm << "_err";
    out << '\n';
    for (unsigned int k = 0; k < n_bins; ++k)
      {
        out << mean[k].coordinate;
        if (grid)
          out << ',' << mean[k].z;
        for (std::size_t q = 0; q < names.size(); ++q)
          {
            double error = 0;
            const double m = get[q](mean[k]);
            if (per_block.size() > 1)
              {
                double var = 0;
                for (const auto &blk : per_block)
                  var += std::pow(get[q](blk[k]) - m, 2);
                error = std::sqrt(var / (per_block.size() - 1) / per_block.size());
              }
            out << ',' << m << ',' << error;
          }
        out << '\n';
      }
    core::close_checked(out, file);
  }

  void ProfileAccumulator::write(std::ostream &out) const
  {
    out.write(reinterpret_cast<const char *>(&n_bins), sizeof(n_bins));
    out.write(reinterpret_cast<const char *>(&n_blocks), sizeof(n_blocks));
    out.write(reinterpret_cast<const char *>(&n_segments), sizeof(n_segments));
    out.write(reinterpret_cast<const char *>(sums.data()), sums.size() * sizeof(BinSums));
    out.write(reinterpret_cast<const char *>(&n_walls), sizeof(n_walls));
    out.write(reinterpret_cast<const char *>(walls.data()), walls.size() * sizeof(WallSums));
  }

  void ProfileAccumulator::read(std::istream &in)
  {
    in.read(reinterpret_cast<char *>(&n_bins), sizeof(n_bins));
    in.read(reinterpret_cast<char *>(&n_blocks), sizeof(n_blocks));
    in.read(reinterpret_cast<char *>(&n_segments), sizeof(n_segments));
    if (!in || n_segments == 0 || static_cast<std::uint64_t>(n_bins) * n_segments > (1ull << 28))
      throw core::InputError("checkpoint is corrupt (profiles)");
    sums.resize(static_cast<std::size_t>(n_bins) * n_segments);
    in.read(reinterpret_cast<char *>(sums.data()), sums.size() * sizeof(BinSums));
    in.read(reinterpret_cast<char *>(&n_walls), sizeof(n_walls));
    if (!in || n_walls > 64)
      throw core::InputError("checkpoint is corrupt (profiles)");
    walls.resize(static_cast<std::size_t>(n_walls) * (n_walls > 0 ? n_segments : 0));
    in.read(reinterpret_cast<char *>(walls.data()), walls.size() * sizeof(WallSums));
    if (!in)
      throw core::InputError("checkpoint is truncated (profiles)");
  }
} // namespace granulo::dem
