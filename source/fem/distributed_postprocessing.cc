#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/base/bounding_box.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/data_out.h>

#include <granulo/core/output_directory.h>
#include <granulo/fem/cell_fields.h>
#include <granulo/fem/derived_fields.h>
#include <granulo/fem/distributed_postprocessing.h>
#include <granulo/fem/distributed_problem.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

namespace granulo::fem::distributed_postprocessing
{
  using namespace dealii;

  namespace
  {
    /// PointValues as doubles, for MPI.
    constexpr unsigned int n_fields = 10;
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
      v.coordinate = in[0];
      v.omega      = in[1];
      v.velocity   = in[2];
      v.g          = in[3];
      v.mu         = in[4];
      v.I          = in[5];
      v.P          = in[6];
      v.gamma_dot  = in[7];
      v.phi        = in[8];
      v.mu_pointwise = in[9];
      return v;
    }
  } // namespace

  template <int dim>
  std::map<std::string, double>
  wall_loads(const DistributedProblem<dim> &problem)
  {
    // As postprocessing::wall_loads: the residual condensed with the
    // hanging-node constraints, each wall dof's reaction counted once (for
    // the first wall that lists it), summed over the processes.
    const auto &params = problem.parameters();
    const auto &fe     = problem.fe();
    const auto  comm   = problem.communicator();
    const auto  u      = problem.ghosted_iterate();
    typename DistributedProblem<dim>::DistributedVector R(problem.owned_dofs(),
                                                          comm);
    problem.physics_of().template assemble<TrilinosWrappers::SparseMatrix>(
      problem.dofs(), fe, u, &problem.iterate_constraints(), nullptr, R,
      static_cast<const typename DistributedProblem<dim>::DistributedVector *>(
        nullptr),
      problem.ghosted_rigid_lift());
    R.compress(VectorOperation::add);
    const FEValuesExtractors::Scalar omega(omega_component);
    const double factor =
      params.coordinate_system == CoordinateSystem::axisymmetric ? 2. * M_PI :
                                                                   1.;
    const auto &owned = problem.owned_dofs();
    const auto  first = owned.n_elements() > 0 ? *owned.begin() : 0;
    std::map<std::string, double> loads;
    std::vector<bool>             counted(owned.n_elements(), false);
    for (const auto &w : problem.scene_of().walls())
      {
        const IndexSet wall_dofs = DoFTools::extract_boundary_dofs(
          problem.dofs(), fe.component_mask(omega),
          {types::boundary_id(w.second)});
        double sum = 0;
        for (const auto i : wall_dofs)
          if (owned.is_element(i) && !counted[i - first])
            {
              sum += R[i];
              counted[i - first] = true;
            }
        loads[w.first] = factor * Utilities::MPI::sum(sum, comm);
      }
    return loads;
  }


  template <int dim>
  std::vector<std::optional<PointValues>>
  point_values(const DistributedProblem<dim> &problem,
               const std::vector<Point<dim>> &points)
  {
    const auto                  &fe   = problem.fe();
    const auto                   comm = problem.communicator();
    const MappingQ1<dim>         mapping;
    const auto                   u = problem.ghosted_iterate();
    const unsigned int           n = points.size();
    const unsigned int n_processes = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int me          = Utilities::MPI::this_mpi_process(comm);
    // the lowest process that holds a point (owned or ghost cell) gives
    // its values, the others 0: a sum is then the owner's values
    std::vector<unsigned int> holder(n, n_processes);
    // the search of the serial point values (VectorTools::point_value),
    // so that a point on a face is taken from the same cell; but only for
    // a point in the bounding box of one of this process's cells (owned or
    // ghost): deal.II's searches (also GridTools::Cache's) look through
    // every cell before they give up on a point that another process
    // holds (ms per point)
    std::optional<timing::Scope> s1(std::in_place, "point values/search");
    std::vector<BoundingBox<dim>> boxes;
    for (const auto &cell : problem.dofs().active_cell_iterators())
      if (!cell->is_artificial())
        boxes.push_back(cell->bounding_box());
    std::vector<
      std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>>
      cells(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        if (std::none_of(boxes.begin(), boxes.end(), [&](const auto &box) {
              return box.point_inside(points[k], 1e-10);
            }))
          continue;
        try
          {
            cells[k] = GridTools::find_active_cell_around_point(
              mapping, problem.dofs(), points[k]);
          }
        catch (const std::exception &)
          {
            continue; // not in this process's part of the mesh
          }
        if (cells[k].first.state() == IteratorState::valid &&
            !cells[k].first->is_artificial())
          holder[k] = me;
      }
    s1.emplace("point values/evaluate");
    MPI_Allreduce(MPI_IN_PLACE, holder.data(), static_cast<int>(n),
                  MPI_UNSIGNED, MPI_MIN, comm);
    std::vector<double> values(n * n_fields, 0.);
    CellFields<dim>     fields(problem.physics_of(), fe,
                           problem.rigid_velocity());
    std::vector<PointValues> v;
    for (unsigned int k = 0; k < n; ++k)
      if (holder[k] == me)
        {
          const Quadrature<dim> q(
            GeometryInfo<dim>::project_to_unit_cell(cells[k].second));
          FEValues<dim> fe_values(mapping, fe, q,
                                  update_values | update_gradients |
                                    update_quadrature_points);
          fe_values.reinit(cells[k].first);
          fields.evaluate(cells[k].first, fe_values, u,
                          problem.ghosted_rigid_lift(), v);
          pack(v[0], &values[k * n_fields]);
        }
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()),
                  MPI_DOUBLE, MPI_SUM, comm);
    std::vector<std::optional<PointValues>> result(n);
    for (unsigned int k = 0; k < n; ++k)
      if (holder[k] < n_processes)
        result[k] = unpack(&values[k * n_fields]);
    return result;
  }

  template <int dim>
  PointValues point_values(const DistributedProblem<dim> &problem,
                           const Point<dim>              &p)
  {
    const auto values = point_values(problem, std::vector<Point<dim>>{p});
    AssertThrow(values[0].has_value(),
                ExcMessage("a point of a profile lies outside the mesh"));
    return *values[0];
  }

  template <int dim>
  std::vector<PointValues> profile(const DistributedProblem<dim> &problem)
  {
    const timing::Scope scope("profile");
    const auto &fe = problem.fe();
    const auto  u  = problem.ghosted_iterate();
    const unsigned int       boundary = problem.scene_of().profile_boundary();
    const QIterated<dim - 1> points(QTrapezoid<1>(), fe.degree);
    FEFaceValues<dim>        fe_values(fe, points,
                                update_values | update_gradients |
                                  update_quadrature_points);
    CellFields<dim>          fields(problem.physics_of(), fe,
                           problem.rigid_velocity());
    std::vector<PointValues> v;
    // this process's samples: r, then the fields
    std::vector<double> local;
    for (const auto &cell : problem.dofs().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              cell->face(f)->boundary_id() == boundary)
            {
              fe_values.reinit(cell, f);
              fields.evaluate(cell, fe_values, u, problem.ghosted_rigid_lift(),
                              v);
              for (unsigned int q = 0; q < v.size(); ++q)
                {
                  local.push_back(fe_values.quadrature_point(q)[0]);
                  double packed[n_fields];
                  pack(v[q], packed);
                  local.insert(local.end(), packed, packed + n_fields);
                }
            }
    std::vector<std::pair<double, PointValues>> samples;
    for (const auto &part :
         Utilities::MPI::all_gather(problem.communicator(), local))
      for (std::size_t k = 0; k + n_fields < part.size() + 1;
           k += n_fields + 1)
        samples.emplace_back(part[k], unpack(&part[k + 1]));
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto &a, const auto &b) { return a.first < b.first; });
    std::vector<PointValues> result;
    if (samples.empty())
      return result;
    const double length = samples.back().first - samples.front().first;
    for (const auto &s : samples)
      if (result.empty() ||
          s.first - result.back().coordinate > 1e-12 * length)
        result.push_back(s.second);
    return result;
  }

  template <int dim>
  void write_vtu(const DistributedProblem<dim> &problem,
                 const std::string             &directory)
  {
    const auto  &fe = problem.fe();
    const auto   u  = problem.ghosted_solution();
    const auto   iterate = problem.ghosted_iterate();
    DataOut<dim> data_out;
    data_out.attach_dof_handler(problem.dofs());
    data_out.add_data_vector(u, postprocessing::unknown_names(problem.nonlocal()));
    const postprocessing::DerivedFields<
      dim, typename DistributedProblem<dim>::DistributedVector>
      derived(problem.physics_of(), fe, problem.rigid_velocity(),
              problem.parameters().coordinate_system ==
                CoordinateSystem::axisymmetric,
              iterate, problem.ghosted_rigid_lift());
    data_out.add_data_vector(u, derived);
    const auto   &mesh = problem.dofs().get_triangulation();
    Vector<float> level(mesh.n_active_cells()), subdomain(mesh.n_active_cells());
    for (const auto &cell : problem.dofs().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          level[cell->active_cell_index()]     = cell->level();
          subdomain[cell->active_cell_index()] = cell->subdomain_id();
        }
    data_out.add_data_vector(level, "refinement_level",
                             DataOut<dim>::type_cell_data);
    data_out.add_data_vector(subdomain, "mpi_rank",
                             DataOut<dim>::type_cell_data);
    data_out.build_patches(fe.degree);
    data_out.write_vtu_in_parallel(directory + "/solution.vtu",
                                   problem.communicator());
    if (Utilities::MPI::this_mpi_process(problem.communicator()) == 0)
      {
        std::ofstream pvd(directory + "/solution.pvd");
        DataOutBase::write_pvd_record(pvd, {{0., std::string("solution.vtu")}});
        core::close_checked(pvd, directory + "/solution.pvd");
      }
  }

  template std::map<std::string, double>
  wall_loads(const DistributedProblem<2> &);
  template PointValues point_values(const DistributedProblem<2> &,
                                    const Point<2> &);
  template std::vector<std::optional<PointValues>>
  point_values(const DistributedProblem<2> &, const std::vector<Point<2>> &);
  template std::vector<PointValues> profile(const DistributedProblem<2> &);
  template void write_vtu(const DistributedProblem<2> &, const std::string &);
} // namespace granulo::fem::distributed_postprocessing
