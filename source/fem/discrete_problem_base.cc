#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/discrete_problem_base.h>
#include <granulo/fem/timing.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  DiscreteProblemBase<dim>::DiscreteProblemBase(ProblemParameters  &parameters,
                                                const Physics<dim> &physics,
                                                const Scene<dim>   &scene)
    : params(parameters)
    , physics(physics)
    , scene(scene)
  {}

  template <int dim>
  double DiscreteProblemBase<dim>::rigid_velocity() const
  {
    // The equations see only grad omega, so the unknown is the velocity
    // relative to the wall far from the shear band (outer cylinder; bottom
    // of a plane-shear layer, where the pressure is highest): the creeping
    // tail then tends to 0 and keeps relative accuracy, instead of being a
    // difference of 1e-11 on top of the wall speed.
    return scene.prescribed_velocity(scene.reference_wall());
  }

  template <int dim>
  double DiscreteProblemBase<dim>::wall_velocity(const unsigned int id) const
  {
    return velocity_factor * (scene.prescribed_velocity(id) - rigid_velocity());
  }

  template <int dim>
  double DiscreteProblemBase<dim>::gap() const
  {
    const auto g = scene.gap();
    return g.end - g.start;
  }

  template <int dim>
  const AffineConstraints<double> &
  DiscreteProblemBase<dim>::constraints(const Frozen frozen) const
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
  void DiscreteProblemBase<dim>::setup_owned_vectors(
    const std::vector<bool> &owned_is_h_dof)
  {
    first_owned = locally_owned.n_elements() > 0 ? *locally_owned.begin() : 0;
    const unsigned int n_owned = locally_owned.n_elements();
    is_h_dof                   = owned_is_h_dof;
    current.reinit(n_owned);
    jacobian_diagonal.reinit(n_owned);
    rigid_speeds = {0.};
    for (const auto &w : scene.walls())
      {
        const double v = scene.prescribed_velocity(w.second) - rigid_velocity();
        if (std::find(rigid_speeds.begin(), rigid_speeds.end(), v) ==
            rigid_speeds.end())
          rigid_speeds.push_back(v);
      }
    lift_index.assign(n_owned, 0);
    lift.reinit(n_owned);
    lift_changed();
  }

  template <int dim>
  void DiscreteProblemBase<dim>::apply_boundary_values(VectorType &u) const
  {
    const unsigned int n_components = finite_element->n_components();
    // The value of the unknown on one wall: (speed - reference speed) x
    // speed factor, and ln g_w where the wall fluidity is prescribed.
    class WallValues : public Function<dim>
    {
    public:
      WallValues(const DiscreteProblemBase<dim> &problem, unsigned int id,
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
      const DiscreteProblemBase<dim> &problem;
      unsigned int                    id;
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
          if (locally_owned.is_element(bv.first))
            {
              const auto i = local_index(bv.first);
              u[i] = use_rigid_lift ? bv.second - lift[i] : bv.second;
            }
      }
    // hanging nodes on the walls (and inside) follow their masters
    distribute_hanging_nodes(u);
  }

  template <int dim>
  void DiscreteProblemBase<dim>::set_speed_factor(const double f)
  {
    velocity_factor = f;
    if (use_rigid_lift)
      update_lift();
  }

  template <int dim>
  void DiscreteProblemBase<dim>::set_initial_guess()
  {
    const timing::Scope scope("initial guess");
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
    interpolate(InitialGuess(n_components, axis, a, b, u_a, u_b,
                             std::log(g_guess)),
                current);
    apply_boundary_values(current);
    if constexpr (dim == 2)
      newtonian_initial_guess();
    recentre();
  }

  template <int dim>
  void DiscreteProblemBase<dim>::newtonian_initial_guess()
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
    const auto   integrals = initial_shear_rate_integrals();
    const double rate      = sum_over_processes(integrals.first);
    const double volume    = sum_over_processes(integrals.second);
    const double C         = params.rheology.inverse_time_scale(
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
  bool DiscreteProblemBase<dim>::set_local_initial_guess()
  {
    if (dim != 2 || !nonlocal())
      return false;
    set_initial_guess();
    const timing::Scope scope("initial guess");
    // ln g of the local rheology that carries the shear rate of the
    // Newtonian omega: g = gamma_dot / mu(I), I = gamma_dot / C(P), with
    // gamma_dot and P cell means (s-weighted), floored 3 e-folds below the
    // uniform ln g (the rigid and creeping regions, where gamma_dot -> 0;
    // floors of 2 - 8 e-folds give the same iterations on the split-bottom
    // example), and at a dof the mean over the cells around it (owned and
    // ghost cells: the same on any partition); then omega again at that g.
    const double uniform_log_g = [&] {
      for (unsigned int i = 0; i < current.size(); ++i)
        if (is_log_fluidity(i))
          return current[i];
      return 0.;
    }();
    const double         floor    = 3.;
    const VectorType     relative = relative_solution();
    const RelevantValues omega_values = relevant_values(relative);
    const QGauss<dim>    quadrature(finite_element->degree + 1);
    FEValues<dim>        fe_values(*finite_element, quadrature,
                            update_gradients | update_quadrature_points |
                              update_JxW_values);
    const unsigned int   n_dofs = finite_element->n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(n_dofs);
    VectorType sum(current.size()), count(current.size());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() && !cell->is_ghost())
          continue;
        fe_values.reinit(cell);
        cell->get_dof_indices(dofs);
        double rate = 0, volume = 0, P = 0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            Tensor<1, dim> grad;
            for (unsigned int j = 0; j < n_dofs; ++j)
              if (finite_element->system_to_component_index(j).first ==
                  omega_component)
                grad += omega_values(dofs[j]) * fe_values.shape_grad(j, q);
            const Point<dim> &x  = fe_values.quadrature_point(q);
            const double      s  = physics.radial_weight(x);
            const double      dV = s * fe_values.JxW(q);
            rate += s * grad.norm() * dV;
            P += physics.pressure(x) * dV;
            volume += dV;
          }
        rate /= volume;
        P /= volume;
        const double C = params.rheology.inverse_time_scale(P);
        const double I = std::max(rate / C, 1e-300);
        const double log_g =
          std::max(std::log(std::max(C * I / params.rheology.mu_of_I(I),
                                     1e-300)),
                   uniform_log_g - floor);
        for (unsigned int j = 0; j < n_dofs; ++j)
          if (finite_element->system_to_component_index(j).first ==
                h_component &&
              locally_owned.is_element(dofs[j]))
            {
              sum[local_index(dofs[j])] += log_g;
              count[local_index(dofs[j])] += 1;
            }
      }
    for (unsigned int i = 0; i < current.size(); ++i)
      if (is_log_fluidity(i) && count[i] > 0)
        current[i] = sum[i] / count[i];
    distribute_hanging_nodes(current);
    VectorType delta(current.size()), R(current.size());
    assemble_jacobian(current, Frozen::log_fluidity, R, nullptr, false);
    if (solve_linearised(Frozen::log_fluidity, R, delta))
      current -= delta;
    recentre();
    return true;
  }

  template <int dim>
  template <typename VectorTypeWithGhosts>
  std::pair<double, double> DiscreteProblemBase<dim>::shear_rate_integrals(
    const VectorTypeWithGhosts &u) const
  {
    const QGauss<dim> quadrature(finite_element->degree + 1);
    FEValues<dim>     fe_values(*finite_element, quadrature,
                            update_gradients | update_quadrature_points |
                              update_JxW_values);
    std::vector<Tensor<1, dim>>      grad(quadrature.size());
    const FEValuesExtractors::Scalar omega(omega_component);
    double                           rate = 0, volume = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values[omega].get_function_gradients(u, grad);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double s =
                physics.radial_weight(fe_values.quadrature_point(q));
              const double dV = s * fe_values.JxW(q);
              rate += s * grad[q].norm() * dV;
              volume += dV;
            }
        }
    return {rate, volume};
  }

  template <int dim>
  void DiscreteProblemBase<dim>::rescale_speeds(const double new_factor,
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
  void DiscreteProblemBase<dim>::update_lift()
  {
    for (unsigned int i = 0; i < lift.size(); ++i)
      lift[i] = is_log_fluidity(i) ?
                  0. :
                  velocity_factor * rigid_speeds[lift_index[i]];
    // A hanging node's lift follows its masters (so that the unknown obeys
    // the same constraints as omega), exactly their common value if they
    // share one (a weighted sum would leave round-off there). The masters
    // may be another process's.
    if (hanging_node_constraints.n_constraints() > 0)
      {
        const RelevantValues master = relevant_values(lift);
        for (const auto &line : hanging_node_constraints.get_lines())
          {
            if (line.entries.empty() || !locally_owned.is_element(line.index))
              continue;
            const double first   = master(line.entries.front().first);
            bool         uniform = true;
            double       sum     = 0.;
            for (const auto &e : line.entries)
              {
                const double L = master(e.first);
                uniform        = uniform && L == first;
                sum += e.second * L;
              }
            lift[local_index(line.index)] = uniform ? first : sum;
          }
      }
    lift_changed();
  }

  template <int dim>
  void DiscreteProblemBase<dim>::adopt_transferred_iterate(
    const VectorType &unknown,
    const VectorType &transferred_lift)
  {
    double speed_scale = 0.;
    for (const double v : rigid_speeds)
      speed_scale = std::max(speed_scale, std::abs(velocity_factor * v));
    // an interpolated constant differs from it by a few round-offs
    const double snap = 1e-12 * std::max(speed_scale, 1e-300);
    VectorType   exact_lift(current.size());
    for (unsigned int i = 0; i < current.size(); ++i)
      {
        exact_lift[i] = transferred_lift[i];
        lift_index[i] = 0;
        if (is_log_fluidity(i))
          continue;
        double distance = std::numeric_limits<double>::infinity();
        for (unsigned int k = 0; k < rigid_speeds.size(); ++k)
          {
            const double L = velocity_factor * rigid_speeds[k];
            const double d = std::abs(transferred_lift[i] - L);
            if (d < distance)
              distance = d, lift_index[i] = k;
          }
        if (distance <= snap)
          exact_lift[i] = velocity_factor * rigid_speeds[lift_index[i]];
      }
    update_lift();
    // the difference of two lifts first (exactly 0 where the lift is kept)
    for (unsigned int i = 0; i < current.size(); ++i)
      current[i] = is_log_fluidity(i) ? unknown[i] :
                                        (exact_lift[i] - lift[i]) + unknown[i];
  }

  template <int dim>
  void DiscreteProblemBase<dim>::recentre()
  {
    const timing::Scope scope("recentre");
    if (!use_rigid_lift || rigid_speeds.size() < 2)
      return;
    const VectorType old_lift = lift;
    for (unsigned int i = 0; i < current.size(); ++i)
      {
        if (is_log_fluidity(i) ||
            hanging_node_constraints.is_constrained(i + first_owned))
          continue;
        const double omega    = lift[i] + current[i];
        unsigned int nearest  = lift_index[i];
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
    // the hanging nodes' lifts follow (collective on a distributed mesh)
    update_lift();
    if (hanging_node_constraints.n_constraints() > 0)
      for (const auto &line : hanging_node_constraints.get_lines())
        if (locally_owned.is_element(line.index))
          {
            const auto i = local_index(line.index);
            current[i]   = (old_lift[i] - lift[i]) + current[i];
          }
  }

  template <int dim>
  void DiscreteProblemBase<dim>::save(VectorType &state) const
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
  void DiscreteProblemBase<dim>::restore(const VectorType &state)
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
  typename DiscreteProblemBase<dim>::VectorType
  DiscreteProblemBase<dim>::relative_solution() const
  {
    VectorType u = current;
    if (use_rigid_lift)
      u += lift;
    return u;
  }

  template <int dim>
  std::pair<double, double> DiscreteProblemBase<dim>::residual_norms_by_field(
    const VectorType &R,
    const VectorType &u) const
  {
    const timing::Scope scope("norms and reductions");
    // Each residual entry divided by its Jacobian diagonal is the size of
    // the Jacobi correction of that unknown; for omega it is taken relative
    // to the local value, so that creeping tails are converged in relative
    // terms (floor 1e-14 of the wall speed), for h = ln g it is already
    // relative (the local model, without ln g, takes omega absolutely).
    // The largest over all processes, omega and ln g apart.
    double norm[2] = {0., 0.};
    for (unsigned int i = 0; i < R.size(); ++i)
      {
        if (R[i] == 0)
          continue;
        const double D = std::abs(jacobian_diagonal[i]);
        const bool   h = !is_h_dof.empty() && is_h_dof[i];
        if (!std::isfinite(R[i]) || D == 0)
          {
            norm[h] = std::numeric_limits<double>::infinity();
            break;
          }
        // the local model (no ln g unknowns) measures omega absolutely
        const double scale =
          (h || is_h_dof.empty()) ?
            1. :
            std::max(std::abs(u[i]), 1e-14 * wall_speed_scale);
        norm[h] = std::max(norm[h], std::abs(R[i]) / (D * scale));
      }
    return {max_over_processes(norm[0]), max_over_processes(norm[1])};
  }

  template <int dim>
  double DiscreteProblemBase<dim>::residual_norm(const VectorType &R,
                                                 const VectorType &u) const
  {
    const auto norms = residual_norms_by_field(R, u);
    return std::max(norms.first, norms.second);
  }

  template <int dim>
  double DiscreteProblemBase<dim>::merit(const VectorType &R) const
  {
    const timing::Scope scope("norms and reductions");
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
          {
            sum = std::numeric_limits<double>::infinity();
            break;
          }
        const double scale =
          (!is_h_dof.empty() && is_h_dof[i]) ? 1. : wall_speed_scale;
        const double x = R[i] / (D * scale);
        sum += x * x;
      }
    return std::sqrt(sum_over_processes(sum) / dof_handler.n_dofs());
  }

  template class DiscreteProblemBase<1>;
  template class DiscreteProblemBase<2>;
  template std::pair<double, double>
  DiscreteProblemBase<1>::shear_rate_integrals(const Vector<double> &) const;
  template std::pair<double, double>
  DiscreteProblemBase<2>::shear_rate_integrals(const Vector<double> &) const;
  template std::pair<double, double>
  DiscreteProblemBase<2>::shear_rate_integrals(
    const TrilinosWrappers::MPI::Vector &) const;
} // namespace granulo::fem
