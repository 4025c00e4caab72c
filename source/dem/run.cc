// The DEM run: time loop, sampling, checkpoints, progress and outputs.

#include <granulo/core/input_error.h>
#include <granulo/core/output_directory.h>
#include <granulo/dem/lammps_io.h>
#include <granulo/dem/profiles.h>
#include <granulo/dem/run.h>
#include <granulo/dem/scene.h>
#include <granulo/dem/snapshot.h>

#include <boost/crc.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <omp.h>
#include <ostream>
#include <sstream>

namespace granulo::dem
{
  namespace
  {
    /// One line of timeseries.csv.
    struct TimeSeriesRow
    {
      double step, time, strain, P, mu, phi, kinetic_energy, rotational_energy, height, gamma_dot, I;
      double mu_normal, tau_bar, N_1, N_2;
    };

    constexpr const char *time_series_header =
      "step,time,strain,P,mu,phi,kinetic_energy,rotational_energy,height,gamma_dot,I,"
      "mu_normal,tau_bar,N_1,N_2";

    /// A row of the time series: whole-domain values from a sample of
    /// @p n_bins bins (the kinetic stress about each bin's mean velocity).
    TimeSeriesRow measure(const Scene &s, unsigned int n_bins)
    {
      const auto [lo, hi] = profile_bounds(s);
      const auto v        = whole_domain(sample_bins(s, std::max(1u, n_bins), lo, hi));
      TimeSeriesRow r{};
      r.step   = static_cast<double>(s.sim.step);
      r.time   = s.sim.time;
      r.strain = scene_strain(s);
      r.P      = v.P;
      r.mu     = v.mu;
      r.phi    = v.phi;
      r.mu_normal = v.mu_normal;
      r.tau_bar   = v.tau_bar;
      r.N_1       = v.N_1;
      r.N_2       = v.N_2;
      const auto &p = s.sim.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_free(i))
          {
            r.kinetic_energy += 0.5 * p.mass[i] * norm_square(p.velocity[i]);
            r.rotational_energy += 0.5 / p.inv_inertia[i] * norm_square(p.omega[i]);
          }
      r.height    = hi - lo;
      r.gamma_dot = scene_shear_rate(s);
      r.I         = std::abs(r.gamma_dot) * s.mean_diameter / std::sqrt(r.P / s.density);
      return r;
    }

    const char *scene_name(SceneType t)
    {
      switch (t)
        {
          case SceneType::simple_shear: return "simple-shear";
          case SceneType::plane_shear_gravity: return "plane-shear-gravity";
          case SceneType::annular: return "annular";
          case SceneType::annular_bottom: return "annular-bottom";
          case SceneType::lammps_data: return "lammps-data";
          case SceneType::lammps_dump: return "lammps-dump";
        }
      return "";
    }

    /// Checkpoint layout 5: run magic, layout word, payload size (u64),
    /// CRC-32 of the payload (u32), 4 zero bytes, payload (simulation
    /// state, profile sums, time series, snapshot list). The layout word is
    /// raised whenever a stored struct changes (layout 1 had no version
    /// word: the simulation's magic followed the run magic directly; layout
    /// 2 had no size and checksum; layout 3 had no offset moments in the
    /// bin sums, layout 4 no z bounds in them nor lever arms in the wall
    /// sums). The checksum makes a truncated or
    /// corrupted file fail on restart with a message instead of being
    /// half-read.
    constexpr std::uint64_t run_magic          = 0x4e55524d454447ull;
    constexpr std::uint64_t run_layout         = 5;
    constexpr std::uint64_t simulation_magic_1 = 0x314b434d454447ull;
    constexpr std::size_t   header_size        = 32;

    std::uint32_t crc32(const char *data, std::size_t size)
    {
      boost::crc_32_type crc;
      crc.process_bytes(data, size);
      return crc.checksum();
    }

    template <class T>
    void put_raw(std::string &buffer, const T &v)
    {
      buffer.append(reinterpret_cast<const char *>(&v), sizeof(T));
    }

