#include <deal.II/base/quadrature_lib.h>

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/grid_refinement.h>

#include <deal.II/grid/grid_refinement.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/error_estimator.h>

#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/distributed_problem.h>
#include <granulo/fem/mesh_refinement.h>

#include <cmath>

namespace granulo::fem
{
  using namespace dealii;

  namespace mesh_refinement
  {
    namespace
    {
      /// The indicator of error_indicator() for the solution vector @p u
      /// (with ghost entries on a distributed mesh) of @p problem.
      template <int dim, typename ProblemType, typename VectorType>
      Vector<float> indicator(const ProblemType              &problem,
                              const VectorType               &u,
                              const MeshRefinementParameters &parameters)
      {
        const auto           &dofs = problem.dofs();
        const auto           &fe   = problem.fe();
        const QGauss<dim - 1> face_quadrature(fe.degree + 1);
        const unsigned int    n_cells =
          dofs.get_triangulation().n_active_cells();

        // The jumps of grad omega and of grad ln g across the faces. Omega
        // is taken relative to the wall-speed scale so that both parts are
        // dimensionless (ln g is a relative measure of g already).
        auto kelly = [&](const unsigned int component) {
          Vector<float>     eta(n_cells);
          std::vector<bool> mask(fe.n_components(), false);
          mask[component] = true;
          KellyErrorEstimator<dim>::estimate(dofs, face_quadrature, {}, u,
                                             eta, ComponentMask(mask));
          return eta;
        };
        Vector<float> eta = kelly(omega_component);
        eta /= static_cast<float>(problem.velocity_scale());
        if (problem.nonlocal() && parameters.fluidity_weight > 0)
          {
            const Vector<float> eta_h = kelly(h_component);
            const double        w     = parameters.fluidity_weight;
            for (unsigned int k = 0; k < n_cells; ++k)
              eta[k] =
                std::sqrt(eta[k] * eta[k] + w * w * eta_h[k] * eta_h[k]);
          }
        return eta;
      }

      /// The starting mesh is the coarsest; whether any cell is marked.
      template <int dim>
      bool keep_starting_mesh(Triangulation<dim> &mesh)
      {
        bool marked = false;
        for (const auto &cell : mesh.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              if (cell->level() == 0)
                cell->clear_coarsen_flag();
              marked = marked || cell->refine_flag_set() ||
                       cell->coarsen_flag_set();
            }
        return marked;
      }
    } // namespace

    template <int dim>
    Vector<float> error_indicator(const DiscreteProblem<dim>     &problem,
                                  const MeshRefinementParameters &parameters)
    {
      return indicator<dim>(problem, problem.relative_solution(), parameters);
    }

    template <int dim>
    bool refine(DiscreteProblem<dim>           &problem,
                const MeshRefinementParameters &parameters)
    {
      const Vector<float> eta = error_indicator(problem, parameters);
      auto               &mesh = problem.mesh();
      GridRefinement::refine_and_coarsen_fixed_number(
        mesh, eta, parameters.refinement_fraction,
        parameters.coarsening_fraction, parameters.max_cells);
      if (!keep_starting_mesh(mesh))
        return false;
      problem.refine_marked_cells();
      return true;
    }

    template <int dim>
    bool refine(DistributedProblem<dim>        &problem,
                const MeshRefinementParameters &parameters)
    {
      const Vector<float> eta =
        indicator<dim>(problem, problem.ghosted_solution(), parameters);
      auto &mesh = problem.mesh();
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(
        mesh, eta, parameters.refinement_fraction,
        parameters.coarsening_fraction, parameters.max_cells);
      const bool marked = keep_starting_mesh(mesh);
      if (Utilities::MPI::max(marked ? 1 : 0, problem.communicator()) == 0)
        return false;
      problem.refine_marked_cells();
      return true;
    }

    // adaptive refinement is a 2D feature
    template Vector<float> error_indicator(const DiscreteProblem<2> &,
                                           const MeshRefinementParameters &);
    template bool refine(DiscreteProblem<2> &, const MeshRefinementParameters &);
    template bool refine(DistributedProblem<2> &,
                         const MeshRefinementParameters &);
  } // namespace mesh_refinement
} // namespace granulo::fem
