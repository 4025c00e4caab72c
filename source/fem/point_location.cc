#include <deal.II/base/bounding_box.h>
#include <deal.II/base/geometry_info.h>

#include <deal.II/fe/mapping_q1.h>

#include <granulo/fem/point_location.h>

#include <algorithm>

namespace granulo::fem::point_location
{
  using namespace dealii;

  void pack(const PointValues &v, double *out)
  {
    const double fields[n_fields] = {v.coordinate, v.omega,     v.velocity,
                                     v.g,          v.mu,        v.I,
                                     v.P,          v.gamma_dot, v.phi,
                                     v.mu_pointwise};
    std::copy(fields, fields + n_fields, out);
  }

  PointValues unpack(const double *in)
  {
    PointValues v;
    v.coordinate   = in[0];
    v.omega        = in[1];
    v.velocity     = in[2];
    v.g            = in[3];
    v.mu           = in[4];
    v.I            = in[5];
    v.P            = in[6];
    v.gamma_dot    = in[7];
    v.phi          = in[8];
    v.mu_pointwise = in[9];
    return v;
  }

  template <int dim>
  std::vector<std::vector<CellPoint<dim>>>
  finest_cells_holding(const DoFHandler<dim>         &dof_handler,
                       const std::vector<Point<dim>> &points,
                       const MPI_Comm                 communicator)
  {
    const MappingQ1<dim> mapping;
    const unsigned int   n = points.size();
    std::vector<std::vector<CellPoint<dim>>> found(n);
    std::vector<int>                         finest(n, -1);
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const BoundingBox<dim> box = cell->bounding_box();
        for (unsigned int k = 0; k < n; ++k)
          {
            if (!box.point_inside(points[k], 1e-10))
              continue;
            Point<dim> unit;
            try
              {
                unit = mapping.transform_real_to_unit_cell(cell, points[k]);
              }
            catch (const typename Mapping<dim>::ExcTransformationFailed &)
              {
                continue;
              }
            if (!GeometryInfo<dim>::is_inside_unit_cell(unit, 1e-10))
              continue;
            found[k].push_back(
              {cell, GeometryInfo<dim>::project_to_unit_cell(unit)});
            finest[k] = std::max(finest[k], cell->level());
          }
      }
    Utilities::MPI::max(finest, communicator, finest);
    for (unsigned int k = 0; k < n; ++k)
      found[k].erase(std::remove_if(found[k].begin(), found[k].end(),
                                    [&](const CellPoint<dim> &c) {
                                      return c.cell->level() != finest[k];
                                    }),
                     found[k].end());
    return found;
  }

  template <int dim>
  std::vector<std::optional<PointValues>> mean_over_finest_cells(
    const DoFHandler<dim>                                  &dof_handler,
    const std::vector<Point<dim>>                          &points,
    const MPI_Comm                                          communicator,
    const std::function<PointValues(const CellPoint<dim> &)> &evaluate)
  {
    const auto cells = finest_cells_holding(dof_handler, points, communicator);
    const unsigned int        n = points.size();
    std::vector<double>       sums(n * n_fields, 0.);
    std::vector<unsigned int> counts(n, 0);
    double                    packed[n_fields];
    for (unsigned int k = 0; k < n; ++k)
      for (const auto &c : cells[k])
        {
          pack(evaluate(c), packed);
          for (unsigned int f = 0; f < n_fields; ++f)
            sums[k * n_fields + f] += packed[f];
          ++counts[k];
        }
    Utilities::MPI::sum(sums, communicator, sums);
    Utilities::MPI::sum(counts, communicator, counts);
    std::vector<std::optional<PointValues>> result(n);
    for (unsigned int k = 0; k < n; ++k)
      if (counts[k] > 0)
        {
          for (unsigned int f = 0; f < n_fields; ++f)
            sums[k * n_fields + f] /= counts[k];
          result[k] = unpack(&sums[k * n_fields]);
        }
    return result;
  }

  template std::vector<std::vector<CellPoint<1>>>
  finest_cells_holding(const DoFHandler<1> &, const std::vector<Point<1>> &,
                       MPI_Comm);
  template std::vector<std::vector<CellPoint<2>>>
  finest_cells_holding(const DoFHandler<2> &, const std::vector<Point<2>> &,
                       MPI_Comm);
  template std::vector<std::optional<PointValues>> mean_over_finest_cells(
    const DoFHandler<1> &, const std::vector<Point<1>> &, MPI_Comm,
    const std::function<PointValues(const CellPoint<1> &)> &);
  template std::vector<std::optional<PointValues>> mean_over_finest_cells(
    const DoFHandler<2> &, const std::vector<Point<2>> &, MPI_Comm,
    const std::function<PointValues(const CellPoint<2> &)> &);
} // namespace granulo::fem::point_location
