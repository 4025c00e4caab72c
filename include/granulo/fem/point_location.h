#ifndef granulo_fem_point_location_h
#define granulo_fem_point_location_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>

#include <deal.II/dofs/dof_handler.h>

#include <granulo/fem/physics.h>

#include <functional>
#include <optional>
#include <vector>

namespace granulo::fem::point_location
{
  /// PointValues as doubles, for MPI sums and averages.
  constexpr unsigned int n_fields = 10;
  void        pack(const PointValues &v, double *out);
  PointValues unpack(const double *in);

  template <int dim>
  struct CellPoint
  {
    typename dealii::DoFHandler<dim>::active_cell_iterator cell;
    dealii::Point<dim> unit; ///< the point in the cell's unit coordinates
  };

  /// The cells in which a point of a profile (or of mu_wall) is evaluated,
  /// chosen the same way serially and on any number of processes: every
  /// active cell whose closure holds the point (to 1e-10 in unit
  /// coordinates) and whose refinement level is the finest of all such
  /// cells, on all processes of @p communicator. The finest cells because
  /// they resolve the field best (a point on a face between a refined and an
  /// unrefined cell); all of them because cell fields (mu, I, gamma_dot)
  /// jump across faces, and their mean is the one value that does not
  /// depend on which cell a search meets first. Before, serial runs and
  /// 2 ranks took such a point from different cells (the cells' order
  /// differs): mu 2.6e-3 apart at a mid-height point of the coarse
  /// adaptive thesis cell.
  ///
  /// For each point: the locally owned such cells (none if the point is
  /// outside the mesh or held by other processes' cells only).
  template <int dim>
  std::vector<std::vector<CellPoint<dim>>>
  finest_cells_holding(const dealii::DoFHandler<dim>         &dof_handler,
                       const std::vector<dealii::Point<dim>> &points,
                       MPI_Comm                               communicator);

  /// For each point, the mean of @p evaluate over the finest cells that
  /// hold it (finest_cells_holding), over all processes of
  /// @p communicator; empty for a point outside the mesh. @p evaluate is
  /// called for this process's cells only.
  template <int dim>
  std::vector<std::optional<PointValues>> mean_over_finest_cells(
    const dealii::DoFHandler<dim>                          &dof_handler,
    const std::vector<dealii::Point<dim>>                  &points,
    MPI_Comm                                                communicator,
    const std::function<PointValues(const CellPoint<dim> &)> &evaluate);
} // namespace granulo::fem::point_location

#endif
