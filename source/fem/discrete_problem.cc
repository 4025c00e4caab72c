#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <deal.II/numerics/solution_transfer.h>
#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/banded_lu.h>
#include <granulo/fem/discrete_problem.h>
#include <granulo/fem/timing.h>
#include <granulo/fem/umfpack_solver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  DiscreteProblem<dim>::DiscreteProblem(ProblemParameters  &parameters,
                                        const Physics<dim> &physics,
                                        const Scene<dim>   &scene)
    // at most one level between cells that share a vertex (adaptive
    // refinement; no effect on the meshes of the scenes as made)
    : MeshHolder<Triangulation<dim>>(
        Triangulation<dim>::limit_level_difference_at_vertices)
    , DiscreteProblemBase<dim>(parameters, physics, scene)
  {}

  template <int dim>
  void DiscreteProblem<dim>::setup()
  {
    const timing::Scope scope("setup/mesh and dofs");
    scene.make_grid(triangulation);
    setup_dofs();
  }

  template <int dim>
  void DiscreteProblem<dim>::setup_dofs()
  {
    const timing::Scope scope("setup dofs");
    const unsigned int n_components = nonlocal() ? 2 : 1;
    finite_element = std::make_unique<FESystem<dim>>(
      FE_Q<dim>(params.discretization.degree), n_components);
    const auto &fe = *finite_element;
    dof_handler.reinit(triangulation);
    dof_handler.distribute_dofs(fe);

    const FEValuesExtractors::Scalar omega(omega_component);
    hanging_node_constraints.clear();
    DoFTools::make_hanging_node_constraints(dof_handler,
                                            hanging_node_constraints);
    hanging_node_constraints.close();
    // Hanging nodes first: a hanging node on a wall keeps its hanging-node
    // constraint (its masters carry the wall values).
    update_constraints.clear();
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

    // The frozen component of a Picard half-step, predictor or omega solve:
    // every dof of it is constrained to a zero update. Merged into an open
    // object, not copied: a copy of a closed AffineConstraints is closed,
    // and its close() after add_line would then neither sort the lines nor
    // resolve the hanging nodes' chains to their now constrained masters
    // (the omega solve left an omega residual of ~1e-4 on adaptive meshes).
    frozen_constraints.clear();
    frozen_constraints.resize(n_components);
    for (unsigned int c = 0; c < n_components; ++c)
      {
        frozen_constraints[c].merge(update_constraints);
        const IndexSet frozen = DoFTools::extract_dofs(
          dof_handler, fe.component_mask(FEValuesExtractors::Scalar(c)));
        for (const auto i : frozen)
          if (!frozen_constraints[c].is_constrained(i))
            frozen_constraints[c].add_line(i);
        frozen_constraints[c].close();
      }

    std::vector<bool> owned_is_h_dof;
    if (nonlocal())
      {
        owned_is_h_dof.assign(dof_handler.n_dofs(), false);
        for (const auto i : DoFTools::extract_dofs(
               dof_handler,
               fe.component_mask(FEValuesExtractors::Scalar(h_component))))
          owned_is_h_dof[i] = true;
      }
    locally_owned = complete_index_set(dof_handler.n_dofs());
    this->setup_owned_vectors(owned_is_h_dof);

    DynamicSparsityPattern dsp(dof_handler.n_dofs());
    if (hanging_node_constraints.n_constraints() == 0)
      DoFTools::make_sparsity_pattern(dof_handler, dsp);
    else
      // the couplings of the masters of hanging nodes
      DoFTools::make_sparsity_pattern(dof_handler, dsp, update_constraints,
                                      /*keep_constrained_dofs=*/true);
    sparsity_pattern.copy_from(dsp);
    system_matrix.reinit(sparsity_pattern);
    direct.reset(); // a new sparsity pattern: a new analysis
    // 1D: the cell-wise numbering gives a narrow band (about two cells'
    // unknowns), where a banded LU is several times cheaper than UMFPACK.
    banded = sparsity_pattern.bandwidth() <= 64;
    residual.reinit(dof_handler.n_dofs());
  }

  template <int dim>
  void DiscreteProblem<dim>::interpolate(const Function<dim> &f,
                                         VectorType          &u) const
  {
    VectorTools::interpolate(dof_handler, f, u);
  }

  template <int dim>
  void DiscreteProblem<dim>::distribute_hanging_nodes(VectorType &u) const
  {
    hanging_node_constraints.distribute(u);
  }

  template <int dim>
  typename DiscreteProblemBase<dim>::RelevantValues
  DiscreteProblem<dim>::relevant_values(const VectorType &owned) const
  {
    return [&owned](const types::global_dof_index i) { return owned[i]; };
  }

  template <int dim>
  std::pair<double, double>
  DiscreteProblem<dim>::initial_shear_rate_integrals() const
  {
    return this->shear_rate_integrals(this->relative_solution());
  }

  template <int dim>
  void DiscreteProblem<dim>::refine_marked_cells()
  {
    const timing::Scope scope("refinement/refine and transfer");
    SolutionTransfer<dim, VectorType> transfer(dof_handler);
    triangulation.prepare_coarsening_and_refinement();
    last_refined.clear();
    last_coarsened.clear();
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->refine_flag_set())
        last_refined.push_back(cell->id());
      else if (cell->coarsen_flag_set() &&
               (last_coarsened.empty() ||
                last_coarsened.back() != cell->parent()->id()))
        last_coarsened.push_back(cell->parent()->id());
    // the unknown and its lift apart (adopt_transferred_iterate)
    std::vector<VectorType> old = {current};
    if (this->use_rigid_lift)
      old.push_back(this->lift);
    transfer.prepare_for_coarsening_and_refinement(old);
    triangulation.execute_coarsening_and_refinement();
    setup_dofs();
    std::vector<VectorType> fresh(old.size(), VectorType(dof_handler.n_dofs()));
    transfer.interpolate(old, fresh);
    if (this->use_rigid_lift)
      this->adopt_transferred_iterate(fresh[0], fresh[1]);
    else
      current = fresh[0];
    apply_boundary_values(current);
    recentre();
  }

  template <int dim>
  bool DiscreteProblem<dim>::undo_last_refinement()
  {
    if (last_refined.empty() && last_coarsened.empty())
      return false;
    for (const auto &cell : triangulation.active_cell_iterators())
      cell->clear_refine_flag(), cell->clear_coarsen_flag();
    for (const auto &id : last_refined)
      {
        const auto cell = triangulation.create_cell_iterator(id);
        for (unsigned int c = 0; c < cell->n_children(); ++c)
          cell->child(c)->set_coarsen_flag();
      }
    for (const auto &id : last_coarsened)
      triangulation.create_cell_iterator(id)->set_refine_flag();
    refine_marked_cells();
    // a second undo would redo the refinement
    last_refined.clear();
    last_coarsened.clear();
    return true;
  }

  template <int dim>
  void DiscreteProblem<dim>::assemble_residual(const VectorType &u,
                                               const Frozen      frozen,
                                               VectorType       &R,
                                               const VectorType *frozen_stress) const
  {
    const timing::Scope scope("assemble residual");
    physics.template assemble<SparseMatrix<double>>(dof_handler,
                                                    *finite_element, u,
                                                    &constraints(frozen),
                                                    nullptr, R, frozen_stress,
                                                    rigid_lift());
  }

  template <int dim>
  void DiscreteProblem<dim>::assemble_jacobian(const VectorType &u,
                                               const Frozen      frozen,
                                               VectorType       &R,
                                               const VectorType *frozen_stress,
                                               const bool record_diagonal)
  {
    const timing::Scope scope("assemble jacobian");
    const auto &c = constraints(frozen);
    physics.assemble(dof_handler, *finite_element, u, &c, &system_matrix, R,
                     frozen_stress, rigid_lift());
    if (record_diagonal)
      for (unsigned int i = 0; i < u.size(); ++i)
        if (!c.is_constrained(i))
          jacobian_diagonal[i] = system_matrix.diag_element(i);
  }

  template <int dim>
  bool DiscreteProblem<dim>::solve_linearised(const Frozen      frozen,
                                              const VectorType &R,
                                              VectorType       &delta)
  {
    const timing::Scope scope("linear solve");
    const auto &c = constraints(frozen);
    if (banded)
      {
        BandedLU lu;
        if (!lu.factorize(system_matrix))
          return false; // singular
        ++n_linear_solves;
        lu.solve(delta, R);
        c.distribute(delta);
        return true;
      }
    if (!direct.factorise(system_matrix))
      return false; // singular
    ++n_linear_solves;
    direct.solve(R, delta);
    c.distribute(delta);
    return true;
  }

  template class DiscreteProblem<1>;
  template class DiscreteProblem<2>;
} // namespace granulo::fem
