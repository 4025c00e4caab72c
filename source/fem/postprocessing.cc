#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_out_rotation.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <granulo/core/output_directory.h>
#include <granulo/fem/derived_fields.h>
#include <granulo/fem/point_location.h>
#include <granulo/fem/postprocessing.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace granulo::fem::postprocessing
{
  using namespace dealii;

  template <int dim>
  std::map<std::string, double> wall_loads(const DiscreteProblem<dim> &problem)
  {
    const auto &params = problem.parameters();
    const auto &fe     = problem.fe();
    Vector<double> R(problem.dofs().n_dofs());
    // On a refined mesh the residual of a hanging node belongs to its
    // masters (some of them on a wall): it is condensed with the
    // hanging-node constraints alone, so that the free dofs' residual is the
    // one Newton drove to zero and the walls get the rest.
    const auto &hanging = problem.iterate_constraints();
    problem.physics_of().template assemble<SparseMatrix<double>>(
      problem.dofs(), fe, problem.solution(),
      hanging.n_constraints() > 0 ? &hanging : nullptr, nullptr, R,
      static_cast<const Vector<double> *>(nullptr), problem.rigid_lift());
    const FEValuesExtractors::Scalar omega(omega_component);
    const double factor =
      params.coordinate_system == CoordinateSystem::axisymmetric ? 2. * M_PI :
                                                                   1.;
    // Each wall dof's reaction counts once, for the first wall that lists
    // it (a corner dof is on two walls): the reactions of all walls then
    // sum to minus the residual of the free dofs, zero at convergence.
    std::map<std::string, double> loads;
    std::vector<bool>             counted(R.size(), false);
    for (const auto &w : problem.scene_of().walls())
      {
        const IndexSet wall_dofs = DoFTools::extract_boundary_dofs(
          problem.dofs(), fe.component_mask(omega),
          {types::boundary_id(w.second)});
        double sum = 0;
        for (const auto i : wall_dofs)
          if (!counted[i])
            {
              sum += R[i];
              counted[i] = true;
            }
        loads[w.first] = factor * sum;
      }
    return loads;
  }

  template <int dim>
  PointValues point_values(const DiscreteProblem<dim> &problem,
                           const Point<dim>           &p)
  {
    const MappingQ1<dim> mapping;
    CellFields<dim>      fields(problem.physics_of(), problem.fe(),
                           problem.rigid_velocity());
    std::vector<PointValues> values;
    const auto evaluate_at = [&](const auto &cell, const Point<dim> &unit) {
      FEValues<dim> fe_values(mapping, problem.fe(), Quadrature<dim>(unit),
                              update_values | update_gradients |
                                update_quadrature_points);
      fe_values.reinit(cell);
      fields.evaluate(cell, fe_values, problem.solution(),
                      problem.rigid_lift(), values);
      return values[0];
    };
    if constexpr (dim == 2)
      {
        // as the distributed solver does (point_location.h): the mean over
        // the finest cells that hold the point
        const auto mean = point_location::mean_over_finest_cells<dim>(
          problem.dofs(), std::vector<Point<dim>>{p}, MPI_COMM_SELF,
          [&](const point_location::CellPoint<dim> &c) {
            return evaluate_at(c.cell, c.unit);
          });
        AssertThrow(mean[0].has_value(),
                    ExcMessage("a point of a profile lies outside the mesh"));
        return *mean[0];
      }
    // 1D: the cell of VectorTools::point_value
    const auto cell_point =
      GridTools::find_active_cell_around_point(mapping, problem.dofs(), p);
    AssertThrow(cell_point.first.state() == IteratorState::valid,
                ExcMessage("a point of a profile lies outside the mesh"));
    return evaluate_at(cell_point.first, GeometryInfo<dim>::project_to_unit_cell(
                                           cell_point.second));
  }

  template <int dim>
  std::vector<PointValues> profile(const DiscreteProblem<dim> &problem)
  {
    const auto &fe       = problem.fe();
    std::vector<std::pair<double, PointValues>> samples;
    const unsigned int p = fe.degree;
    CellFields<dim>    fields(problem.physics_of(), fe,
                           problem.rigid_velocity());
    std::vector<PointValues> values;

    auto collect = [&](const auto &cell, const FEValuesBase<dim> &fe_values) {
      fields.evaluate(cell, fe_values, problem.solution(),
                      problem.rigid_lift(), values);
      for (unsigned int q = 0; q < values.size(); ++q)
        samples.emplace_back(fe_values.quadrature_point(q)[0], values[q]);
    };

    if constexpr (dim == 1)
      {
        const QIterated<dim> points(QTrapezoid<1>(), p);
        FEValues<dim>        fe_values(fe, points,
                                update_values | update_gradients |
                                  update_quadrature_points);
        for (const auto &cell : problem.dofs().active_cell_iterators())
          {
            fe_values.reinit(cell);
            collect(cell, fe_values);
          }
      }
    else
      {
        const unsigned int       boundary = problem.scene_of().profile_boundary();
        const QIterated<dim - 1> points(QTrapezoid<1>(), p);
        FEFaceValues<dim>        fe_values(fe, points,
                                    update_values | update_gradients |
                                      update_quadrature_points);
        for (const auto &cell : problem.dofs().active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == boundary)
              {
                fe_values.reinit(cell, f);
                collect(cell, fe_values);
              }
      }

    // Order along the coordinate and drop the duplicates at shared vertices
    // (gradients there are one-sided; the first one is kept).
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


  namespace
  {
    /// The VTU fields of @p problem's iterate (DerivedFields).
    template <int dim>
    DerivedFields<dim, Vector<double>>
    derived_fields(const DiscreteProblem<dim> &problem)
    {
      return DerivedFields<dim, Vector<double>>(
        problem.physics_of(), problem.fe(), problem.rigid_velocity(),
        problem.parameters().coordinate_system ==
          CoordinateSystem::axisymmetric,
        problem.solution(), problem.rigid_lift());
    }

    /// Writes the patches of @p data_out to STEM.vtu with its STEM.pvd.
    template <typename DataOutType>
    void write_vtu_with_pvd(const DataOutType &data_out,
                            const std::string &directory,
                            const std::string &stem)
    {
      const std::string vtu = stem + ".vtu";
      std::ofstream     out(directory + "/" + vtu);
      data_out.write_vtu(out);
      core::close_checked(out, directory + "/" + vtu);
      const std::string pvd_name = directory + "/" + stem + ".pvd";
      std::ofstream     pvd(pvd_name);
      DataOutBase::write_pvd_record(pvd, {{0., vtu}});
      core::close_checked(pvd, pvd_name);
    }

    /// The (r, z) fields revolved about the z axis (DataOutRotation turns a
    /// 2D domain about its second coordinate): solution_3d.vtu/.pvd.
    void write_rotated_vtu(const DiscreteProblem<2> &problem,
                           const Vector<double>     &solution,
                           const std::string        &directory)
    {
      constexpr unsigned int patches_per_turn = 32;
      DataOutRotation<2>     data_out;
      data_out.attach_dof_handler(problem.dofs());
      data_out.add_data_vector(solution, unknown_names(problem.nonlocal()));
      const auto derived = derived_fields(problem);
      data_out.add_data_vector(solution, derived);
      data_out.build_patches(patches_per_turn);
      write_vtu_with_pvd(data_out, directory, "solution_3d");
    }
  } // namespace

  template <int dim>
  void write_vtu(const DiscreteProblem<dim> &problem, const std::string &directory)
  {
    const auto  &fe = problem.fe();
    DataOut<dim> data_out;
    data_out.attach_dof_handler(problem.dofs());
    const Vector<double> solution = problem.relative_solution();
    data_out.add_data_vector(solution, unknown_names(problem.nonlocal()));
    const auto derived = derived_fields(problem);
    data_out.add_data_vector(solution, derived);
    // refinement level of every cell
    Vector<float> level(problem.dofs().get_triangulation().n_active_cells());
    for (const auto &cell : problem.dofs().active_cell_iterators())
      level[cell->active_cell_index()] = cell->level();
    data_out.add_data_vector(level, "refinement_level",
                             DataOut<dim>::type_cell_data);
    data_out.build_patches(fe.degree);
    write_vtu_with_pvd(data_out, directory, "solution");
    if constexpr (dim == 2)
      if (problem.parameters().output_3d_view &&
          problem.parameters().coordinate_system ==
            CoordinateSystem::axisymmetric)
        write_rotated_vtu(problem, solution, directory);
  }

#define GRANULO_INSTANTIATE(dim)                                              \
  template std::map<std::string, double> wall_loads(                         \
    const DiscreteProblem<dim> &);                                            \
  template PointValues point_values(const DiscreteProblem<dim> &,             \
                                    const Point<dim> &);                      \
  template std::vector<PointValues> profile(const DiscreteProblem<dim> &);    \
  template void write_vtu(const DiscreteProblem<dim> &, const std::string &);
  GRANULO_INSTANTIATE(1)
  GRANULO_INSTANTIATE(2)
#undef GRANULO_INSTANTIATE
} // namespace granulo::fem::postprocessing
