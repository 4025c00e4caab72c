#ifndef GRANULO_DEM_SIMULATION_H
#define GRANULO_DEM_SIMULATION_H

#include <granulo/dem/box.h>
#include <granulo/dem/contact_law.h>
#include <granulo/dem/neighbor_list.h>
#include <granulo/dem/particles.h>

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace granulo::dem
{
  /// Servo of a box height or wall radius on a target normal stress: the
  /// length L dilates with rate dL/dt / L = clamp(gain_rate (sigma - P),
  /// -max_rate, max_rate). The dilation is affine, so the stress answers
  /// within the step; gain_rate = gain d / (k_n dt) corrects the fraction
  /// `gain` of the error per step for a packing of modulus k_n / d.
  struct StressServo
  {
    double target_pressure = 0;
    double gain_rate       = 0;
    double max_rate        = 0;

    double strain_rate(double measured) const
    {
      // Far below the target (a loose packing, a gas) the proportional
      // rate would be tiny: compact at the bounded rate instead.
      if (measured < 0.5 * target_pressure)
        return -max_rate;
      const double r = gain_rate * (measured - target_pressure);
      return r > max_rate ? max_rate : (r < -max_rate ? -max_rate : r);
    }
  };

  /// A rigid set of frozen particles (a rough wall) and how it moves.
  struct WallGroup
  {
    enum class Motion
    {
      /// Constant velocity (zero: a fixed wall; else a moving plate).
      translating,
      /// Rigid rotation about the z axis through (axis_x, axis_y).
      rotating,
      /// Cylinder of radius `radius` about the z axis, radius servoed so
      /// that the radial stress on it is servo.target_pressure.
      radial_servo
    };
    Motion motion   = Motion::translating;
    Vec3   velocity;
    /// translating: the velocity along load_axis (y, or z for the plate of
    /// the bottom-driven annulus) follows Newton's law under the grains,
    /// gravity and the load target_pressure * load_area pushing along
    /// -load_axis.
    bool   load_controlled = false;
    int    load_axis       = 1;
    double target_pressure = 0;
    double load_area       = 0;
    /// Bound on its speed along load_axis of a load-controlled plate (> 0): it keeps the
    /// initial compaction of a loose packing gentle.
    double max_speed = 0;
    double angular_velocity = 0;
    double axis_x = 0, axis_y = 0;
    double      radius = 0, height = 0;
    StressServo servo;

    // Measured after every step (sum over the group, fixed order).
    Vec3   total_force;
    double total_mass  = 0;
    double load_acceleration = 0;
  };

  /// Height servo of a Lees–Edwards box. The controlled stress (positive
  /// in compression, contact plus kinetic part, over the box volume) is
  /// either the mean pressure tr(sigma)/3 (mean_pressure) or the normal
  /// stress sigma_yy on the shear planes. The kinetic part uses the
  /// velocity relative to the imposed shear flow
  /// v_x = shear_rate (y - y_centre).
  struct BoxServo
  {
    bool        active        = false;
    bool        mean_pressure = true;
    StressServo control;
    double      measured_stress = 0;
  };

  /// The particle system and its time integration (velocity Verlet for
  /// translation and rotation, as LAMMPS fix nve/sphere).
  class Simulation
  {
  public:
    Particles              particles;
    Box                    box;
    ContactParameters      contact;
    Vec3                   gravity;
    double                 time_step = 1e-6;
    std::vector<WallGroup> walls;
    BoxServo               servo;
    /// Pairs of load-controlled wall groups (neighbouring rings of a
    /// segmented plate) whose positions along their load axis may differ by
    /// at most load_link_play from where they were built: before every
    /// drift, a pair that would move further apart than that takes the
    /// common, mass-weighted velocity (a perfectly inelastic collision of
    /// two plates at the end of their play, momentum kept), so that no
    /// grain can enter the step between two rings and climb onto the lower
    /// one. Built by the scene (not in checkpoints, like the walls' motions).
    std::vector<std::pair<int, int>> load_links;
    double                           load_link_play = 0;
    /// Per wall group, the mean position along its load axis of its spheres
    /// as built (the offsets are measured from it).
    std::vector<double> load_link_reference;

    std::int64_t step   = 0;
    double       time   = 0;
    /// Accumulated Lees–Edwards strain (integral of the shear rate).
    double strain = 0;
    /// x momentum carried out of the box by particles that crossed a
    /// Lees–Edwards boundary (their velocity jumps by -/+ shear velocity).
    double lees_edwards_momentum = 0;

    NeighborList neighbors;
    /// Per pair of the current step: force on i and torque on j, side by
    /// side, stored at the pair's incoming slot of its partner j
    /// (neighbors.incoming_slot). Written for pairs whose partner is in a
    /// later block (see NeighborList) and, when record_pair_forces is set,
    /// for every contact.
    struct PairForce
    {
      Vec3 force_on_i;
      Vec3 torque_on_j;
    };
    /// Indexed by incoming slot; stale where the pair does not touch.
    std::vector<PairForce> incoming_forces;
    /// Whether the pair touched in the current step, by pair and by incoming
    /// slot. Most listed pairs are within the skin but not touching: for
    /// them neither the history nor incoming_forces are written or read.
    std::vector<std::uint8_t> touching, incoming_touching;
    /// Store every pair force of the next force pass (for contact stresses,
    /// pair_force_on_i); otherwise only those the gather needs. The run
    /// loop sets it for the steps it measures.
    bool record_pair_forces = true;

    bool in_contact(std::size_t pair) const { return touching[pair] != 0; }
    /// Force on i of the pair, valid where in_contact after a force pass
    /// with record_pair_forces.
    const Vec3 &pair_force_on_i(std::size_t pair) const
    {
      return incoming_forces[neighbors.incoming_slot[pair]].force_on_i;
    }

    /// Build the neighbour list and compute the initial forces.
    void initialize(double skin);
    /// One time step.
    void advance();

    /// Current image offsets (depend on the box and the shear offset).
    ImageTable images() const { return make_image_table(box); }

    /// Smallest contact time between two mobile particles, and the
    /// corresponding steps per contact.
    double contact_time() const;

    /// Hash of the full dynamic state, for bit-identity checks.
    std::uint64_t state_hash() const;

    void write_checkpoint(std::ostream &out) const;
    void read_checkpoint(std::istream &in);

  private:
    /// Position and radius side by side (one 32-byte load per partner in
    /// the force kernel), refreshed by the drift and after list builds.
    struct alignas(32) PositionRadius
    {
      double x, y, z, r;
    };
    std::vector<PositionRadius> packed;
    /// Particles of thread @p t of @p nt in the per-particle passes: those
    /// of its contiguous share of the force kernel's blocks, so that every
    /// pass of a step finds its particles in the cache of the core that
    /// wrote them last. Partitions never change results.
    std::pair<std::size_t, std::size_t> thread_particles(int t, int nt) const;
    /// Also lists the wall particles.
    void pack_all();
    /// Indices of the wall particles, for the list build n_builds.
    void list_wall_particles();
    /// Refreshes that list if a build reordered the particles, and keeps a
    /// copy of three per-particle vectors of the wall particles in
    /// wall_saved (put back after the SIMD passes that treat all alike).
    void save_wall_particles(const Vec3 *a, const Vec3 *b, const Vec3 *c);
    std::vector<std::uint32_t> wall_particles;
    std::vector<Vec3>          wall_saved;
    std::uint64_t              wall_list_build = ~0ull;
    std::size_t                wall_list_size  = 0;
    std::vector<double> servo_term;
    /// Per-thread lanes of the force kernel (touching pairs of a chunk of
    /// particles, structure of arrays; `broken`: pairs that stopped touching).
    struct ContactScratch
    {
      static constexpr std::size_t n_fields = 25;
      std::size_t                capacity = 0;
      std::vector<std::uint32_t> pair, broken;
      std::vector<double>        data;
      void reserve(std::size_t n);
    };
    std::vector<ContactScratch> contact_scratch;
    /// initialize() computes forces without a velocity half-kick.
    bool finish_step_forces_only = false;
    /// neighbors.n_builds when `touching` was last reset.
    std::uint64_t touching_build = ~0ull;

    void move_walls_and_box();
    void compute_forces();
  public:
    /// Mean position along its load axis of every wall group's spheres,
    /// minus that at load_link_reference (0 for groups without links).
    std::vector<double> load_link_offsets() const;
    /// Apply load_links to the plates' velocities (called before the drift).
    void limit_load_link_play();
    /// Record load_link_reference from the current positions.
    void set_load_link_reference();
  private:
    /// virial: 0 none, 1 sum f_y d_y, 2 sum f.d (per owner particle, for
    /// the box servo).
    template <class Law, int virial>
    void compute_pair_forces(const Law &law);
    void finish_step();
  };

  /// Sum f(0) + ... + f(n-1) in fixed blocks, independent of the number of
  /// threads, so that reductions are bit-reproducible.
  double deterministic_sum(std::size_t n, const double *values);
} // namespace granulo::dem

#endif
