#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>

#include <deal.II/numerics/solution_transfer.h>
#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/banded_lu.h>
#include <granulo/fem/discrete_problem.h>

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
    : params(parameters)
    , physics(physics)
    , scene(scene)
    // at most one level between cells that share a vertex (adaptive
    // refinement; no effect on the meshes of the scenes as made)
    , triangulation(Triangulation<dim>::limit_level_difference_at_vertices)
  {}

  template <int dim>
  double DiscreteProblem<dim>::rigid_velocity() const
  {
    // The equations see only grad omega, so the unknown is the velocity
    // relative to the wall far from the shear band (outer cylinder; bottom
    // of a plane-shear layer, where the pressure is highest): the creeping
    // tail then tends to 0 and keeps relative accuracy, instead of being a
    // difference of 1e-11 on top of the wall speed.
    return scene.prescribed_velocity(scene.reference_wall());
  }

  template <int dim>
  double DiscreteProblem<dim>::wall_velocity(const unsigned int id) const
  {
    return velocity_factor * (scene.prescribed_velocity(id) - rigid_velocity());
  }

  template <int dim>
  double DiscreteProblem<dim>::gap() const
  {
    const auto g = scene.gap();
    return g.end - g.start;
  }

  template <int dim>
  const AffineConstraints<double> &
  DiscreteProblem<dim>::constraints(const Frozen frozen) const
  {
    switch (frozen)
      {
        case Frozen::omega:
          return frozen_constraints[omega_component];
        case Frozen::log_fluidity:
          return frozen_constraints[h_component];
        default:
          return update_constraints;
      }
  }

  template <int dim>
  void DiscreteProblem<dim>::setup()
  {
    scene.make_grid(triangulation);
    setup_dofs();
  }

  template <int dim>
  void DiscreteProblem<dim>::setup_dofs()
  {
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

    frozen_constraints.clear();
    frozen_constraints.resize(n_components);
    for (unsigned int c = 0; c < n_components; ++c)
      {
        frozen_constraints[c].copy_from(update_constraints);
        const IndexSet frozen = DoFTools::extract_dofs(
          dof_handler, fe.component_mask(FEValuesExtractors::Scalar(c)));
        for (const auto i : frozen)
          if (!frozen_constraints[c].is_constrained(i))
            frozen_constraints[c].add_line(i);
        frozen_constraints[c].close();
      }

    is_h_dof.clear();
    if (nonlocal())
      {
        is_h_dof.assign(dof_handler.n_dofs(), false);
        for (const auto i : DoFTools::extract_dofs(
               dof_handler,
               fe.component_mask(FEValuesExtractors::Scalar(h_component))))
          is_h_dof[i] = true;
      }

    DynamicSparsityPattern dsp(dof_handler.n_dofs());
    if (hanging_node_constraints.n_constraints() == 0)
      DoFTools::make_sparsity_pattern(dof_handler, dsp);
    else
      // the couplings of the masters of hanging nodes
      DoFTools::make_sparsity_pattern(dof_handler, dsp, update_constraints,
                                      /*keep_constrained_dofs=*/true);
    sparsity_pattern.copy_from(dsp);
    system_matrix.reinit(sparsity_pattern);
    // 1D: the cell-wise numbering gives a narrow band (about two cells'
    // unknowns), where a banded LU is several times cheaper than UMFPACK.
    banded = sparsity_pattern.bandwidth() <= 64;
    current.reinit(dof_handler.n_dofs());
    residual.reinit(dof_handler.n_dofs());
    rigid_speeds = {0.};
    for (const auto &w : scene.walls())
      {
        const double v = scene.prescribed_velocity(w.second) - rigid_velocity();
        if (std::find(rigid_speeds.begin(), rigid_speeds.end(), v) ==
            rigid_speeds.end())
          rigid_speeds.push_back(v);
      }
    lift_index.assign(dof_handler.n_dofs(), 0);
    lift.reinit(dof_handler.n_dofs());
    jacobian_diagonal.reinit(dof_handler.n_dofs());
  }

  template <int dim>
  void DiscreteProblem<dim>::apply_boundary_values(VectorType &u) const
  {
    const unsigned int n_components = finite_element->n_components();
    // The value of the unknown on one wall: (speed - reference speed) x
    // speed factor, and ln g_w where the wall fluidity is prescribed.
    class WallValues : public Function<dim>
    {
    public:
      WallValues(const DiscreteProblem<dim> &problem, unsigned int id,
                 unsigned int n)
        : Function<dim>(n), problem(problem), id(id)
      {}
      double value(const Point<dim> &p, const unsigned int c) const override
      {
        if (c == omega_component)
          return problem.velocity_factor *
                 (problem.scene.wall_speed(id, p) - problem.rigid_velocity());
        return std::log(problem.params.boundary.wall_fluidity);
      }

    private:
      const DiscreteProblem<dim> &problem;
      unsigned int                id;
    };
    for (const auto &w : scene.walls())
      {
        std::vector<bool> mask(n_components, false);
        mask[omega_component] = true;
        if (nonlocal() && params.boundary.fluidity_condition ==
                            BoundaryParameters::FluidityCondition::prescribed)
          mask[h_component] = true;
        std::map<types::global_dof_index, double> boundary_values;
        VectorTools::interpolate_boundary_values(
          dof_handler, w.second, WallValues(*this, w.second, n_components),
          boundary_values, ComponentMask(mask));
        for (const auto &bv : boundary_values)
          u[bv.first] = use_rigid_lift ? bv.second - lift[bv.first] : bv.second;
      }
    // hanging nodes on the walls (and inside) follow their masters
    hanging_node_constraints.distribute(u);
  }

  template <int dim>
  void DiscreteProblem<dim>::refine_marked_cells()
  {
    SolutionTransfer<dim, VectorType> transfer(dof_handler);
    triangulation.prepare_coarsening_and_refinement();
    // omega with its lift: the new mesh's lift starts at 0 and is re-chosen
    const VectorType old = relative_solution();
    transfer.prepare_for_coarsening_and_refinement(old);
    triangulation.execute_coarsening_and_refinement();
    setup_dofs();
    transfer.interpolate(old, current);
    apply_boundary_values(current);
    recentre();
  }

  template <int dim>
  void DiscreteProblem<dim>::set_initial_guess()
  {
    const auto         gap  = scene.gap();
    const double       a    = gap.start;
    const double       b    = gap.end;
    const double       u_a  = wall_velocity(gap.start_wall);
    const double       u_b  = wall_velocity(gap.end_wall);
    const unsigned int axis = gap.axis;
    if (use_rigid_lift)
      {
        std::fill(lift_index.begin(), lift_index.end(), 0);
        update_lift();
      }

    wall_speed_scale = std::max(std::abs(u_a), std::abs(u_b));
    if (wall_speed_scale == 0)
      wall_speed_scale = 1.;

    // Shear rate of the straight profile between the walls, and the
    // uniform fluidity that carries it with mu(I) at the mean pressure.
    const double s_mid     = physics.radial_weight(gap.centre);
    const double gamma_dot = s_mid * std::abs(u_b - u_a) / (b - a);
    const double C =
      params.rheology.inverse_time_scale(physics.pressure(gap.centre));
    initial_I            = std::max(gamma_dot / C, 1e-12);
    const double I_guess = std::max(gamma_dot / C, 1e-8);
    const double g_guess = C * I_guess / params.rheology.mu_of_I(I_guess);

    const unsigned int n_components = finite_element->n_components();
    class InitialGuess : public Function<dim>
    {
    public:
      InitialGuess(unsigned int n, unsigned int axis, double a, double b,
                   double u_a, double u_b, double log_g)
        : Function<dim>(n), axis(axis), a(a), b(b), u_a(u_a), u_b(u_b),
          log_g(log_g)
      {}
      double value(const Point<dim> &p, const unsigned int c) const override
      {
        if (c == omega_component)
          return u_a + (u_b - u_a) * (p[axis] - a) / (b - a);
        return log_g;
      }

    private:
      unsigned int axis;
      double       a, b, u_a, u_b, log_g;
    };
    VectorTools::interpolate(dof_handler,
                             InitialGuess(n_components, axis, a, b, u_a, u_b,
                                          std::log(g_guess)),
                             current);
    apply_boundary_values(current);
    if constexpr (dim == 2)
      newtonian_initial_guess();
    recentre();
  }

  template <int dim>
  void DiscreteProblem<dim>::update_lift()
  {
    for (unsigned int i = 0; i < lift.size(); ++i)
      lift[i] = is_log_fluidity(i) ?
                  0. :
                  velocity_factor * rigid_speeds[lift_index[i]];
    // A hanging node's lift follows its masters (so that the unknown obeys
    // the same constraints as omega), exactly their common value if they
    // share one (a weighted sum would leave round-off there).
    for (const auto &line : hanging_node_constraints.get_lines())
      {
        if (line.entries.empty())
          continue;
        const double first   = lift[line.entries.front().first];
        bool         uniform = true;
        double       sum     = 0.;
        for (const auto &e : line.entries)
          {
            uniform = uniform && lift[e.first] == first;
            sum += e.second * lift[e.first];
          }
        lift[line.index] = uniform ? first : sum;
      }
  }

  template <int dim>
  void DiscreteProblem<dim>::recentre()
  {
    if (!use_rigid_lift || rigid_speeds.size() < 2)
      return;
    const VectorType old_lift = lift;
    for (unsigned int i = 0; i < current.size(); ++i)
      {
        if (is_log_fluidity(i) || hanging_node_constraints.is_constrained(i))
          continue;
        const double omega = lift[i] + current[i];
        unsigned int nearest = lift_index[i];
        double       distance = std::abs(current[i]);
        for (unsigned int k = 0; k < rigid_speeds.size(); ++k)
          {
            const double d = std::abs(omega - velocity_factor * rigid_speeds[k]);
            if (d < distance)
              nearest = k, distance = d;
          }
        if (nearest == lift_index[i])
          continue;
        const double new_lift = velocity_factor * rigid_speeds[nearest];
        // the difference of two lifts first: no precision of the unknown is
        // lost beyond what its old representation had
        current[i]    = (lift[i] - new_lift) + current[i];
        lift[i]       = new_lift;
        lift_index[i] = nearest;
      }
    if (hanging_node_constraints.n_constraints() > 0)
      {
        update_lift();
        for (const auto &line : hanging_node_constraints.get_lines())
          current[line.index] =
            (old_lift[line.index] - lift[line.index]) + current[line.index];
      }
  }

  template <int dim>
  void DiscreteProblem<dim>::save(VectorType &state) const
  {
    if (!use_rigid_lift)
      {
        state = current;
        return;
      }
    const unsigned int n = current.size();
    state.reinit(2 * n);
    for (unsigned int i = 0; i < n; ++i)
      {
        state[i]     = current[i];
        state[n + i] = lift_index[i];
      }
  }

  template <int dim>
  void DiscreteProblem<dim>::restore(const VectorType &state)
  {
    if (!use_rigid_lift)
      {
        current = state;
        return;
      }
    const unsigned int n = current.size();
    for (unsigned int i = 0; i < n; ++i)
      {
        current[i]    = state[i];
        lift_index[i] = static_cast<unsigned char>(state[n + i]);
      }
    update_lift();
  }

  template <int dim>
  typename DiscreteProblem<dim>::VectorType
  DiscreteProblem<dim>::relative_solution() const
  {
    VectorType u = current;
    if (use_rigid_lift)
      u += lift;
    return u;
  }

  template <int dim>
  void DiscreteProblem<dim>::newtonian_initial_guess()
  {
    // 2D: the walls drive the flow in many ways (cylinders, a rotating
    // bottom, a split bottom), which a straight profile cannot follow. The
    // initial omega is the flow of a fluid of viscosity P/g at uniform g
    // (one linear solve: the momentum equation at fixed fluidity), and the
    // uniform g is the local fluidity at the mean shear rate of that flow.
    if (!nonlocal())
      return;
    VectorType delta(current.size()), R(current.size());
    assemble_jacobian(current, Frozen::log_fluidity, R, nullptr, false);
    if (!solve_linearised(Frozen::log_fluidity, R, delta))
      return;
    current -= delta;
    // volume-weighted mean shear rate r |grad omega|
    const QGauss<dim> quadrature(finite_element->degree + 1);
    FEValues<dim>     fe_values(*finite_element, quadrature,
                            update_gradients | update_quadrature_points |
                              update_JxW_values);
    std::vector<Tensor<1, dim>> grad(quadrature.size());
    const FEValuesExtractors::Scalar omega(omega_component);
    double                           rate = 0, volume = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[omega].get_function_gradients(current, grad);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const double s  = physics.radial_weight(fe_values.quadrature_point(q));
            const double dV = s * fe_values.JxW(q);
            rate += s * grad[q].norm() * dV;
            volume += dV;
          }
      }
    const double C = params.rheology.inverse_time_scale(
      physics.pressure(scene.gap().centre));
    initial_I            = std::max(rate / volume / C, 1e-12);
    const double I_guess = std::max(rate / volume / C, 1e-8);
    const double log_g =
      std::log(C * I_guess / params.rheology.mu_of_I(I_guess));
    for (unsigned int i = 0; i < current.size(); ++i)
      if (is_log_fluidity(i))
        current[i] = log_g;
  }

  template <int dim>
  void DiscreteProblem<dim>::rescale_speeds(const double new_factor,
                                            const double ratio)
  {
    velocity_factor = new_factor;
    for (unsigned int i = 0; i < current.size(); ++i)
      if (is_log_fluidity(i))
        current[i] += std::log(ratio);
      else
        current[i] *= ratio;
    if (use_rigid_lift)
      update_lift();
    wall_speed_scale *= ratio;
    apply_boundary_values(current);
  }

  template <int dim>
  void DiscreteProblem<dim>::assemble_residual(const VectorType &u,
                                               const Frozen      frozen,
                                               VectorType       &R,
                                               const VectorType *frozen_stress) const
  {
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
    const auto &c = constraints(frozen);
    physics.assemble(dof_handler, *finite_element, u, &c, &system_matrix, R,
                     frozen_stress, rigid_lift());
    if (record_diagonal)
      for (unsigned int i = 0; i < u.size(); ++i)
        if (!c.is_constrained(i))
          jacobian_diagonal[i] = system_matrix.diag_element(i);
  }

  template <int dim>
  double DiscreteProblem<dim>::residual_norm(const VectorType &R,
                                             const VectorType &u) const
  {
    // Each residual entry divided by its Jacobian diagonal is the size of
    // the Jacobi correction of that unknown; for omega it is taken relative
    // to the local value, so that creeping tails are converged in relative
    // terms (floor 1e-14 of the wall speed), for h = ln g it is already
    // relative.
    double norm = 0;
    for (unsigned int i = 0; i < R.size(); ++i)
      {
        if (R[i] == 0)
          continue;
        const double D = std::abs(jacobian_diagonal[i]);
        if (!std::isfinite(R[i]) || D == 0)
          return std::numeric_limits<double>::infinity();
        double scale = 1.;
        if (!is_h_dof.empty() && !is_h_dof[i])
          scale = std::max(std::abs(u[i]), 1e-14 * wall_speed_scale);
        norm = std::max(norm, std::abs(R[i]) / (D * scale));
      }
    return norm;
  }

  template <int dim>
  double DiscreteProblem<dim>::merit(const VectorType &R) const
  {
    // Globalisation merit: Jacobi-scaled residual with omega measured
    // against the wall speed (absolute), so that the not yet converged
    // tail does not dominate the early iterations.
    double sum = 0;
    for (unsigned int i = 0; i < R.size(); ++i)
      {
        if (R[i] == 0)
          continue;
        const double D = std::abs(jacobian_diagonal[i]);
        if (!std::isfinite(R[i]) || D == 0)
          return std::numeric_limits<double>::infinity();
        const double scale =
          (!is_h_dof.empty() && is_h_dof[i]) ? 1. : wall_speed_scale;
        const double x = R[i] / (D * scale);
        sum += x * x;
      }
    return std::sqrt(sum / R.size());
  }

  template <int dim>
  bool DiscreteProblem<dim>::solve_linearised(const Frozen      frozen,
                                              const VectorType &R,
                                              VectorType       &delta)
  {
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
    SparseDirectUMFPACK direct;
    try
      {
        direct.initialize(system_matrix);
      }
    catch (const ExceptionBase &)
      {
        return false; // singular
      }
    ++n_linear_solves;
    direct.vmult(delta, R);
    c.distribute(delta);
    return true;
  }

  template class DiscreteProblem<1>;
  template class DiscreteProblem<2>;
} // namespace granulo::fem
