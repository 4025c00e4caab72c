#ifndef GRANULO_DEM_NEIGHBOR_LIST_H
#define GRANULO_DEM_NEIGHBOR_LIST_H

#include <granulo/dem/box.h>
#include <granulo/dem/particles.h>

#include <cstdint>
#include <vector>

namespace granulo::dem
{
  /// Half Verlet list (each pair once, stored with its lower index as i),
  /// built from a cell grid with a skin and kept until some particle has
  /// moved more than half the skin. Each pair carries its tangential spring
  /// (contact history) and the periodic image of its partner.
  ///
  /// Deterministic force sums: the particles are cut into blocks of
  /// consecutive indices holding about block_pairs pairs each (a function
  /// of the list only, never of the thread count). One thread evaluates a
  /// block in pair order and adds each pair force directly to i and, when
  /// j is in the same block, to j. A pair whose partner lies in a later
  /// block writes its force into a buffer at the partner's incoming slot;
  /// particle j adds those (its first incoming slots, in pair order) after
  /// all blocks are done. Every sum is thus in an order fixed by the list:
  /// results are bit-identical for any number of threads.
  struct NeighborList
  {
    /// Pairs of particle i are [first[i], first[i+1]).
    std::vector<std::uint32_t> first;
    std::vector<std::uint32_t> partner;
    std::vector<std::uint8_t>  image;
    std::vector<Vec3>          history;
    /// Pairs in which the particle is the partner j, in pair order.
    std::vector<std::uint32_t> incoming_first, incoming_pair;
    /// Inverse of incoming_pair: incoming_pair[incoming_slot[q]] == q.
    std::vector<std::uint32_t> incoming_slot;
    /// Particle i of each pair (first[owner[q]] <= q < first[owner[q] + 1]).
    std::vector<std::uint32_t> owner;
    /// Blocks of particles [block_first[b], block_first[b+1]).
    std::vector<std::uint32_t> block_first;
    /// Incoming slots of particle j from pairs of earlier blocks:
    /// [incoming_first[j], incoming_cross_end[j]).
    std::vector<std::uint32_t> incoming_cross_end;
    /// Particles with any such slot, ascending.
    std::vector<std::uint32_t> cross_particles;
    static constexpr std::uint32_t block_pairs = 8192;

    /// State at the last build, for the displacement criterion.
    std::vector<Vec3> reference_position;
    double            reference_shear_offset = 0;
    double            reference_height       = 0;
    double            reference_time         = 0;
    /// Largest interaction range 2 r_max (set at build).
    double            range                  = 0;
    double            skin                   = 0;
    std::uint64_t     n_builds               = 0;

    std::size_t n_pairs() const { return partner.size(); }

    /// Per-thread build buffers (not part of the state).
    std::vector<std::vector<std::uint32_t>> scratch_partner;
    std::vector<std::vector<std::uint8_t>>  scratch_image;
  };

  /// Wrap particles into the periodic box (applying the Lees–Edwards jump),
  /// sort them by cell, and rebuild @p list, carrying the tangential springs
  /// of existing contacts over to the new list (matched by particle id).
  /// Adds the x momentum carried across Lees–Edwards boundaries to
  /// @p carried_momentum when given.
  void rebuild_neighbor_list(Particles &particles, Box &box,
                             NeighborList &list, double time,
                             double *carried_momentum = nullptr);

  /// Displacement of particle @p i since the last build, less the affine
  /// part of the imposed deformation (Lees–Edwards streaming, servo
  /// dilation of the height): in a sheared box lab-frame displacements are
  /// large, but a pair approaches only by its non-affine motion plus the
  /// shear rate times its separation.
  inline Vec3 non_affine_displacement(const NeighborList &list, const Box &box,
                                      const Vec3 &x, std::size_t i, double time)
  {
    const Vec3 &x0 = list.reference_position[i];
    Vec3        d  = x - x0;
    if (box.lees_edwards)
      {
        const double y_mid = box.lo.y + 0.5 * list.reference_height;
        d.x -= box.shear_rate * (x0.y - y_mid) * (time - list.reference_time);
        d.y -= (x0.y - box.lo.y) * (box.length.y / list.reference_height - 1.0);
      }
    return d;
  }

  /// Build the arrays derived from first and partner: owner,
  /// incoming_first, incoming_pair, incoming_slot, the blocks and
  /// incoming_cross_end.
  void build_incoming(NeighborList &list, std::size_t n_particles);

  /// True when a pair may have come within the interaction range since the
  /// last build: twice the largest non-affine displacement plus the affine
  /// approach of pairs within range (shear strain and dilation since the
  /// build times range plus two skins) exceeds the skin.
  bool neighbor_list_is_stale(const NeighborList &list, const Box &box,
                              double max_displacement, double time);

  /// Periodic-image-aware separation x_i - x_j of the pair at @p pair.
  inline Vec3 pair_separation(const Particles &p, const NeighborList &list,
                              const ImageTable &images, std::uint32_t i,
                              std::uint32_t pair)
  {
    return p.position[i] - p.position[list.partner[pair]] -
           images[list.image[pair]].position;
  }
} // namespace granulo::dem

#endif
