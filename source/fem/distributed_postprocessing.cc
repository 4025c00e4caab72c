#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/numerics/data_out.h>

#include <granulo/core/output_directory.h>
#include <granulo/fem/cell_fields.h>
#include <granulo/fem/derived_fields.h>
#include <granulo/fem/distributed_postprocessing.h>
#include <granulo/fem/distributed_problem.h>
#include <granulo/fem/point_location.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

namespace granulo::fem::distributed_postprocessing
{
  using namespace dealii;

  using point_location::n_fields;
  using point_location::pack;
  using point_location::unpack;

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
    const timing::Scope  scope("point values");
    const MappingQ1<dim> mapping;
    const auto           u = problem.ghosted_iterate();
    CellFields<dim> fields(problem.physics_of(), problem.fe(),
                           problem.rigid_velocity());
    std::vector<PointValues> v;
    return point_location::mean_over_finest_cells<dim>(
      problem.dofs(), points, problem.communicator(),
      [&](const point_location::CellPoint<dim> &c) {
        FEValues<dim> fe_values(mapping, problem.fe(), Quadrature<dim>(c.unit),
                                update_values | update_gradients |
                                  update_quadrature_points);
        fe_values.reinit(c.cell);
        fields.evaluate(c.cell, fe_values, u, problem.ghosted_rigid_lift(), v);
        return v[0];
      });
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
