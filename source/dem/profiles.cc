// Coarse-grained profiles: binning, stresses and block error bars.

#include <granulo/core/input_error.h>
#include <granulo/dem/profiles.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <functional>
#include <limits>

namespace granulo::dem
{
  void BinSums::add(const BinSums &o)
  {
    samples += o.samples;
    lo += o.lo;
    hi += o.hi;
    bin_volume += o.bin_volume;
    solid_volume += o.solid_volume;
    mass += o.mass;
    for (int a = 0; a < 3; ++a)
      {
        momentum[a] += o.momentum[a];
        for (int b = 0; b < 3; ++b)
          {
            mvv[a][b] += o.mvv[a][b];
            contact[a][b] += o.contact[a][b];
          }
      }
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
    std::vector<BinSums>   bins(n_bins);
    const double           width = (hi - lo) / n_bins;
    for (unsigned int k = 0; k < n_bins; ++k)
      {
        auto &b   = bins[k];
        b.samples = 1;
        b.lo      = lo + k * width;
        b.hi      = lo + (k + 1) * width;
        b.bin_volume = g.cylindrical ? M_PI * (b.hi * b.hi - b.lo * b.lo) * scene.bin_span :
                                       width * scene.bin_span;
      }
    // Periodic gradient direction (Lees–Edwards): fold into the box.
    const bool   fold   = !g.cylindrical && sim.box.periodic[g.gradient_axis];
    const double period = sim.box.length[g.gradient_axis];
    auto bin_of = [&](double c) -> int {
      if (fold)
        c = lo + (c - lo) - std::floor((c - lo) / period) * period;
      const int k = static_cast<int>(std::floor((c - lo) / width));
      return (k >= 0 && k < static_cast<int>(n_bins)) ? k : -1;
    };

    for (std::size_t i = 0; i < p.size(); ++i)
      {
        if (!p.is_free(i))
          continue;
        double      c;
        const Basis basis = basis_at(g, p.position[i], c);
        const int   k     = bin_of(c);
        if (k < 0)
          continue;
        auto        &b = bins[k];
        const Vec3   v = basis.to_local(p.velocity[i]);
        const double m = p.mass[i];
        const double r = p.radius[i];
        b.solid_volume += 4.0 / 3.0 * M_PI * r * r * r;
        b.mass += m;
        for (int a = 0; a < 3; ++a)
          {
            b.momentum[a] += m * v[a];
            for (int e = 0; e < 3; ++e)
              b.mvv[a][e] += m * v[a] * v[e];
          }
      }

    // Contact stress of one contact at its contact point.
    auto add_contact = [&](std::uint32_t i, std::uint32_t j, const Vec3 &f, const Vec3 &d) {
      const double ri = p.radius[i], rj = p.radius[j];
      const Vec3   xc = p.position[i] - d * (ri / (ri + rj));
      double       c;
      const Basis  basis = basis_at(g, xc, c);
      const int    k     = bin_of(c);
      if (k < 0)
        return;
      const Vec3 fl = basis.to_local(f), dl = basis.to_local(d);
      for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e)
          bins[k].contact[a][e] += fl[a] * dl[e];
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
            const int   k     = bin_of(c);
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

  StressMeasures stress_measures(const double stress[3][3])
  {
    double s[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        s[a][b] = 0.5 * (stress[a][b] + stress[b][a]);
    StressMeasures m;
    m.P   = (s[0][0] + s[1][1] + s[2][2]) / 3;
    m.tau = std::abs(s[0][1]);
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
        o.phi            = s.solid_volume / s.bin_volume;
        for (int a = 0; a < 3; ++a)
          {
            o.velocity[a]    = s.mass > 0 ? s.momentum[a] / s.mass : nan;
            o.fluctuation[a] = s.mass > 0 ? std::sqrt(std::max(0.0, s.mvv[a][a] / s.mass -
                                                                o.velocity[a] * o.velocity[a])) :
                                            nan;
          }
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            {
              const double kinetic = s.mass > 0 ? s.mvv[a][b] - s.momentum[a] * s.momentum[b] / s.mass : 0;
              o.stress[a][b]       = (s.contact[a][b] + kinetic) / s.bin_volume;
            }
        const StressMeasures m = stress_measures(o.stress);
        o.P         = m.P;
        o.tau       = m.tau;
        o.mu        = m.mu;
        o.tau_bar   = m.tau_bar;
        o.mu_normal = m.mu_normal;
        o.N_1       = m.N_1;
        o.N_2       = m.N_2;
      }
    // Shear rate from the mean flow profile: dv/dy, or r d(v_theta/r)/dr.
    const std::size_t n = out.size();
    auto flow = [&](std::size_t k) {
      return geometry.cylindrical ? out[k].velocity[0] / out[k].coordinate : out[k].velocity[0];
    };
    for (std::size_t k = 0; k < n; ++k)
      {
        double rate = nan;
        if (n > 1)
          {
            const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? k : k + 1;
            rate = (flow(b) - flow(a)) / (out[b].coordinate - out[a].coordinate);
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
    double       volume = 0, solid = 0, stress[3][3] = {};
    for (const BinSums &s : sums)
      {
        volume += s.bin_volume;
        solid += s.solid_volume;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            stress[a][b] += s.contact[a][b] +
                            (s.mass > 0 ? s.mvv[a][b] - s.momentum[a] * s.momentum[b] / s.mass : 0);
      }
    o.coordinate = nan;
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

  ProfileAccumulator::ProfileAccumulator(unsigned int bins, unsigned int blocks)
    : n_bins(bins), n_blocks(blocks), sums(static_cast<std::size_t>(bins) * blocks)
  {}

  void ProfileAccumulator::add(unsigned int block, const std::vector<BinSums> &sample)
  {
    for (unsigned int k = 0; k < n_bins; ++k)
      sums[block * n_bins + k].add(sample[k]);
  }

  bool ProfileAccumulator::empty() const
  {
    for (const auto &s : sums)
      if (s.samples > 0)
        return false;
    return true;
  }

  void ProfileAccumulator::write_csv(const std::string &file, const ProfileGeometry &geometry,
                                     double mean_diameter, double density) const
  {
    std::vector<BinSums> total(n_bins);
    std::vector<std::vector<BinValues>> per_block;
    for (unsigned int b = 0; b < n_blocks; ++b)
      {
        std::vector<BinSums> block(sums.begin() + b * n_bins, sums.begin() + (b + 1) * n_bins);
        if (block[0].samples == 0)
          continue;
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

    std::ofstream out(file);
    if (!out)
      throw core::InputError("cannot write " + file);
    out << std::setprecision(10) << coord;
    for (const auto &nm : names)
      out << ',' << nm << ',' << nm << "_err";
    out << '\n';
    for (unsigned int k = 0; k < n_bins; ++k)
      {
        out << mean[k].coordinate;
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
  }

  void ProfileAccumulator::write(std::ostream &out) const
  {
    out.write(reinterpret_cast<const char *>(&n_bins), sizeof(n_bins));
    out.write(reinterpret_cast<const char *>(&n_blocks), sizeof(n_blocks));
    out.write(reinterpret_cast<const char *>(sums.data()), sums.size() * sizeof(BinSums));
  }

  void ProfileAccumulator::read(std::istream &in)
  {
    in.read(reinterpret_cast<char *>(&n_bins), sizeof(n_bins));
    in.read(reinterpret_cast<char *>(&n_blocks), sizeof(n_blocks));
    sums.resize(static_cast<std::size_t>(n_bins) * n_blocks);
    in.read(reinterpret_cast<char *>(sums.data()), sums.size() * sizeof(BinSums));
    if (!in)
      throw core::InputError("checkpoint is truncated (profiles)");
  }
} // namespace granulo::dem
