// Cell-grid construction of the half Verlet list, with Lees–Edwards images.

#include <granulo/core/input_error.h>
#include <granulo/dem/neighbor_list.h>

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace granulo::dem
{
  namespace
  {
    /// std::nearbyint (round half to even in the default rounding mode) for
    /// |x| < 2^51, inline instead of a libm call: adding and subtracting
    /// 1.5 * 2^52 rounds to an integer. Needs strict IEEE evaluation (no
    /// -ffast-math), as everywhere in this code.
    inline int round_to_int(double x)
    {
      constexpr double magic = 6755399441055744.0; // 1.5 * 2^52
      return static_cast<int>((x + magic) - magic);
    }

    /// Lees–Edwards jumps happen here only, at list builds: between builds
    /// particles may leave the box by less than the skin, which keeps every
    /// stored pair image valid. Returns the x momentum carried across.
    double wrap_into_box(Particles &p, Box &box)
    {
      double     carried = 0;
      const Vec3 L       = box.length;
      if (box.lees_edwards)
        box.shear_offset -= std::floor(box.shear_offset / L.x) * L.x;
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          Vec3 &x = p.position[i];
          if (box.periodic[1])
            {
              while (x.y >= box.lo.y + L.y)
                {
                  x.y -= L.y;
                  if (box.lees_edwards)
                    {
                      x.x -= box.shear_offset;
                      p.velocity[i].x -= box.shear_velocity();
                      carried += p.mass[i] * box.shear_velocity();
                    }
                }
              while (x.y < box.lo.y)
                {
                  x.y += L.y;
                  if (box.lees_edwards)
                    {
                      x.x += box.shear_offset;
                      p.velocity[i].x += box.shear_velocity();
                      carried -= p.mass[i] * box.shear_velocity();
                    }
                }
            }
          for (int k : {0, 2})
            if (box.periodic[k])
              {
                double &c = x[k];
                c -= std::floor((c - box.lo[k]) / L[k]) * L[k];
                if (c >= box.lo[k] + L[k]) // rounding of the line above
                  c = box.lo[k];
              }
        }
      return carried;
    }

    struct Grid
    {
      int    n[3];
      double lo[3];
      double inv_size[3];

      int coordinate(int k, double x) const
      {
        const int c = static_cast<int>(std::floor((x - lo[k]) * inv_size[k]));
        return std::clamp(c, 0, n[k] - 1);
      }
      std::size_t index(int cx, int cy, int cz) const
      {
        return (static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx;
      }
    };

    Grid make_grid(const Particles &p, const Box &box, double cell_size)
    {
      Grid         g;
      const double n_particles = static_cast<double>(p.size());
      double       lo[3], extent[3];
      for (int k = 0; k < 3; ++k)
        {
          if (box.periodic[k])
            {
              lo[k]     = box.lo[k];
              extent[k] = box.length[k];
            }
          else
            {
              double a = 1e300, b = -1e300;
              for (const auto &x : p.position)
                {
                  a = std::min(a, x[k]);
                  b = std::max(b, x[k]);
                }
              lo[k]     = a;
              extent[k] = std::max(b - a, 1e-300);
            }
        }
      // Sparse scenes (a few spheres in a large open box) would otherwise
      // allocate huge grids: grow the cells until there are few per sphere.
      for (;;)
        {
          double total = 1;
          for (int k = 0; k < 3; ++k)
            {
              int n = static_cast<int>(std::floor(extent[k] / cell_size));
              n     = std::max(n, 1);
              // A periodic direction with fewer than three cells would see
              // the same cell twice in the stencil: use one cell instead.
              if (box.periodic[k] && n < 3)
                n = 1;
              g.n[k] = n;
              total *= n;
            }
          if (total <= 4 * n_particles + 1000)
            break;
          cell_size *= 1.25;
        }
      for (int k = 0; k < 3; ++k)
        {
          g.lo[k]       = lo[k];
          g.inv_size[k] = g.n[k] / extent[k];
        }
      return g;
    }

    struct OldContact
    {
      std::uint32_t i, j;
      Vec3          history;
    };
  } // namespace

  void rebuild_neighbor_list(Particles &particles, Box &box,
                             NeighborList &list, double time,
                             double *carried_momentum)
  {
    list.reference_time = time;
    const std::size_t n = particles.size();
    const double      carried = wrap_into_box(particles, box);
    if (carried_momentum)
      *carried_momentum += carried;

    double r_max = 0;
    for (double r : particles.radius)
      r_max = std::max(r_max, r);
    const double skin = list.skin;
    const Grid   grid = make_grid(particles, box, 2 * r_max + skin);
    if (box.lees_edwards && grid.n[1] < 3)
      throw core::InputError(
        "Lees-Edwards box too small: its height must hold at least three "
        "neighbour cells (3 x (largest diameter + skin))");

    // Counting sort of the particles by cell: cells become contiguous index
    // ranges and neighbours close in memory.
    const std::size_t          n_cells = static_cast<std::size_t>(grid.n[0]) * grid.n[1] * grid.n[2];
    std::vector<std::uint32_t> cell_start(n_cells + 1, 0);
    std::vector<std::uint32_t> cell_of(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      {
        const Vec3 &x = particles.position[i];
        cell_of[i]    = static_cast<std::uint32_t>(
          grid.index(grid.coordinate(0, x.x), grid.coordinate(1, x.y),
                     grid.coordinate(2, x.z)));
      }
    for (std::size_t i = 0; i < n; ++i)
      ++cell_start[cell_of[i] + 1];
    for (std::size_t c = 0; c < n_cells; ++c)
      cell_start[c + 1] += cell_start[c];
    std::vector<std::uint32_t> order(n), new_index(n);
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        {
          const std::uint32_t k = fill[cell_of[i]]++;
          order[k]              = static_cast<std::uint32_t>(i);
          new_index[i]          = k;
        }
    }

    // Springs of current contacts (nonzero history), by the new indices of
    // the pair (i < j) and oriented for that order.
    std::vector<OldContact> old_contacts;
    if (!list.partner.empty())
      {
        std::vector<std::vector<OldContact>> found(static_cast<std::size_t>(omp_get_max_threads()));
        const std::size_t n_old = list.first.size() - 1;
#pragma omp parallel
        {
          auto &mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n_old; ++i)
            for (std::uint32_t p = list.first[i]; p < list.first[i + 1]; ++p)
              if (norm_square(list.history[p]) != 0)
                {
                  const std::uint32_t a = new_index[i], b = new_index[list.partner[p]];
                  if (a < b)
                    mine.push_back({a, b, list.history[p]});
                  else
                    mine.push_back({b, a, -list.history[p]});
                }
        }
        for (const auto &v : found)
          old_contacts.insert(old_contacts.end(), v.begin(), v.end());
      }

    particles.permute(order);
    std::vector<std::uint32_t> cell_of_sorted(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k)
      cell_of_sorted[k] = cell_of[order[k]];

    const Vec3   L        = box.length;
    const double offset   = box.shear_offset;
    const auto  &pos      = particles.position;
    const auto  &rad      = particles.radius;
    const auto  &group    = particles.wall_group;

    // Visit every candidate partner j > i of particle i within range, with
    // its image code.
    auto visit = [&](std::size_t i, auto &&take) {
      const Vec3 xi  = pos[i];
      const int  cyi = grid.coordinate(1, xi.y);
      const int  czi = grid.coordinate(2, xi.z);
      const bool i_frozen = group[i] != free_particle;
      const std::size_t own_cell = cell_of_sorted[i];

      auto axis_cells = [&](int k, int centre, int *cells) {
        int m = 0;
        if (grid.n[k] == 1)
          cells[m++] = 0;
        else
          for (int dc = -1; dc <= 1; ++dc)
            {
              int c = centre + dc;
              if (box.periodic[k])
                c = (c + grid.n[k]) % grid.n[k];
              else if (c < 0 || c >= grid.n[k])
                continue;
              cells[m++] = c;
            }
        return m;
      };

      int ys[3], zs[3];
      const int n_y = axis_cells(1, cyi, ys);
      const int n_z = axis_cells(2, czi, zs);
      for (int a = 0; a < n_y; ++a)
        {
          // Rows across the Lees–Edwards boundary: the partner image is
          // shifted by the offset, so look around x_i -/+ offset.
          double x_centre = xi.x;
          if (box.lees_edwards && grid.n[1] > 1)
            {
              const bool crossed_down = (cyi == 0 && ys[a] == grid.n[1] - 1);
              const bool crossed_up   = (cyi == grid.n[1] - 1 && ys[a] == 0);
              if (crossed_down)
                x_centre = xi.x + offset;
              else if (crossed_up)
                x_centre = xi.x - offset;
              x_centre -= std::floor((x_centre - box.lo.x) / L.x) * L.x;
            }
          int       xs[3];
          const int n_x = axis_cells(0, grid.coordinate(0, x_centre), xs);
          for (int b = 0; b < n_z; ++b)
            for (int c = 0; c < n_x; ++c)
              {
                // Particles are sorted by cell: cells before that of i hold
                // only j < i, which this half list does not keep.
                const std::size_t cell = grid.index(xs[c], ys[a], zs[b]);
                if (cell < own_cell)
                  continue;
                const std::uint32_t j_begin =
                  cell == own_cell ? static_cast<std::uint32_t>(i + 1) : cell_start[cell];
                for (std::uint32_t j = j_begin; j < cell_start[cell + 1]; ++j)
                  {
                    if (i_frozen && group[j] != free_particle)
                      continue;
                    Vec3 d  = xi - pos[j];
                    int  nx = 0, ny = 0, nz = 0;
                    if (box.periodic[1])
                      {
                        ny = round_to_int(d.y / L.y);
                        d.y -= ny * L.y;
                        if (box.lees_edwards)
                          d.x -= ny * offset;
                      }
                    if (box.periodic[0])
                      {
                        nx = round_to_int(d.x / L.x);
                        d.x -= nx * L.x;
                      }
                    if (box.periodic[2])
                      {
                        nz = round_to_int(d.z / L.z);
                        d.z -= nz * L.z;
                      }
                    const double rc = rad[i] + rad[j] + skin;
                    if (norm_square(d) < rc * rc)
                      take(j, image_code(nx, ny, nz));
                  }
              }
        }
    };

    // Without Lees-Edwards, and with at least three cells along every
    // periodic direction, the image of a partner follows from the wrap of
    // its cell index (it is the nearest image of every pair within range):
    // the stencil and its image shifts are then set per cell, not computed
    // per candidate. Same list either way.
    bool fixed_images = !box.lees_edwards;
    for (int k = 0; k < 3; ++k)
      fixed_images &= !box.periodic[k] || grid.n[k] >= 3;

    // One pass: each thread scans a contiguous range of particles into its
    // own buffer; the buffers are concatenated in range order, so the list
    // is the same for any number of threads.
    std::vector<std::uint32_t> &first = list.first;
    first.assign(n + 1, 0);
    std::vector<std::size_t> range_start;
#pragma omp parallel
    {
#pragma omp single
      {
        const int nt = omp_get_num_threads();
        list.scratch_partner.resize(nt);
        list.scratch_image.resize(nt);
        range_start.assign(nt + 1, 0);
        for (int t = 0; t <= nt; ++t)
          range_start[t] = n * t / nt;
      }
      const int t       = omp_get_thread_num();
      auto     &partner = list.scratch_partner[t];
      auto     &image   = list.scratch_image[t];
      partner.clear();
      image.clear();
      if (fixed_images)
        {
          // The stencil of a cell, with each neighbour cell's image (from
          // the wrap of its index), in the order visit() takes them;
          // neighbouring cells of a row with the same image are one range
          // of particles (they are sorted by cell).
          struct StencilRange
          {
            std::uint32_t begin_cell, end_cell; // [begin_cell, end_cell)
            std::uint8_t  code;
            Vec3          shift;
          };
          StencilRange stencil[27];
          int          n_stencil    = 0;
          std::size_t  stencil_cell = ~std::size_t(0);
          std::size_t  bound        = 0;
          std::size_t  size         = 0;
          for (std::size_t i = range_start[t]; i < range_start[t + 1]; ++i)
            {
              const std::size_t own_cell = cell_of_sorted[i];
              if (own_cell != stencil_cell)
                {
                  stencil_cell = own_cell;
                  n_stencil    = 0;
                  const int centre[3] = {static_cast<int>(own_cell % grid.n[0]),
                                         static_cast<int>(own_cell / grid.n[0] % grid.n[1]),
                                         static_cast<int>(own_cell / grid.n[0] / grid.n[1])};
                  int cells[3][3], wraps[3][3], n_axis[3];
                  for (int k = 0; k < 3; ++k)
                    {
                      n_axis[k] = 0;
                      if (grid.n[k] == 1)
                        {
                          cells[k][0] = 0;
                          wraps[k][0] = 0;
                          n_axis[k]   = 1;
                          continue;
                        }
                      for (int dc = -1; dc <= 1; ++dc)
                        {
                          int c = centre[k] + dc, w = 0;
                          if (box.periodic[k])
                            {
                              if (c < 0)
                                c += grid.n[k], w = -1;
                              else if (c >= grid.n[k])
                                c -= grid.n[k], w = 1;
                            }
                          else if (c < 0 || c >= grid.n[k])
                            continue;
                          cells[k][n_axis[k]]   = c;
                          wraps[k][n_axis[k]++] = w;
                        }
                    }
                  bound = 0;
                  for (int a = 0; a < n_axis[1]; ++a)
                    for (int b = 0; b < n_axis[2]; ++b)
                      for (int c = 0; c < n_axis[0]; ++c)
                        {
                          const std::size_t cell = grid.index(cells[0][c], cells[1][a], cells[2][b]);
                          if (cell < own_cell)
                            continue;
                          const int nx = wraps[0][c], ny = wraps[1][a], nz = wraps[2][b];
                          const auto code = static_cast<std::uint8_t>(image_code(nx, ny, nz));
                          bound += cell_start[cell + 1] - cell_start[cell];
                          if (n_stencil > 0 && stencil[n_stencil - 1].end_cell == cell &&
                              stencil[n_stencil - 1].code == code)
                            {
                              ++stencil[n_stencil - 1].end_cell;
                              continue;
                            }
                          stencil[n_stencil++] = {static_cast<std::uint32_t>(cell),
                                                  static_cast<std::uint32_t>(cell + 1), code,
                                                  Vec3(nx != 0 ? nx * L.x : 0.0,
                                                       ny != 0 ? ny * L.y : 0.0,
                                                       nz != 0 ? nz * L.z : 0.0)};
                        }
                }
              // Room for every candidate: the appends below are branch free.
              if (partner.size() < size + bound)
                {
                  partner.resize(2 * (size + bound));
                  image.resize(2 * (size + bound));
                }
              std::uint32_t *out_j    = partner.data();
              std::uint8_t  *out_code = image.data();
              const std::size_t before   = size;
              const Vec3        xi       = pos[i];
              const double      ri       = rad[i];
              const bool        i_frozen = group[i] != free_particle;
              for (int e = 0; e < n_stencil; ++e)
                {
                  const StencilRange &sr = stencil[e];
                  const std::uint32_t j_begin =
                    sr.begin_cell == own_cell ? static_cast<std::uint32_t>(i + 1) : cell_start[sr.begin_cell];
                  const std::uint32_t j_end = cell_start[sr.end_cell];
                  for (std::uint32_t j = j_begin; j < j_end; ++j)
                    {
                      Vec3 d = xi - pos[j];
                      d.y -= sr.shift.y;
                      d.x -= sr.shift.x;
                      d.z -= sr.shift.z;
                      const double rc = ri + rad[j] + skin;
                      const bool   take = (norm_square(d) < rc * rc) &
                                        !(i_frozen & (group[j] != free_particle));
                      out_j[size]    = j;
                      out_code[size] = sr.code;
                      size += take;
                    }
                }
              first[i + 1] = static_cast<std::uint32_t>(size - before);
            }
          partner.resize(size);
          image.resize(size);
        }
      else
        for (std::size_t i = range_start[t]; i < range_start[t + 1]; ++i)
          {
            const std::size_t before = partner.size();
            visit(i, [&](std::uint32_t j, int code) {
              partner.push_back(j);
              image.push_back(static_cast<std::uint8_t>(code));
            });
            first[i + 1] = static_cast<std::uint32_t>(partner.size() - before);
          }
    }
    for (std::size_t i = 0; i < n; ++i)
      first[i + 1] += first[i];
    const std::size_t n_pairs = first[n];
    list.partner.resize(n_pairs);
    list.image.resize(n_pairs);
    list.history.resize(n_pairs);
    const int n_ranges = static_cast<int>(range_start.size()) - 1;
#pragma omp parallel for schedule(static)
    for (int t = 0; t < n_ranges; ++t)
      {
        const std::size_t offset = first[range_start[t]];
        std::copy(list.scratch_partner[t].begin(), list.scratch_partner[t].end(),
                  list.partner.begin() + offset);
        std::copy(list.scratch_image[t].begin(), list.scratch_image[t].end(),
                  list.image.begin() + offset);
        std::fill(list.history.begin() + offset,
                  list.history.begin() + offset + list.scratch_partner[t].size(), Vec3());
      }
    // Carry the springs over (each old contact to its pair in the new list,
    // if the pair is still listed).
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < old_contacts.size(); ++c)
      {
        const OldContact &o = old_contacts[c];
        for (std::uint32_t q = first[o.i]; q < first[o.i + 1]; ++q)
          if (list.partner[q] == o.j)
            {
              list.history[q] = o.history;
              break;
            }
      }

    build_incoming(list, n);

    list.reference_position.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      list.reference_position[i] = particles.position[i];
    list.reference_shear_offset = box.shear_offset;
    list.reference_height       = box.length.y;
    list.range                  = 2 * r_max;
    ++list.n_builds;
  }

  void build_incoming(NeighborList &list, std::size_t n)
  {
    const std::size_t n_pairs = list.partner.size();
    list.owner.resize(n_pairs);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      std::fill(list.owner.begin() + list.first[i], list.owner.begin() + list.first[i + 1],
                static_cast<std::uint32_t>(i));
    list.incoming_first.assign(n + 1, 0);
    for (std::size_t p = 0; p < n_pairs; ++p)
      ++list.incoming_first[list.partner[p] + 1];
    for (std::size_t i = 0; i < n; ++i)
      list.incoming_first[i + 1] += list.incoming_first[i];
    list.incoming_pair.resize(n_pairs);
    list.incoming_slot.resize(n_pairs);
    std::vector<std::uint32_t> fill(list.incoming_first.begin(), list.incoming_first.end() - 1);
    for (std::size_t p = 0; p < n_pairs; ++p)
      {
        const std::uint32_t k = fill[list.partner[p]]++;
        list.incoming_pair[k] = static_cast<std::uint32_t>(p);
        list.incoming_slot[p] = k;
      }

    // Blocks of about block_pairs pairs (at least one particle each).
    list.block_first.assign(1, 0);
    for (std::size_t i = 0; i < n; ++i)
      if (list.first[i + 1] - list.first[list.block_first.back()] >= NeighborList::block_pairs)
        list.block_first.push_back(static_cast<std::uint32_t>(i + 1));
    if (list.block_first.back() != n)
      list.block_first.push_back(static_cast<std::uint32_t>(n));
    // Incoming pairs are in pair order, so those from earlier blocks (owner
    // before the block of j) come first.
    list.incoming_cross_end.resize(n);
    const std::size_t n_blocks = list.block_first.size() - 1;
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < n_blocks; ++b)
      for (std::uint32_t j = list.block_first[b]; j < list.block_first[b + 1]; ++j)
        {
          std::uint32_t k = list.incoming_first[j];
          while (k < list.incoming_first[j + 1] &&
                 list.owner[list.incoming_pair[k]] < list.block_first[b])
            ++k;
          list.incoming_cross_end[j] = k;
        }
    list.cross_particles.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (list.incoming_cross_end[j] != list.incoming_first[j])
        list.cross_particles.push_back(static_cast<std::uint32_t>(j));
  }

  bool neighbor_list_is_stale(const NeighborList &list, const Box &box,
                              double max_displacement, double time)
  {
    if (list.first.empty())
      return true;
    double affine = 0;
    if (box.lees_edwards)
      affine = (std::abs(box.shear_rate) * (time - list.reference_time) +
                std::abs(box.length.y / list.reference_height - 1.0)) *
               (list.range + 2 * list.skin);
    return 2 * max_displacement + affine > list.skin;
  }
} // namespace granulo::dem