    void write_run_checkpoint(const std::string &path, const Scene &s,
                              const ProfileAccumulator &profile,
                              const std::vector<TimeSeriesRow> &rows,
                              const std::vector<std::pair<double, std::string>> &snapshots)
    {
      std::ostringstream out(std::ios::binary);
      s.sim.write_checkpoint(out);
      profile.write(out);
      const std::uint64_t n = rows.size();
      out.write(reinterpret_cast<const char *>(&n), sizeof(n));
      out.write(reinterpret_cast<const char *>(rows.data()), n * sizeof(TimeSeriesRow));
      const std::uint64_t m = snapshots.size();
      out.write(reinterpret_cast<const char *>(&m), sizeof(m));
      for (const auto &[t, name] : snapshots)
        {
          const std::uint64_t len = name.size();
          out.write(reinterpret_cast<const char *>(&t), sizeof(t));
          out.write(reinterpret_cast<const char *>(&len), sizeof(len));
          out.write(name.data(), len);
        }
      const std::string payload = std::move(out).str();
      std::string       file;
      file.reserve(header_size + payload.size());
      put_raw(file, run_magic);
      put_raw(file, run_layout);
      put_raw(file, static_cast<std::uint64_t>(payload.size()));
      put_raw(file, crc32(payload.data(), payload.size()));
      put_raw(file, std::uint32_t(0));
      file += payload;
      // Through a temporary, fsynced and renamed: a crash, a full disk or a
      // file-size limit leaves the previous checkpoint intact.
      try
        {
          core::write_file_atomically(path, file.data(), file.size());
        }
      catch (const core::OutputError &e)
        {
          throw core::OutputError(std::string("Checkpoint/File: ") + e.what() +
                                  " (the previous checkpoint is kept)");
        }
    }

    void read_run_checkpoint(const std::string &path, Scene &s, ProfileAccumulator &profile,
                             std::vector<TimeSeriesRow> &rows,
                             std::vector<std::pair<double, std::string>> &snapshots)
    {
      std::ifstream file(path, std::ios::binary);
      if (!file)
        throw core::InputError("Checkpoint/File: cannot open " + path);
      try
        {
          std::ostringstream whole(std::ios::binary);
          whole << file.rdbuf();
          const std::string bytes = std::move(whole).str();
          std::uint64_t     magic = 0, size = 0;
          std::uint32_t     crc   = 0;
          if (bytes.size() >= sizeof(magic))
            std::memcpy(&magic, bytes.data(), sizeof(magic));
          if (magic != run_magic)
            throw core::InputError("not a granulo DEM run checkpoint");
          std::uint64_t layout = 0;
          if (bytes.size() >= 2 * sizeof(layout))
            std::memcpy(&layout, bytes.data() + 8, sizeof(layout));
          if (layout == simulation_magic_1)
            layout = 1;
          if (layout != run_layout)
            throw core::InputError("written by another version of granulo (checkpoint layout " +
                                   std::to_string(layout) + ", this one reads layout " +
                                   std::to_string(run_layout) +
                                   "); start the run again without Checkpoint/Restart");
          if (bytes.size() < header_size)
            throw core::InputError("truncated: " + std::to_string(bytes.size()) +
                                   " bytes, shorter than its header");
          std::memcpy(&size, bytes.data() + 16, sizeof(size));
          std::memcpy(&crc, bytes.data() + 24, sizeof(crc));
          if (bytes.size() - header_size != size)
            throw core::InputError((bytes.size() - header_size < size ? "truncated: " : "corrupt: ") +
                                   std::to_string(bytes.size() - header_size) +
                                   " bytes of state where its header announces " +
                                   std::to_string(size));
          if (crc32(bytes.data() + header_size, size) != crc)
            throw core::InputError("corrupt: the checksum (CRC-32) of its content does not match");

          std::istringstream in(bytes.substr(header_size), std::ios::binary);
          const std::size_t  n_particles = s.sim.particles.size();
          s.sim.read_checkpoint(in);
          if (s.sim.particles.size() != n_particles)
            throw core::InputError("it holds " + std::to_string(s.sim.particles.size()) +
                                   " particles, the parameter file gives " +
                                   std::to_string(n_particles));
          profile.read(in);
          std::uint64_t n = 0;
          in.read(reinterpret_cast<char *>(&n), sizeof(n));
          if (!in || n > size / sizeof(TimeSeriesRow))
            throw core::InputError("corrupt time series");
          rows.resize(n);
          in.read(reinterpret_cast<char *>(rows.data()), n * sizeof(TimeSeriesRow));
          std::uint64_t k = 0;
          in.read(reinterpret_cast<char *>(&k), sizeof(k));
          if (!in || k > size)
            throw core::InputError("corrupt snapshot list");
          snapshots.resize(k);
          for (auto &[t, name] : snapshots)
            {
              std::uint64_t len = 0;
              in.read(reinterpret_cast<char *>(&t), sizeof(t));
              in.read(reinterpret_cast<char *>(&len), sizeof(len));
              if (!in || len > size)
                throw core::InputError("corrupt snapshot list");
              name.resize(len);
              in.read(name.data(), len);
            }
          if (!in)
            throw core::InputError("truncated");
          if (in.peek() != std::char_traits<char>::eof())
            throw core::InputError("corrupt: bytes left over after the state");
        }
      catch (const core::InputError &e)
        {
          throw core::InputError("Checkpoint/File: " + path + ": " + e.what());
        }
    }

