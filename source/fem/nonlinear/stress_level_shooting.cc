// 1D start of the non-local solve by shooting on the stress level (see
// shoot_stress_level below).

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <granulo/fem/fluidity_predictor.h>
#include <granulo/fem/fluidity_floor.h>
#include <granulo/fem/stress_level_shooting.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    bool finite(const Vector<double> &v)
    {
      for (const double x : v)
        if (!std::isfinite(x))
          return false;
      return true;
    }

  /// Fields of @p state (and h of the current solution) at a quadrature
  /// point.
  struct QuadraturePointState
  {
    double s, grad_omega_norm, h_state, h_solution, JxW;
  };

  template <int dim>
  std::vector<QuadraturePointState>
  quadrature_point_states(const DiscreteProblem<dim> &problem,
                          const Vector<double>       &state)
  {
    const auto &fe          = problem.fe();
    const auto &dof_handler = problem.dofs();
    const auto &solution    = problem.solution();
    const auto &physics     = problem.physics_of();
    const QGauss<dim> quadrature(fe.degree + 2);
    FEValues<dim>     fe_values(fe, quadrature,
                            update_values | update_gradients |
                              update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Scalar omega(omega_component);
    const FEValuesExtractors::Scalar h(h_component);
    const unsigned int               n_q = quadrature.size();
    std::vector<Tensor<1, dim>>      grad_omega(n_q);
    std::vector<double>              state_h(n_q), h_values(n_q);
    std::vector<QuadraturePointState> states;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[omega].get_function_gradients(state, grad_omega);
        fe_values[h].get_function_values(state, state_h);
        fe_values[h].get_function_values(solution, h_values);
        for (unsigned int q = 0; q < n_q; ++q)
          states.push_back({physics.radial_weight(fe_values.quadrature_point(q)),
                            grad_omega[q].norm(), state_h[q], h_values[q],
                            fe_values.JxW(q)});
      }
    return states;
  }

  /// The wall-speed difference int mu g / s dx that the stress ratio of
  /// @p frozen and the current g imply (gamma_dot = mu g).
  template <int dim>
  double implied_speed_difference(const DiscreteProblem<dim> &problem,
                                  const Vector<double>       &frozen)
  {
    double sum = 0;
    for (const auto &q : quadrature_point_states(problem, frozen))
      // mu g / s = |grad omega_frozen| g / g_frozen
      sum += q.grad_omega_norm * std::exp(q.h_solution - q.h_state) * q.JxW;
    return sum;
  }

  /// omega from gamma_dot = mu g, with mu from @p frozen and the current
  /// g, integrated from the wall at rest and scaled to the wall speeds.
  template <int dim>
  void integrate_velocity(DiscreteProblem<dim> &problem,
                          const Vector<double> &frozen)
  {
    const auto &fe          = problem.fe();
    const auto &dof_handler = problem.dofs();
    auto       &solution    = problem.solution();
    // omega(x) = int gamma_dot / s between the walls, accumulated from the
    // wall at rest so that the creeping tail keeps its relative accuracy
    // (a linear solve for omega at fixed g loses it where g spans hundreds
    // of decades: the matrix rows scale with 1/g).
    const auto  &base = fe.base_element(0);
    std::vector<std::pair<double, unsigned int>> support; // z, base index
    for (unsigned int j = 0; j < base.n_dofs_per_cell(); ++j)
      support.emplace_back(base.get_unit_support_points()[j][0], j);
    std::sort(support.begin(), support.end());
    const QGauss<1>       piece(4);
    std::vector<Point<dim>> points;
    std::vector<double>     weights;
    for (unsigned int k = 0; k + 1 < support.size(); ++k)
      for (unsigned int q = 0; q < piece.size(); ++q)
        {
          const double length = support[k + 1].first - support[k].first;
          Point<dim>   p;
          p[0] = support[k].first + length * piece.point(q)[0];
          points.push_back(p);
          weights.push_back(length * piece.weight(q));
        }
    const Quadrature<dim> quadrature(points, weights);
    FEValues<dim> fe_values(fe, quadrature,
                            update_values | update_gradients | update_JxW_values);
    const FEValuesExtractors::Scalar omega(omega_component);
    const FEValuesExtractors::Scalar h(h_component);
    std::vector<Tensor<1, dim>>      frozen_grad_omega(points.size());
    std::vector<double>              frozen_h(points.size()), h_values(points.size());

    std::vector<std::pair<double, typename DoFHandler<dim>::active_cell_iterator>>
      cells;
    for (const auto &cell : dof_handler.active_cell_iterators())
      cells.emplace_back(cell->center()[0], cell);
    std::sort(cells.begin(), cells.end(),
              [](const auto &a, const auto &b) { return a.first < b.first; });

    // nodes along the gap (omega dofs) and the integral between neighbours
    std::vector<types::global_dof_index> nodes;
    std::vector<double>                  pieces;
    std::vector<types::global_dof_index> dof_indices(fe.n_dofs_per_cell());
    for (const auto &c : cells)
      {
        const auto &cell = c.second;
        fe_values.reinit(cell);
        cell->get_dof_indices(dof_indices);
        fe_values[omega].get_function_gradients(frozen, frozen_grad_omega);
        fe_values[h].get_function_values(frozen, frozen_h);
        fe_values[h].get_function_values(solution, h_values);
        if (nodes.empty())
          nodes.push_back(dof_indices[fe.component_to_system_index(
            omega_component, support[0].second)]);
        for (unsigned int k = 0; k + 1 < support.size(); ++k)
          {
            double sum = 0;
            for (unsigned int q = k * piece.size(); q < (k + 1) * piece.size(); ++q)
              // |grad omega| = mu g / s
              sum += frozen_grad_omega[q].norm() *
                     std::exp(h_values[q] - frozen_h[q]) * fe_values.JxW(q);
            pieces.push_back(sum);
            nodes.push_back(dof_indices[fe.component_to_system_index(
              omega_component, support[k + 1].second)]);
          }
      }
    const double u_a = problem.wall_velocity(0), u_b = problem.wall_velocity(1);
    std::vector<double> from_a(nodes.size(), 0.), from_b(nodes.size(), 0.);
    for (std::size_t n = 1; n < nodes.size(); ++n)
      from_a[n] = from_a[n - 1] + pieces[n - 1];
    for (std::size_t n = nodes.size() - 1; n-- > 0;)
      from_b[n] = from_b[n + 1] + pieces[n];
    const double total = from_a.back();
    for (std::size_t n = 0; n < nodes.size(); ++n)
      solution[nodes[n]] = (u_a * from_b[n] + u_b * from_a[n]) / total;
  }

  /// Largest stress ratio s |grad omega| / g of @p state over the
  /// quadrature points.
  template <int dim>
  double largest_stress_ratio(const DiscreteProblem<dim> &problem,
                              const Vector<double>       &state)
  {
    double mu_max = 0;
    for (const auto &q : quadrature_point_states(problem, state))
      mu_max = std::max(mu_max, q.s * q.grad_omega_norm * std::exp(-q.h_state));
    return mu_max;
  }

  } // namespace

  template <int dim>
  bool shoot_stress_level(DiscreteProblem<dim> &problem,
                          unsigned int         &evaluations)
  {
    const ProblemParameters &params      = problem.parameters();
    const Physics<dim>      &physics     = problem.physics_of();
    const auto              &dof_handler = problem.dofs();
    auto                    &solution    = problem.solution();
    auto is_h_dof = [&](const unsigned int i) { return problem.is_log_fluidity(i); };
    evaluations = 0;
    // In 1D the stress is statically determinate: the momentum equation
    // says s^3 P mu = const (axisymmetric; P mu = const in plane shear), so
    // mu = mu_w m(x) with a known shape m (max 1) and one unknown level,
    // the largest stress ratio mu_w. For a given mu_w the fluidity equation
    // is linear in g, and the wall-speed difference follows from
    // gamma_dot = mu g. mu_w is found by a secant iteration on
    // ln(speed difference), in y = ln(mu_w - mu_s) (Jop law: the logit of
    // mu_w between mu_s and the cap below mu_2), where the speed is a
    // smooth power of mu_w - mu_s (~3 in creep, ~1 in flow). This replaces
    // the continuation, which has to find the same level by Newton: with
    // v ~ (mu_w - mu_s)^3 in creep, Newton approaches it slowly.
    if (dim != 1 || params.boundary.fluidity_condition !=
                      BoundaryParameters::FluidityCondition::zero_flux)
      return false;
    const Rheology &rh     = params.rheology;
    const double    target = std::abs(problem.wall_velocity(0) - problem.wall_velocity(1));
    if (!(target > 0))
      return false;

    // The shape: omega at the uniform g of the initial guess.
    if (!fluidity_predictor::solve_velocity_at_fixed_fluidity(problem))
      return false;
    Vector<double> shape  = solution;
    const double   mu_max = largest_stress_ratio(problem, shape);
    if (!(mu_max > 0) || !std::isfinite(mu_max))
      return false;
    for (unsigned int i = 0; i < shape.size(); ++i)
      if (!is_h_dof(i))
        shape[i] /= mu_max;

    const bool   jop    = rh.law == Rheology::Law::jop;
    const double mu_top = rh.mu_2 - rh.jop_cap * (rh.mu_2 - rh.mu_s);
    auto         stress_ratio = [&](const double y) {
      if (!jop)
        return rh.mu_s + std::exp(y);
      return rh.mu_s + (mu_top - rh.mu_s) / (1. + std::exp(-y));
    };
    // First fluidity: the WKB decay g ~ g_loc(mu_w) exp(-int dx / xi(mu))
    // away from the wall of largest stress (mu = mu_w P_w s_w^2 / (P s^2)),
    // so that the relative corrections only have to refine a creeping tail
    // that can span hundreds of e-foldings (gap of 200 d: ln g from 3 to
    // -233; 1D: down to the fluidity floor, ln g = -69).
    std::vector<std::pair<double, types::global_dof_index>> nodes;
    {
      std::map<types::global_dof_index, Point<dim>> points;
      DoFTools::map_dofs_to_support_points(MappingQ1<dim>(), dof_handler,
                                           points);
      for (const auto &p : points)
        if (is_h_dof(p.first))
          nodes.emplace_back(p.second[0], p.first);
      std::sort(nodes.begin(), nodes.end());
    }
    auto load = [&](const double x) {
      Point<dim> p;
      p[0] = x;
      return physics.pressure(p) * physics.radial_weight(p) * physics.radial_weight(p);
    };
    double load_min = std::numeric_limits<double>::infinity();
    std::size_t source = 0;
    for (std::size_t n = 0; n < nodes.size(); ++n)
      if (load(nodes[n].first) < load_min)
        {
          load_min = load(nodes[n].first);
          source   = n;
        }
    auto wkb_fluidity = [&](const double mu_w) {
      Point<dim> p_source;
      p_source[0] = nodes[source].first;
      const double h_source =
        std::log(std::max(rh.local_fluidity(mu_w, physics.pressure(p_source)).value,
                          1e-300));
      std::vector<double> decay(nodes.size(), 0.);
      auto rate = [&](const std::size_t n) {
        return std::sqrt(
          rh.inverse_xi_squared(mu_w * load_min / load(nodes[n].first)).value);
      };
      for (std::size_t n = source + 1; n < nodes.size(); ++n)
        decay[n] = decay[n - 1] + 0.5 * (rate(n) + rate(n - 1)) *
                                    (nodes[n].first - nodes[n - 1].first);
      for (std::size_t n = source; n-- > 0;)
        decay[n] = decay[n + 1] + 0.5 * (rate(n) + rate(n + 1)) *
                                    (nodes[n + 1].first - nodes[n].first);
      // not below the fluidity floor, where the tail of the solution stops
      // (a deeper WKB tail underflows: g = 0 makes the fluidity solve
      // singular, and the shooting then fell back to the continuation)
      const double h_floor = std::log(fluidity_floor);
      for (std::size_t n = 0; n < nodes.size(); ++n)
        solution[nodes[n].second] = std::max(h_source - decay[n], h_floor);
    };

    Vector<double> frozen = shape;
    bool           first  = true;
    auto           mismatch = [&](const double y) {
      const double mu_w = stress_ratio(y);
      for (unsigned int i = 0; i < frozen.size(); ++i)
        if (!is_h_dof(i))
          frozen[i] = mu_w * shape[i];
      if (first)
        wkb_fluidity(mu_w);
      // From the WKB guess the fluidity needs a few relative corrections;
      // later levels start from the previous fluidity, and one correction
      // is enough for the wall speed, which is set near the wall (the tail
      // is completed at the end).
      const unsigned int corrections =
        fluidity_predictor::solve_fluidity_at_frozen_stress(problem, frozen, first ? 8 : 1);
      first = false;
      ++evaluations;
      const double f = std::log(implied_speed_difference(problem, frozen) / target);
      if (problem.verbose())
        std::cout << "  stress level: mu_w = " << std::setprecision(8) << mu_w
                  << ", ln(speed / target) = " << std::setprecision(3) << f
                  << " (" << corrections << " fluidity solves)" << std::endl;
      return f;
    };

    // Secant on f(y) = ln(speed / target), from 0.05 above mu_s with a
    // first slope guess of 2 (between creep, 3, and flow, 1). The speed
    // grows with the stress level: the slope is kept positive and the step
    // bounded.
    double y = jop ? std::log(0.05 / (mu_top - rh.mu_s - 0.05)) : std::log(0.05);
    double f = mismatch(y);
    double y_old = 0., f_old = 0.;
    for (unsigned int k = 0; std::isfinite(f) && std::abs(f) >= 1e-3; ++k)
      {
        if (k == 15)
          return false;
        double slope = k == 0 ? 2. : (f - f_old) / (y - y_old);
        if (!(slope > 0.2))
          slope = 0.2;
        y_old = y;
        f_old = f;
        y -= std::clamp(f / slope, -5., 5.);
        f = mismatch(y);
      }
    if (!std::isfinite(f))
      return false;
    // The tail of g to relative accuracy, then omega consistent with g.
    fluidity_predictor::solve_fluidity_at_frozen_stress(problem, frozen, 8);
    integrate_velocity(problem, frozen);
    return finite(solution);
  }

  template bool shoot_stress_level(DiscreteProblem<1> &, unsigned int &);
  template bool shoot_stress_level(DiscreteProblem<2> &, unsigned int &);
} // namespace granulo::fem
