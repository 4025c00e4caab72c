#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/distributed_problem.h>
#include <granulo/fem/parallel_parameters.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  DistributedProblem<dim>::DistributedProblem(ProblemParameters  &parameters,
                                              const Physics<dim> &physics,
                                              const Scene<dim>   &scene,
                                              const MPI_Comm      communicator)
    : MeshHolder<parallel::distributed::Triangulation<dim>>(
        communicator, Triangulation<dim>::limit_level_difference_at_vertices)
    , DiscreteProblemBase<dim>(parameters, physics, scene)
    , mpi_communicator(communicator)
    , rank(Utilities::MPI::this_mpi_process(communicator))
  {}

  template <int dim>
  void DistributedProblem<dim>::setup()
  {
    const timing::Scope scope("setup/mesh and dofs");
    scene.make_grid(triangulation);
    setup_dofs();
  }

  template <int dim>
  void DistributedProblem<dim>::setup_dofs()
  {
    const timing::Scope scope("setup dofs");
    const unsigned int n_components = nonlocal() ? 2 : 1;
    finite_element = std::make_unique<FESystem<dim>>(
      FE_Q<dim>(params.discretization.degree), n_components);
    const auto &fe = *finite_element;
    dof_handler.reinit(triangulation);
    dof_handler.distribute_dofs(fe);
    locally_owned = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant);
    // the local view of NonlinearProblem's vectors relies on it
    AssertThrow(locally_owned.is_contiguous(),
                ExcMessage("locally owned dofs are not contiguous"));

    hanging_node_constraints.clear();
    hanging_node_constraints.reinit(locally_relevant);
    DoFTools::make_hanging_node_constraints(dof_handler,
                                            hanging_node_constraints);
    hanging_node_constraints.close();

    const FEValuesExtractors::Scalar omega(omega_component);
    update_constraints.clear();
    update_constraints.reinit(locally_relevant);
    update_constraints.merge(hanging_node_constraints);
    for (const auto &w : scene.walls())
      {
        DoFTools::make_zero_boundary_constraints(dof_handler, w.second,
                                                 update_constraints,
                                                 fe.component_mask(omega));
        if (nonlocal() && params.boundary.fluidity_condition ==
                            BoundaryParameters::FluidityCondition::prescribed)
          DoFTools::make_zero_boundary_constraints(
            dof_handler, w.second, update_constraints,
            fe.component_mask(FEValuesExtractors::Scalar(h_component)));
      }
    update_constraints.close();

    // The frozen component of a Picard half-step or predictor solve: every
    // locally relevant dof of it is constrained to a zero update.
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    frozen_constraints.clear();
    frozen_constraints.resize(n_components);
    for (unsigned int c = 0; c < n_components; ++c)
      {
        frozen_constraints[c].clear();
        frozen_constraints[c].reinit(locally_relevant);
        frozen_constraints[c].merge(update_constraints);
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (!cell->is_artificial())
            {
              cell->get_dof_indices(indices);
              for (unsigned int i = 0; i < indices.size(); ++i)
                if (fe.system_to_component_index(i).first == c &&
                    !frozen_constraints[c].is_constrained(indices[i]))
                  frozen_constraints[c].add_line(indices[i]);
            }
        frozen_constraints[c].close();
      }

    const unsigned int n_owned = locally_owned.n_elements();
    const auto         first   = n_owned > 0 ? *locally_owned.begin() : 0;
    std::vector<bool>  owned_is_h_dof;
    if (nonlocal())
      {
        owned_is_h_dof.assign(n_owned, false);
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_indices(indices);
              for (unsigned int i = 0; i < indices.size(); ++i)
                if (locally_owned.is_element(indices[i]))
                  owned_is_h_dof[indices[i] - first] =
                    fe.system_to_component_index(i).first == h_component;
            }
      }
    // one ghosted layout and its import, shared by every ghosted vector
    ghosted_u.reinit(locally_owned, locally_relevant, mpi_communicator);
    scratch_owned.reinit(locally_owned, mpi_communicator);
    ghost_import = std::make_unique<Epetra_Import>(
      ghosted_u.trilinos_vector().Map(), scratch_owned.trilinos_vector().Map());
    ghosted_frozen  = DistributedVector(ghosted_u);
    ghosted_lift    = DistributedVector(ghosted_u);
    scratch_ghosted = DistributedVector(ghosted_u);
    this->setup_owned_vectors(owned_is_h_dof);

    DynamicSparsityPattern dsp(locally_relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, update_constraints,
                                    /*keep_constrained_dofs=*/true);
    SparsityTools::distribute_sparsity_pattern(dsp, locally_owned,
                                               mpi_communicator,
                                               locally_relevant);
    system_matrix.reinit(locally_owned, locally_owned, dsp, mpi_communicator);
    if (mumps)
      mumps->reset(); // a new sparsity pattern
    system_rhs = DistributedVector(scratch_owned);
  }

  template <int dim>
  void DistributedProblem<dim>::to_distributed(const VectorType  &local,
                                               DistributedVector &v) const
  {
    std::copy(local.begin(), local.end(), v.begin());
  }

  template <int dim>
  void DistributedProblem<dim>::to_local(const DistributedVector &v,
                                         VectorType              &local) const
  {
    std::copy(v.begin(), v.end(), local.begin());
  }

  template <int dim>
  void DistributedProblem<dim>::to_ghosted(const VectorType  &local,
                                           DistributedVector &v) const
  {
    // collective
    to_distributed(local, scratch_owned);
    const int ierr = v.trilinos_vector().Import(
      scratch_owned.trilinos_vector(), *ghost_import, Insert);
    AssertThrow(ierr == 0, ExcMessage("ghost import failed (Epetra error " +
                                      std::to_string(ierr) + ")"));
  }

  template <int dim>
  void DistributedProblem<dim>::distribute_constraints(
    const AffineConstraints<double> &c,
    VectorType                      &u) const
  {
    // collective
    to_ghosted(u, scratch_ghosted);
    const auto first = locally_owned.n_elements() > 0 ? *locally_owned.begin() : 0;
    for (const auto &line : c.get_lines())
      if (locally_owned.is_element(line.index))
        {
          double value = line.inhomogeneity;
          for (const auto &e : line.entries)
            value += scratch_ghosted(e.first) * e.second;
          u[line.index - first] = value;
        }
  }

  template <int dim>
  typename DistributedProblem<dim>::DistributedVector
  DistributedProblem<dim>::ghosted_solution() const
  {
    DistributedVector v(ghosted_u);
    to_ghosted(this->relative_solution(), v);
    return v;
  }

  template <int dim>
  typename DistributedProblem<dim>::DistributedVector
  DistributedProblem<dim>::ghosted_iterate() const
  {
    DistributedVector v(ghosted_u);
    to_ghosted(current, v);
    return v;
  }

  template <int dim>
  void DistributedProblem<dim>::interpolate(const Function<dim> &f,
                                            VectorType          &u) const
  {
    DistributedVector v(locally_owned, mpi_communicator);
    VectorTools::interpolate(dof_handler, f, v);
    to_local(v, u);
  }

  template <int dim>
  void DistributedProblem<dim>::distribute_hanging_nodes(VectorType &u) const
  {
    distribute_constraints(hanging_node_constraints, u);
  }

  template <int dim>
  typename DiscreteProblemBase<dim>::RelevantValues
  DistributedProblem<dim>::relevant_values(const VectorType &owned) const
  {
    // collective: the ghosts come from their owners
    auto v = std::make_shared<DistributedVector>(ghosted_u);
    to_ghosted(owned, *v);
    return [v](const types::global_dof_index i) { return (*v)(i); };
  }

  template <int dim>
  double DistributedProblem<dim>::sum_over_processes(const double x) const
  {
    return Utilities::MPI::sum(x, mpi_communicator);
  }

  template <int dim>
  std::pair<double, double>
  DistributedProblem<dim>::initial_shear_rate_integrals() const
  {
    return this->shear_rate_integrals(ghosted_solution());
  }

  template <int dim>
  void DistributedProblem<dim>::lift_changed()
  {
    if (this->use_rigid_lift)
      to_ghosted(this->lift, ghosted_lift);
  }

  template <int dim>
  void DistributedProblem<dim>::assemble(const VectorType &u,
                                         const Frozen      frozen,
                                         const VectorType *frozen_stress,
                                         const bool        with_matrix) const
  {
    const timing::Scope scope(with_matrix ? "assemble jacobian" :
                                            "assemble residual");
    to_ghosted(u, ghosted_u);
    if (frozen_stress)
      to_ghosted(*frozen_stress, ghosted_frozen);
    physics.assemble(dof_handler, *finite_element, ghosted_u,
                     &constraints(frozen),
                     with_matrix ? &system_matrix : nullptr, system_rhs,
                     frozen_stress ? &ghosted_frozen : nullptr,
                     ghosted_rigid_lift());
    const timing::Scope compress_scope("assembly: compress (add over processes)");
    if (with_matrix)
      system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
    physics.hit_jop_cap =
      Utilities::MPI::max(physics.hit_jop_cap ? 1 : 0, mpi_communicator) > 0;
  }

  template <int dim>
  void DistributedProblem<dim>::assemble_residual(
    const VectorType &u,
    const Frozen      frozen,
    VectorType       &R,
    const VectorType *frozen_stress) const
  {
    assemble(u, frozen, frozen_stress, false);
    to_local(system_rhs, R);
  }

  template <int dim>
  void DistributedProblem<dim>::assemble_jacobian(const VectorType &u,
                                                  const Frozen      frozen,
                                                  VectorType       &R,
                                                  const VectorType *frozen_stress,
                                                  const bool record_diagonal)
  {
    assemble(u, frozen, frozen_stress, true);
    to_local(system_rhs, R);
    if (record_diagonal)
      {
        const auto &c = constraints(frozen);
        unsigned int i = 0;
        for (const auto g : locally_owned)
          {
            if (!c.is_constrained(g))
              jacobian_diagonal[i] = system_matrix.diag_element(g);
            ++i;
          }
      }
  }

  template <int dim>
  bool DistributedProblem<dim>::all_finite(const VectorType &v) const
  {
    const timing::Scope scope("norms and reductions");
    int finite = 1;
    for (const double x : v)
      if (!std::isfinite(x))
        {
          finite = 0;
          break;
        }
    return Utilities::MPI::min(finite, mpi_communicator) == 1;
  }

  template <int dim>
  double DistributedProblem<dim>::max_over_processes(const double x) const
  {
    return Utilities::MPI::max(x, mpi_communicator);
  }

  template <int dim>
  bool DistributedProblem<dim>::solve_linearised(const Frozen      frozen,
                                                 const VectorType &R,
                                                 VectorType       &delta)
  {
    const timing::Scope scope("linear solve");
    const auto       &settings = params.parallel;
    // copies of scratch_owned share its map; x starts from 0 (GMRES's
    // initial guess)
    DistributedVector rhs(scratch_owned);
    DistributedVector x(scratch_owned);
    x = 0.;
    to_distributed(R, rhs);
    // Every process takes part in the solve and gets the same outcome
    // (a singular factorisation or a failed Krylov solve is collective).
    bool solved = true;
    try
      {
        if (settings.linear_solver ==
              ParallelParameters::LinearSolver::direct &&
            settings.direct_package == "mumps")
          {
            if (!mumps)
              mumps = std::make_unique<MumpsSolver>(mpi_communicator);
            solved = mumps->factorise(system_matrix);
            if (solved)
              mumps->solve(rhs, x);
          }
        else if (settings.linear_solver ==
                 ParallelParameters::LinearSolver::direct)
          {
            SolverControl control(1, 0);
            TrilinosWrappers::SolverDirect::AdditionalData data(
              false, settings.direct_package);
            TrilinosWrappers::SolverDirect direct(control, data);
            direct.solve(system_matrix, x, rhs);
          }
        else
          {
            SolverControl control(settings.max_linear_iterations,
                                  settings.linear_tolerance * rhs.l2_norm());
            SolverGMRES<DistributedVector> gmres(
              control, typename SolverGMRES<DistributedVector>::AdditionalData(
                         100));
            try
              {
                if (settings.preconditioner ==
                    ParallelParameters::Preconditioner::amg)
                  {
                    TrilinosWrappers::PreconditionAMG::AdditionalData data;
                    data.elliptic              = false;
                    data.higher_order_elements = finite_element->degree > 1;
                    data.smoother_sweeps       = 2;
                    data.aggregation_threshold = 1e-4;
                    std::vector<std::vector<bool>> modes;
                    DoFTools::extract_constant_modes(
                      dof_handler,
                      ComponentMask(finite_element->n_components(), true),
                      modes);
                    data.constant_modes = modes;
                    TrilinosWrappers::PreconditionAMG amg;
                    amg.initialize(system_matrix, data);
                    gmres.solve(system_matrix, x, rhs, amg);
                  }
                else
                  {
                    TrilinosWrappers::PreconditionILU ilu;
                    ilu.initialize(
                      system_matrix,
                      TrilinosWrappers::PreconditionILU::AdditionalData(1));
                    gmres.solve(system_matrix, x, rhs, ilu);
                  }
              }
            catch (const SolverControl::NoConvergence &)
              {
                // an inexact step: the line search judges it
              }
            linear_iterations += control.last_step();
          }
      }
    catch (const std::exception &)
      {
        solved = false;
      }
    if (Utilities::MPI::min(solved ? 1 : 0, mpi_communicator) == 0)
      return false;
    ++n_linear_solves;
    to_local(x, delta);
    distribute_constraints(constraints(frozen), delta);
    return all_finite(delta);
  }

  template <int dim>
  void DistributedProblem<dim>::refine_marked_cells()
  {
    const timing::Scope scope("refinement/refine and transfer");
    parallel::distributed::SolutionTransfer<dim, DistributedVector> transfer(
      dof_handler);
    // the unknown and its lift apart (adopt_transferred_iterate)
    const DistributedVector old_unknown = ghosted_iterate();
    std::vector<const DistributedVector *> old = {&old_unknown};
    if (this->use_rigid_lift)
      old.push_back(&ghosted_lift);
    triangulation.prepare_coarsening_and_refinement();
    transfer.prepare_for_coarsening_and_refinement(old);
    triangulation.execute_coarsening_and_refinement();
    setup_dofs();
    std::vector<DistributedVector> fresh(
      old.size(), DistributedVector(locally_owned, mpi_communicator));
    std::vector<DistributedVector *> out;
    for (auto &v : fresh)
      out.push_back(&v);
    transfer.interpolate(out);
    to_local(fresh[0], current);
    if (this->use_rigid_lift)
      {
        VectorType transferred_lift(current.size()), unknown = current;
        to_local(fresh[1], transferred_lift);
        this->adopt_transferred_iterate(unknown, transferred_lift);
      }
    this->apply_boundary_values(current);
    this->recentre();
  }

  template class DistributedProblem<2>;
} // namespace granulo::fem