    std::string hex(std::uint64_t h)
    {
      char buf[17];
      std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
      return buf;
    }

    void write_time_series(const std::string &file, const std::vector<TimeSeriesRow> &rows)
    {
      std::ofstream out(file);
      if (!out)
        throw core::InputError("cannot write " + file);
      out << time_series_header << '\n' << std::setprecision(12);
      for (const auto &r : rows)
        out << static_cast<long long>(r.step) << ',' << r.time << ',' << r.strain << ',' << r.P
            << ',' << r.mu << ',' << r.phi << ',' << r.kinetic_energy << ','
            << r.rotational_energy << ',' << r.height << ',' << r.gamma_dot << ',' << r.I << ','
            << r.mu_normal << ',' << r.tau_bar << ',' << r.N_1 << ',' << r.N_2 << '\n';
      core::close_checked(out, file);
    }

    void write_summary(const std::string &file, const nlohmann::json &j)
    {
      std::ofstream out(file);
      out << j.dump(2) << '\n';
      core::close_checked(out, file);
    }

    /// LAMMPS dump: every frame is one sample of the steady window.
    void coarse_grain_dump(const RunParameters &prm, const core::StagedOutputDirectory &out,
                           std::ostream &log)
    {
      const auto frames = read_lammps_dump(prm.dump_file, prm.density, prm.frozen_type);
      std::map<long long, const ContactFrame *> contacts_at;
      const auto contact_frames = prm.contact_dump_file.empty() ?
                                    std::vector<ContactFrame>() :
                                    read_lammps_contact_dump(prm.contact_dump_file);
      for (const auto &c : contact_frames)
        contacts_at[c.timestep] = &c;
      ProfileAccumulator profile(prm.n_bins, prm.n_blocks, prm.n_blocks);
      Scene              s;
      s.type     = SceneType::lammps_dump;
      s.density  = prm.density;
      s.geometry = {false, prm.gradient_axis, prm.flow_axis, 0, 0};
      std::vector<TimeSeriesRow> rows;
      for (std::size_t k = 0; k < frames.size(); ++k)
        {
          const auto &f      = frames[k];
          s.sim.particles    = f.particles;
          s.sim.box          = f.box;
          s.atom_stress      = f.atom_stress.empty() ? nullptr : &f.atom_stress;
          s.has_dump_contacts = !prm.contact_dump_file.empty();
          s.dump_contacts.clear();
          if (s.has_dump_contacts)
            {
              const auto it = contacts_at.find(f.timestep);
              if (it == contacts_at.end())
                throw core::InputError(prm.contact_dump_file + ": no contacts for timestep " +
                                       std::to_string(f.timestep) + " of " + prm.dump_file);
              std::map<std::int64_t, std::uint32_t> index;
              for (std::size_t i = 0; i < f.particles.size(); ++i)
                index[f.particles.id[i]] = static_cast<std::uint32_t>(i);
              for (const auto &c : it->second->contacts)
                {
                  const auto a = index.find(c.id_i), b = index.find(c.id_j);
                  if (a == index.end() || b == index.end())
                    throw core::InputError(prm.contact_dump_file + ": timestep " +
                                           std::to_string(f.timestep) + ": contact of unknown atom " +
                                           std::to_string(a == index.end() ? c.id_i : c.id_j));
                  s.dump_contacts.push_back({a->second, b->second, c.force_on_i});
                }
            }
          const int g        = prm.gradient_axis;
          s.fixed_lo         = f.box.lo[g];
          s.fixed_hi         = f.box.lo[g] + f.box.length[g];
          s.bin_span         = f.box.volume() / f.box.length[g];
          double dsum = 0, n = 0;
          for (std::size_t i = 0; i < f.particles.size(); ++i)
            if (f.particles.is_free(i))
              {
                dsum += 2 * f.particles.radius[i];
                n += 1;
              }
          s.mean_diameter = dsum / n;
          profile.add(static_cast<unsigned int>(k * prm.n_blocks / frames.size()),
                      sample_bins(s, prm.n_bins, s.fixed_lo, s.fixed_hi));
          auto r = measure(s, prm.n_bins);
          r.step = static_cast<double>(f.timestep);
          rows.push_back(r);
        }
      profile.write_csv(out.file("profile.csv"), s.geometry, s.mean_diameter, s.density, 0,
                        std::numeric_limits<double>::quiet_NaN());
      write_time_series(out.file("timeseries.csv"), rows);
      nlohmann::json j;
      j["scene"]    = "lammps-dump";
      j["frames"]   = frames.size();
      j["contact_stress"] = s.has_dump_contacts ? "contacts of the local dump" :
                            s.atom_stress       ? "per-atom stress columns" :
                                                  "absent (kinetic only)";
      write_summary(out.file("summary.json"), j);
      log << "granulo dem: coarse-grained " << frames.size() << " frames of " << prm.dump_file
          << '\n';
    }
  } // namespace

  std::string checkpoint_path(const RunParameters &prm)
  {
    if (!prm.checkpoint_file.empty())
      return prm.checkpoint_file;
    std::string d = prm.output_directory;
    while (d.size() > 1 && d.back() == '/')
      d.pop_back();
    return d + ".checkpoint";
  }

  void check_checkpoint_target(const RunParameters &prm)
  {
    if (prm.checkpoint_interval == 0 && prm.stop_after_step < 0)
      return;
    const std::string path = checkpoint_path(prm);
    std::error_code   ec;
    const auto        status = std::filesystem::symlink_status(path, ec);
    if (ec || status.type() == std::filesystem::file_type::not_found)
      return;
    // The checkpoint is renamed over this path: refuse unless it already
    // is one of granulo's checkpoints.
    std::uint64_t m = 0;
    if (status.type() == std::filesystem::file_type::regular)
      {
        std::ifstream in(path, std::ios::binary);
        in.read(reinterpret_cast<char *>(&m), sizeof(m));
      }
    if (m != run_magic)
      throw core::InputError("Checkpoint/File: '" + path +
                             "' exists and is not a granulo DEM checkpoint; choose another name");
  }

  static int automatic_thread_count(const std::size_t n_particles)
  {
    // A step has about eight parallel regions; below ~2,000 particles per
    // thread their fork and join costs more than the second thread saves
    // (prm/dem-simple-shear.prm, 2,000 spheres: 2.8e7 particle-steps/s on
    // one thread, 2.05e7 on two; 4,000 spheres: 2.76e7 and 4.13e7;
    // bench/dem/README.md).
    const std::size_t by_size = std::max<std::size_t>(1, n_particles / 2000);
    return static_cast<int>(std::min<std::size_t>(by_size, static_cast<std::size_t>(omp_get_max_threads())));
  }

  bool run_dem(const RunParameters &prm, const core::StagedOutputDirectory &out,
               std::ostream &log)
  {
    if (prm.threads > 0)
      omp_set_num_threads(static_cast<int>(prm.threads));
    if (prm.scene == SceneType::lammps_dump)
      {
        coarse_grain_dump(prm, out, log);
        return true;
      }

    const auto wall_start = std::chrono::steady_clock::now();
    Scene      s          = build_scene(prm);
    auto      &sim        = s.sim;
    if (prm.threads == 0 && !std::getenv("OMP_NUM_THREADS"))
      omp_set_num_threads(automatic_thread_count(sim.particles.size()));

    // Preparation: the first steps shear the packing at the target stress
    // for Preparation strain (nominal strain of the freshly built scene)
    // before the measured run of Number of steps.
    const double       nominal_rate = std::abs(scene_shear_rate(s));
    const std::int64_t preparation_steps =
      nominal_rate > 0 ? static_cast<std::int64_t>(std::ceil(
                           prm.preparation_strain / nominal_rate / prm.time_step * (1 - 1e-12))) :
                         0;
    const std::int64_t n_steps = preparation_steps + static_cast<std::int64_t>(prm.n_steps);
    // Samples: steps after the earliest averaging start that are multiples
    // of the interval; sample q goes to segment q * n_segments / n_samples.
    const std::int64_t start =
      preparation_steps +
      static_cast<std::int64_t>(std::ceil(prm.averaging_start * static_cast<double>(prm.n_steps)));
    const std::int64_t interval  = std::max(1u, prm.sample_interval);
    const std::int64_t first     = (start / interval + 1) * interval;
    const std::int64_t n_samples = first <= n_steps ? (n_steps - first) / interval + 1 : 0;
    const auto         n_segments = static_cast<unsigned int>(std::max<std::int64_t>(
      1, std::min<std::int64_t>(n_samples, std::max(40u, 4 * prm.n_blocks))));
    // Bins of a sample: the (r, z) grid of the bottom-driven annulus, else
    // the bins along the gradient.
    const unsigned int n_bins_total = prm.n_bins * std::max(1u, s.geometry.n_z_bins);
    ProfileAccumulator profile(n_bins_total, prm.n_blocks, n_segments);
    std::vector<TimeSeriesRow>                  rows;
    std::vector<std::pair<double, std::string>> snapshots;
    if (prm.restart)
      {
        read_run_checkpoint(checkpoint_path(prm), s, profile, rows, snapshots);
        // Snapshots written before the stop lived in the discarded staging
        // directory: list only those this run writes.
        snapshots.clear();
      }
    else
      rows.push_back(measure(s, prm.n_bins));

    if (profile.n_segments != n_segments || profile.n_bins != n_bins_total)
      throw core::InputError("Checkpoint/File: " + checkpoint_path(prm) +
                             ": its profile sampling differs from the parameter file's "
                             "(Output/Number of bins, Sample interval, Averaging start, Number of "
                             "steps, Integration/Preparation strain)");

    const std::int64_t start_step   = sim.step;
    const auto         loop_start   = std::chrono::steady_clock::now();
    auto               last_report  = std::chrono::steady_clock::now();
    std::filesystem::create_directories(out.file("snapshots"));

    auto snapshot = [&]() {
      std::ostringstream name;
      name << "snapshots/particles_" << std::setw(9) << std::setfill('0') << sim.step << ".vtp";
      write_vtp(out.file(name.str()), sim.particles);
      snapshots.emplace_back(sim.time, name.str());
    };
    if (prm.snapshot_interval > 0 && !prm.restart)
      snapshot();

    // Steps whose contact forces are measured (contact stress of the time
    // series and of the profile samples): only their force pass stores
    // every pair force.
    auto measured = [&](std::int64_t k) {
      return (prm.time_series_interval > 0 && k % prm.time_series_interval == 0) ||
             (k >= first && (k - first) % interval == 0 && n_samples > 0);
    };
    while (sim.step < n_steps)
      {
        sim.record_pair_forces = measured(sim.step + 1);
        sim.advance();
        update_scene_controls(s);
        const std::int64_t k = sim.step;
        if (prm.time_series_interval > 0 && k % prm.time_series_interval == 0)
          rows.push_back(measure(s, prm.n_bins));
        if (k >= first && (k - first) % interval == 0 && n_samples > 0)
          {
            const auto [lo, hi] = profile_bounds(s);
            const auto segment  = static_cast<unsigned int>((k - first) / interval * n_segments / n_samples);
            profile.add(segment, sample_bins(s, prm.n_bins, lo, hi));
            profile.add_walls(segment, sample_walls(s));
          }
        if (prm.snapshot_interval > 0 && k % prm.snapshot_interval == 0)
          snapshot();
        if (prm.checkpoint_interval > 0 && k % static_cast<std::int64_t>(prm.checkpoint_interval) == 0)
          write_run_checkpoint(checkpoint_path(prm), s, profile, rows, snapshots);
        if (prm.stop_after_step >= 0 && k >= prm.stop_after_step)
          {
            write_run_checkpoint(checkpoint_path(prm), s, profile, rows, snapshots);
            log << "granulo dem: stopped at step " << k << "; checkpoint " << checkpoint_path(prm)
                << '\n';
            return false;
          }
        if (prm.progress_interval > 0 && (k & 63) == 0)
          {
            const auto   now = std::chrono::steady_clock::now();
            const double since = std::chrono::duration<double>(now - last_report).count();
            if (since >= prm.progress_interval)
              {
                const double elapsed = std::chrono::duration<double>(now - wall_start).count();
                const double rate    = (k - start_step) / elapsed;
                log << "granulo dem: step " << k << "/" << n_steps << "  t = " << std::setprecision(4)
                    << sim.time << " s  strain " << scene_strain(s) << "  " << std::setprecision(3)
                    << rate << " steps/s  ETA " << std::setprecision(3) << (n_steps - k) / rate
                    << " s" << std::endl;
                last_report = now;
              }
          }
      }

    const auto   loop_end = std::chrono::steady_clock::now();
    const double wall     = std::chrono::duration<double>(loop_end - wall_start).count();
    const double loop     = std::chrono::duration<double>(loop_end - loop_start).count();
    // The averaging window: the earliest tail of the sampled part in which
    // phi, P and mu no longer drift (at least a quarter of it, and at least
    // one segment per block).
    const WindowChoice window = choose_steady_window(
      profile, prm.steady_window ? std::min(n_segments, std::max(prm.n_blocks, (n_segments + 3) / 4)) :
                                   n_segments);
    // First sample of the window (segment window.first starts at sample
    // ceil(first * n_samples / n_segments)); each sample stands for one
    // interval.
    const std::int64_t window_start =
      n_samples > 0 ? first + ((static_cast<std::int64_t>(window.first) * n_samples + n_segments - 1) /
                               n_segments) * interval :
                      n_steps;
    const double window_duration =
      static_cast<double>(n_steps - window_start + interval) * prm.time_step;
    profile.write_csv(out.file("profile.csv"), s.geometry, s.mean_diameter, s.density,
                      window.first, window_duration);
    write_time_series(out.file("timeseries.csv"), rows);
    if (!snapshots.empty())
      write_pvd(out.file("particles.pvd"), snapshots);

    // Steady means of the time series over the averaging window.
    std::vector<double> P, mu, phi, I, gd, mu_normal, tau_bar, N_1, N_2;
    for (const auto &r : rows)
      if (r.step >= window_start)
        {
          P.push_back(r.P);
          mu.push_back(r.mu);
          phi.push_back(r.phi);
          I.push_back(r.I);
          gd.push_back(r.gamma_dot);
          mu_normal.push_back(r.mu_normal);
          tau_bar.push_back(r.tau_bar);
          N_1.push_back(r.N_1);
          N_2.push_back(r.N_2);
        }
    std::size_t n_free = 0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      n_free += sim.particles.is_free(i);
    nlohmann::json j;
    j["scene"]             = scene_name(prm.scene);
    j["n_particles"]       = n_free;
    j["n_wall_particles"]  = sim.particles.size() - n_free;
    j["n_steps"]           = n_steps;
    j["time_step"]         = prm.time_step;
    j["contact_time"]      = sim.contact_time();
    j["steps_per_contact"] = sim.contact_time() / prm.time_step;
    j["mean_diameter"]     = s.mean_diameter;
    j["preparation_steps"] = preparation_steps;
    j["averaging_from_step"] = window_start;
    j["averaging_earliest_step"] = start;
    j["threads"]           = omp_get_max_threads();
    j["wall_time_s"]       = wall;
    // Throughput of the time loop (set-up excluded, like LAMMPS' loop time).
    j["loop_time_s"]       = loop;
    j["particle_steps_per_second"] = loop > 0 ? sim.particles.size() * double(n_steps - start_step) / loop : 0.0;
    j["neighbor_list_builds"] = sim.neighbors.n_builds;
    std::size_t n_contacts = 0;
    for (std::size_t q = 0; q < sim.neighbors.n_pairs(); ++q)
      n_contacts += sim.in_contact(q);
    j["neighbor_pairs"] = sim.neighbors.n_pairs();
    j["contacts"]       = n_contacts;
    j["state_hash"]        = hex(sim.state_hash());
    j["final_strain"]      = scene_strain(s);
    {
      auto trend = [](const Trend &t) {
        return nlohmann::json{{"mean", t.mean}, {"drift", t.drift}, {"error", t.error},
                              {"steady", t.steady}};
      };
      auto &w = j["window"];
      w["from_step"] = window_start;
      w["mode"]      = prm.steady_window ? "steady" : "fixed";
      w["tested"]    = window.tested;
      w["steady"]    = window.tested ? nlohmann::json(window.steady) : nlohmann::json();
      w["criterion"] =
        "earliest start (from averaging_earliest_step, window at least a quarter of the sampled "
        "part) at which the block means of the whole-domain phi, P and mu each have a linear "
        "trend whose drift across the window is at most twice its standard error";
      w["phi"] = trend(window.phi);
      w["P"]   = trend(window.P);
      w["mu"]  = trend(window.mu);
    }
    auto put = [&](const char *name, const std::vector<double> &v) {
      const auto m = block_mean(v, prm.n_blocks);
      j["steady"][name] = {{"mean", m.mean}, {"error", m.error}, {"samples", v.size()}};
    };
    // A wall-driven flow (annulus, plane shear) is not homogeneous: its
    // whole-domain mu means nothing, the walls' stress ratios and torques
    // do (below).
    const bool wall_driven = prm.scene == SceneType::annular || prm.scene == SceneType::annular_bottom ||
                             prm.scene == SceneType::plane_shear_gravity;
    put("P", P);
    if (!wall_driven)
      {
        put("mu", mu);
        put("I", I);
        put("mu_normal", mu_normal);
      }
    put("phi", phi);
    put("gamma_dot", gd);
    put("tau_bar", tau_bar);
    put("N_1", N_1);
    put("N_2", N_2);
    j["stress_definitions"] =
      "compression positive; P = tr(sigma)/3 (contact + kinetic), mu = |sigma_flow,gradient| / P, "
      "I = |gamma_dot| d_mean / sqrt(P / rho_p), mu_normal = |sigma_flow,gradient| / "
      "sigma_gradient,gradient, tau_bar = sqrt(sigma':sigma' / 2), N_1 = sigma_flow - "
      "sigma_gradient, N_2 = sigma_gradient - sigma_neutral";
    if (prm.scene == SceneType::simple_shear)
      j["servo_controls"] = prm.servo_mean_pressure ? "mean pressure tr(sigma)/3" : "sigma_yy";
    // Walls over the window: stresses on them and the slip of the grains
    // touching them, block errors.
    {
      const auto blocks = profile.window_wall_blocks(window.first);
      std::vector<WallSums> total(profile.n_walls);
      for (const auto &b : blocks)
        for (std::size_t w = 0; w < total.size(); ++w)
          total[w].add(b[w]);
      auto name = [&](std::size_t w) -> std::string {
        const int k = static_cast<int>(w);
        if (is_top_wall(s, k) && s.n_top_rings > 1)
          return "top-ring-" + std::to_string(k - s.top_wall + 1);
        return k == s.inner_wall ? "inner" : k == s.outer_wall ? "outer" : k == s.bottom_wall ? "bottom" :
               k == s.top_wall   ? "top" : "frozen";
      };
      using Quantity = std::function<double(const WallSums &)>;
      const std::vector<std::pair<std::string, Quantity>> quantities = {
        {"surface", [](const WallSums &w) { return w.surface / w.samples; }},
        {"normal_stress", [](const WallSums &w) { return w.normal_force / w.area; }},
        {"shear_stress",
         [&](const WallSums &w) {
           return s.geometry.cylindrical ? std::abs(w.torque) / (w.arm / w.samples) / w.area :
                                           std::abs(w.flow_force) / w.area;
         }},
        {"stress_ratio",
         [&](const WallSums &w) {
           return (s.geometry.cylindrical ? std::abs(w.torque) / (w.arm / w.samples) :
                                            std::abs(w.flow_force)) / w.normal_force;
         }},
        {"torque", [](const WallSums &w) { return w.torque / w.samples; }},
        {"grains_touching", [](const WallSums &w) { return w.grains / w.samples; }},
        {"grain_velocity", [](const WallSums &w) { return w.grain_momentum / w.grain_mass; }},
        {"wall_velocity", [](const WallSums &w) { return w.wall_momentum / w.grain_mass; }},
        {"slip", [](const WallSums &w) { return (w.wall_momentum - w.grain_momentum) / w.grain_mass; }}};
      for (std::size_t w = 0; w < total.size(); ++w)
        {
          if (total[w].grain_mass <= 0 || total[w].area <= 0)
            continue;
          nlohmann::json e;
          e["name"] = name(w);
          for (const auto &[key, f] : quantities)
            {
              if (key == "torque" && !s.geometry.cylindrical)
                continue;
              const double mean = f(total[w]);
              double       var  = 0;
              for (const auto &b : blocks)
                var += std::pow(f(b[w]) - mean, 2);
              const double error =
                blocks.size() > 1 ? std::sqrt(var / (blocks.size() - 1) / blocks.size()) : 0.0;
              e[key] = {{"mean", mean}, {"error", error}};
            }
          j["walls"].push_back(e);
        }
      if (j.contains("walls"))
        j["walls_definitions"] =
          "forces of the grains on the wall's spheres over the window; surface: radius (height) "
          "one sphere radius from the wall's sphere centres towards the grains; normal_stress = "
          "normal force / surface area; shear_stress = |torque| / (lever arm x area) "
          "(annulus: the surface radius of a cylinder, 2/3 (b^3 - a^3)/(b^2 - a^2) of a plate "
          "between the cylinder surfaces a, b; a ring top-ring-K of a top plate made of rings, "
          "numbered from the inside out: between the radii where it meets its neighbours) or |flow force| / area; stress_ratio = shear / normal stress; torque about "
          "the axis in N m (annulus); grain_velocity: mass-weighted flow velocity of the grains "
          "touching the wall, wall_velocity: the wall's at those grains, slip = wall - grain";
    }
    write_summary(out.file("summary.json"), j);
    if (window.tested && !window.steady)
      {
        std::ostringstream msg;
        msg << std::setprecision(3) << "granulo dem: warning: the averaging window (steps "
            << window_start << "-" << n_steps << ") is not steady:";
        const std::pair<const char *, const Trend *> trends[3] = {
          {"phi", &window.phi}, {"P", &window.P}, {"mu", &window.mu}};
        for (const auto &[name, t] : trends)
          if (!t->steady)
            msg << ' ' << name << " drifts by " << t->drift << " +- " << t->error << ';';
        msg << " run longer (Integration/Number of steps, Preparation strain)";
        std::cerr << msg.str() << std::endl;
      }
    log << "granulo dem: " << n_steps - start_step << " steps in " << std::setprecision(4) << wall
        << " s; steady";
    if (j["steady"].contains("mu"))
      log << " mu = " << j["steady"]["mu"]["mean"].get<double>() << " +- "
          << j["steady"]["mu"]["error"].get<double>() << ",";
    log << " phi = " << j["steady"]["phi"]["mean"].get<double>() << " +- "
        << j["steady"]["phi"]["error"].get<double>();
    if (j.contains("walls"))
      for (const auto &w : j["walls"])
        log << "; " << w["name"].get<std::string>()
            << " wall stress ratio = " << w["stress_ratio"]["mean"].get<double>() << " +- "
            << w["stress_ratio"]["error"].get<double>();
    log << '\n';
    return true;
  }
} // namespace granulo::dem
