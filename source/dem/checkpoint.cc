// Binary checkpoint of the complete dynamic state: particles in their
// current order, the neighbour list with its springs, walls, box and servo.
// Restarting from it continues bit-identically.

#include <granulo/core/input_error.h>
#include <granulo/dem/simulation.h>

#include <istream>
#include <ostream>

namespace granulo::dem
{
  namespace
  {
    constexpr std::uint64_t magic = 0x314b434d454447ull; // "GDEMCK1"

    template <class T>
    void put(std::ostream &out, const T &v)
    {
      out.write(reinterpret_cast<const char *>(&v), sizeof(T));
    }
    template <class T>
    void put(std::ostream &out, const std::vector<T> &v)
    {
      put(out, static_cast<std::uint64_t>(v.size()));
      out.write(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
    }
    template <class T>
    void get(std::istream &in, T &v)
    {
      in.read(reinterpret_cast<char *>(&v), sizeof(T));
      if (!in)
        throw core::InputError("checkpoint is truncated");
    }
    template <class T>
    void get(std::istream &in, std::vector<T> &v)
    {
      std::uint64_t n = 0;
      get(in, n);
      if (n > (1ull << 34))
        throw core::InputError("checkpoint is corrupt");
      v.resize(n);
      in.read(reinterpret_cast<char *>(v.data()), n * sizeof(T));
      if (!in)
        throw core::InputError("checkpoint is truncated");
    }

    template <class Stream, class Sim, class Io>
    void visit_state(Stream &s, Sim &sim, Io &&io)
    {
      auto &p = sim.particles;
      io(s, p.position); io(s, p.velocity); io(s, p.omega);
      io(s, p.force); io(s, p.torque); io(s, p.radius); io(s, p.mass);
      io(s, p.inv_mass); io(s, p.inv_inertia); io(s, p.id); io(s, p.type);
      io(s, p.wall_group);
      io(s, sim.box);
      io(s, sim.walls);
      io(s, sim.servo);
      io(s, sim.step); io(s, sim.time); io(s, sim.strain);
      io(s, sim.lees_edwards_momentum);
      auto &nl = sim.neighbors;
      io(s, nl.first); io(s, nl.partner); io(s, nl.image); io(s, nl.history);
      io(s, nl.incoming_first); io(s, nl.incoming_pair);
      io(s, nl.reference_position); io(s, nl.reference_shear_offset);
      io(s, nl.reference_height); io(s, nl.reference_time); io(s, nl.range);
      io(s, nl.skin); io(s, nl.n_builds);
    }
  } // namespace

  void Simulation::write_checkpoint(std::ostream &out) const
  {
    put(out, magic);
    visit_state(out, *this, [](std::ostream &o, const auto &v) { put(o, v); });
  }

  void Simulation::read_checkpoint(std::istream &in)
  {
    std::uint64_t m = 0;
    get(in, m);
    if (m != magic)
      throw core::InputError("not a granulo DEM checkpoint");
    visit_state(in, *this, [](std::istream &i, auto &v) { get(i, v); });
    if (!neighbors.first.empty())
      build_incoming(neighbors, particles.size());
    // Per-step caches: the next force pass starts afresh.
    pack_all();
    touching_build = ~0ull;
    // The forces are part of the state (the next half kick uses them); the
    // per-pair buffers are rewritten by the next force pass.
  }
} // namespace granulo::dem
