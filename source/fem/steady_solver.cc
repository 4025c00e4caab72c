#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <granulo/fem/banded_lu.h>
#include <granulo/fem/steady_solver.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace granulo::fem
{
  using namespace dealii;

  namespace
  {
    constexpr unsigned int omega_component = 0;
    constexpr unsigned int h_component     = 1;

    /// mu = sqrt((s |grad omega| / g)^2 + delta^2): delta keeps d mu / d grad
    /// omega smooth where grad omega = 0 (rigid rotation); its effect on mu
    /// is below delta^2 / (2 mu) ~ 1e-24 wherever mu matters.
    constexpr double mu_smoothing = 1e-12;

    std::string format(const double x)
    {
      std::ostringstream s;
      s << std::setprecision(3) << x;
      return s.str();
    }

    /// Add the iterations of one continuation stage to the run's report.
    void append_stage(SolveReport &total, const SolveReport &stage)
    {
      total.iterations += stage.iterations;
      total.residual_history.insert(total.residual_history.end(),
                                    stage.residual_history.begin(),
                                    stage.residual_history.end());
      total.step_lengths.insert(total.step_lengths.end(),
                                stage.step_lengths.begin(),
                                stage.step_lengths.end());
    }

    std::string not_converged(const std::string &method,
                              const std::string &unit,
                              const double       tolerance,
                              const unsigned int max_iterations,
                              const double       norm)
    {
      return method + " did not reach the tolerance " + format(tolerance) +
             " in " + std::to_string(max_iterations) + " " + unit +
             " (last residual " + format(norm) + ")";
    }

    bool finite(const Vector<double> &v)
    {
      for (const double x : v)
        if (!std::isfinite(x))
          return false;
      return true;
    }
  } // namespace

  template <int dim>
  SteadySolver<dim>::SteadySolver(const ProblemParameters &parameters)
    : params(parameters)
  {}

  template <int dim>
  double SteadySolver<dim>::radial_weight(const Point<dim> &p) const
  {
    return params.coordinate_system == CoordinateSystem::axisymmetric ? p[0] :
                                                                        1.;
  }

  template <int dim>
  double SteadySolver<dim>::pressure(const Point<dim> &p) const
  {
    const auto  &L = params.loading;
    const double H = params.geometry.height;
    double       P = L.confining_pressure;
    const bool   vertical_axis =
      params.coordinate_system == CoordinateSystem::cartesian || dim == 2;
    if (L.gravity > 0 && vertical_axis)
      P += params.material.solid_fraction * params.material.grain_density *
           L.gravity * (H - p[dim - 1]);
    return std::max(P, L.pressure_floor);
  }

  template <int dim>
  std::vector<std::pair<std::string, unsigned int>>
  SteadySolver<dim>::walls() const
  {
    if (params.geometry.type == GeometryParameters::Type::plane_shear)
      return {{"bottom", 0}, {"top", 1}};
    return {{"inner", 0}, {"outer", 1}};
  }

  template <int dim>
  bool SteadySolver<dim>::velocity_prescribed_on(unsigned int id) const
  {
    for (const auto &w : walls())
      if (w.second == id)
        return true;
    return false;
  }

  template <int dim>
  double SteadySolver<dim>::prescribed_velocity(unsigned int id) const
  {
    const auto &bc = params.boundary;
    if (params.geometry.type == GeometryParameters::Type::plane_shear)
      return id == 0 ? bc.bottom_wall_velocity : bc.top_wall_velocity;
    return id == 0 ? bc.inner_wall_angular_velocity :
                     bc.outer_wall_angular_velocity;
  }

  template <int dim>
  double SteadySolver<dim>::rigid_velocity() const
  {
    // The equations see only grad omega, so the unknown is the velocity
    // relative to the wall far from the shear band (outer cylinder; bottom
    // of a plane-shear layer, where the pressure is highest): the creeping
    // tail then tends to 0 and keeps relative accuracy, instead of being a
    // difference of 1e-11 on top of the wall speed.
    return prescribed_velocity(
      params.geometry.type == GeometryParameters::Type::plane_shear ? 0 : 1);
  }

  template <int dim>
  double SteadySolver<dim>::wall_velocity(unsigned int id) const
  {
    return velocity_factor * (prescribed_velocity(id) - rigid_velocity());
  }

  template <int dim>
  void SteadySolver<dim>::make_grid()
  {
    const auto &g = params.geometry;
    const auto &d = params.discretization;
    triangulation.clear();
    // Cell sizes along the gap grow geometrically from the inner (or
    // bottom) wall by the factor q, with h_last / h_first = Mesh grading:
    // the shear band sits at that wall and can be far thinner than a grain.
    const bool   planar = g.type == GeometryParameters::Type::plane_shear;
    const double a      = planar ? 0. : g.inner_radius;
    const double b      = planar ? g.height : g.outer_radius;
    const unsigned int n = d.n_cells;
    std::vector<double> steps(n, (b - a) / n);
    if (n > 1 && d.mesh_grading != 1.)
      {
        const double q   = std::pow(d.mesh_grading, 1. / (n - 1));
        double       sum = 0;
        for (unsigned int i = 0; i < n; ++i)
          sum += (steps[i] = std::pow(q, i));
        for (auto &h : steps)
          h *= (b - a) / sum;
      }
    if constexpr (dim == 1)
      GridGenerator::subdivided_hyper_rectangle(triangulation, {steps},
                                                Point<dim>(a), Point<dim>(b),
                                                true);
    else
      GridGenerator::subdivided_hyper_rectangle(
        triangulation,
        {steps, std::vector<double>(d.n_cells_along_z,
                                    g.height / d.n_cells_along_z)},
        Point<dim>(g.inner_radius, 0.), Point<dim>(g.outer_radius, g.height),
        true);
  }

  template <int dim>
  void SteadySolver<dim>::setup_system()
  {
    const unsigned int n_components = nonlocal() ? 2 : 1;
    fe = std::make_unique<FESystem<dim>>(FE_Q<dim>(params.discretization.degree),
                                         n_components);
    dof_handler.reinit(triangulation);
    dof_handler.distribute_dofs(*fe);

    const FEValuesExtractors::Scalar omega(omega_component);
    update_constraints.clear();
    for (const auto &w : walls())
      {
        DoFTools::make_zero_boundary_constraints(dof_handler, w.second,
                                                 update_constraints,
                                                 fe->component_mask(omega));
        if (nonlocal() && params.boundary.fluidity_condition ==
                            BoundaryParameters::FluidityCondition::prescribed)
          DoFTools::make_zero_boundary_constraints(
            dof_handler, w.second, update_constraints,
            fe->component_mask(FEValuesExtractors::Scalar(h_component)));
      }
    update_constraints.close();

    frozen_constraints.clear();
    frozen_constraints.resize(n_components);
    for (unsigned int c = 0; c < n_components; ++c)
      {
        frozen_constraints[c].copy_from(update_constraints);
        const IndexSet frozen = DoFTools::extract_dofs(
          dof_handler, fe->component_mask(FEValuesExtractors::Scalar(c)));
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
               fe->component_mask(FEValuesExtractors::Scalar(h_component))))
          is_h_dof[i] = true;
      }

    DynamicSparsityPattern dsp(dof_handler.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler, dsp);
    sparsity_pattern.copy_from(dsp);
    system_matrix.reinit(sparsity_pattern);
    // 1D: the cell-wise numbering gives a narrow band (about two cells'
    // unknowns), where a banded LU is several times cheaper than UMFPACK.
    banded = sparsity_pattern.bandwidth() <= 64;
    solution.reinit(dof_handler.n_dofs());
    residual.reinit(dof_handler.n_dofs());
    jacobian_diagonal.reinit(dof_handler.n_dofs());
  }

  template <int dim>
  void SteadySolver<dim>::apply_boundary_values(Vector<double> &u) const
  {
    const unsigned int n_components = fe->n_components();
    for (const auto &w : walls())
      {
        Vector<double> values(n_components);
        values[omega_component] = wall_velocity(w.second);
        std::vector<bool> mask(n_components, false);
        mask[omega_component] = true;
        if (nonlocal() && params.boundary.fluidity_condition ==
                            BoundaryParameters::FluidityCondition::prescribed)
          {
            values[h_component] = std::log(params.boundary.wall_fluidity);
            mask[h_component]   = true;
          }
        std::map<types::global_dof_index, double> boundary_values;
        VectorTools::interpolate_boundary_values(
          dof_handler, w.second, Functions::ConstantFunction<dim>(values),
          boundary_values, ComponentMask(mask));
        for (const auto &bv : boundary_values)
          u[bv.first] = bv.second;
      }
  }

  template <int dim>
  void SteadySolver<dim>::set_initial_guess()
  {
    const auto &g      = params.geometry;
    const bool  planar = g.type == GeometryParameters::Type::plane_shear;
    const double a     = planar ? 0. : g.inner_radius;
    const double b     = planar ? g.height : g.outer_radius;
    const double u_a   = wall_velocity(0);
    const double u_b   = wall_velocity(1);
    const unsigned int axis = planar ? dim - 1 : 0;

    velocity_scale = std::max(std::abs(u_a), std::abs(u_b));
    if (velocity_scale == 0)
      velocity_scale = 1.;

    // Shear rate of the straight profile between the walls, and the
    // uniform fluidity that carries it with mu(I) at the mean pressure.
    Point<dim> centre;
    centre[axis] = 0.5 * (a + b);
    if (dim == 2 && !planar)
      centre[1] = 0.5 * g.height;
    const double s_mid     = planar ? 1. : centre[0];
    const double gamma_dot = s_mid * std::abs(u_b - u_a) / (b - a);
    const double C         = params.rheology.inverse_time_scale(pressure(centre));
    initial_inertial_number = std::max(gamma_dot / C, 1e-12);
    const double I_guess   = std::max(gamma_dot / C, 1e-8);
    const double g_guess   = C * I_guess / params.rheology.mu_of_I(I_guess);

    const unsigned int n_components = fe->n_components();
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
                             solution);
    apply_boundary_values(solution);
  }

  template <int dim>
  void SteadySolver<dim>::setup()
  {
    make_grid();
    setup_system();
    set_initial_guess();
  }

  template <int dim>
  template <typename MatrixType>
  void SteadySolver<dim>::assemble_system(
    const Vector<double>            &u,
    const AffineConstraints<double> *constraints,
    MatrixType                      *matrix,
    Vector<double>                  &rhs,
    const Vector<double>            *frozen_stress_ratio) const
  {
    const Rheology    &rh = params.rheology;
    const QGauss<dim>  quadrature(fe->degree + 2);
    FEValues<dim>      fe_values(*fe, quadrature,
                            update_values | update_gradients |
                              update_quadrature_points | update_JxW_values);
    const unsigned int dofs_per_cell = fe->n_dofs_per_cell();
    const unsigned int n_q           = quadrature.size();
    FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
    Vector<double>     cell_rhs(dofs_per_cell);
    std::vector<types::global_dof_index> dof_indices(dofs_per_cell);

    const FEValuesExtractors::Scalar omega(omega_component);
    const FEValuesExtractors::Scalar h(h_component);
    std::vector<Tensor<1, dim>>      grad_omega(n_q), grad_h(n_q);
    std::vector<double>              h_values(n_q);
    std::vector<Tensor<1, dim>>      frozen_grad_omega(n_q);
    std::vector<double>              frozen_h(n_q);
    const double mu_cap = rh.mu_2 - rh.jop_cap * (rh.mu_2 - rh.mu_s);
    hit_jop_cap         = false;

    if (matrix)
      *matrix = 0;
    rhs = 0;

    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        fe_values.reinit(cell);
        cell->get_dof_indices(dof_indices);
        cell_matrix = 0;
        cell_rhs    = 0;
        fe_values[omega].get_function_gradients(u, grad_omega);
        if (nonlocal())
          {
            fe_values[h].get_function_values(u, h_values);
            fe_values[h].get_function_gradients(u, grad_h);
            if (frozen_stress_ratio)
              {
                fe_values[omega].get_function_gradients(*frozen_stress_ratio,
                                                        frozen_grad_omega);
                fe_values[h].get_function_values(*frozen_stress_ratio,
                                                 frozen_h);
              }
          }

        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Point<dim> &x  = fe_values.quadrature_point(q);
            const double      s  = radial_weight(x);
            const double      dV = fe_values.JxW(q) * s;
            const double      P  = pressure(x);
            const double      s2 = s * s;

            if (!nonlocal())
              {
                const double norm_grad = grad_omega[q].norm();
                const double gamma_dot = s * norm_grad;
                const auto   eta       = rh.local_viscosity(gamma_dot, P);
                const Tensor<1, dim> dgamma_dgrad =
                  norm_grad > 0 ? s * grad_omega[q] / norm_grad :
                                  Tensor<1, dim>();
                for (unsigned int i = 0; i < dofs_per_cell; ++i)
                  {
                    const Tensor<1, dim> grad_w =
                      fe_values[omega].gradient(i, q);
                    const double flux_w = grad_omega[q] * grad_w;
                    cell_rhs(i) += eta.value * s2 * flux_w * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          const Tensor<1, dim> grad_phi =
                            fe_values[omega].gradient(j, q);
                          cell_matrix(i, j) +=
                            (eta.value * s2 * (grad_phi * grad_w) +
                             eta.derivative * s2 * flux_w *
                               (dgamma_dgrad * grad_phi)) *
                            dV;
                        }
                  }
                continue;
              }

            const double g     = std::exp(h_values[q]);
            const double inv_g = 1. / g;
            double       mu;
            Tensor<1, dim> dmu_dgrad;
            double         dmu_dh = 0.;
            if (frozen_stress_ratio)
              {
                const double a = s * frozen_grad_omega[q].norm() *
                                 std::exp(-frozen_h[q]);
                mu = std::sqrt(a * a + mu_smoothing * mu_smoothing);
              }
            else
              {
                const double a = s * grad_omega[q].norm() * inv_g;
                mu        = std::sqrt(a * a + mu_smoothing * mu_smoothing);
                dmu_dgrad = (s2 * inv_g * inv_g / mu) * grad_omega[q];
                dmu_dh    = -a * a / mu;
              }
            if (rh.law == Rheology::Law::jop && mu > mu_cap)
              hit_jop_cap = true;

            const auto   G     = rh.local_fluidity(mu, P);
            const auto   K     = rh.inverse_xi_squared(mu);
            const double viscosity = P * inv_g * s2;
            // d/dmu of (g - G) K at fixed g
            const double dsource_dmu = -G.derivative * K.value +
                                       (g - G.value) * K.derivative;

            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                const unsigned int ci = fe->system_to_component_index(i).first;
                if (ci == omega_component)
                  {
                    const Tensor<1, dim> grad_w = fe_values[omega].gradient(i, q);
                    const double         flux_w = grad_omega[q] * grad_w;
                    cell_rhs(i) += viscosity * flux_w * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          const unsigned int cj =
                            fe->system_to_component_index(j).first;
                          if (cj == omega_component)
                            cell_matrix(i, j) +=
                              viscosity *
                              (fe_values[omega].gradient(j, q) * grad_w) * dV;
                          else
                            cell_matrix(i, j) += -viscosity * flux_w *
                                                 fe_values[h].value(j, q) * dV;
                        }
                  }
                else
                  {
                    const double         psi      = fe_values[h].value(i, q);
                    const Tensor<1, dim> grad_psi = fe_values[h].gradient(i, q);
                    const double         flux_psi = grad_h[q] * grad_psi;
                    cell_rhs(i) +=
                      (g * flux_psi + (g - G.value) * K.value * psi) * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          const unsigned int cj =
                            fe->system_to_component_index(j).first;
                          if (cj == h_component)
                            {
                              const double phi = fe_values[h].value(j, q);
                              cell_matrix(i, j) +=
                                (g * phi * flux_psi +
                                 g * (fe_values[h].gradient(j, q) * grad_psi) +
                                 (g * phi * K.value +
                                  dsource_dmu * dmu_dh * phi) *
                                   psi) *
                                dV;
                            }
                          else
                            cell_matrix(i, j) +=
                              dsource_dmu *
                              (dmu_dgrad * fe_values[omega].gradient(j, q)) *
                              psi * dV;
                        }
                  }
              }
          }

        if (constraints)
          {
            if (matrix)
              constraints->distribute_local_to_global(cell_matrix, cell_rhs,
                                                      dof_indices, *matrix,
                                                      rhs);
            else
              constraints->distribute_local_to_global(cell_rhs, dof_indices,
                                                      rhs);
          }
        else
          {
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                rhs(dof_indices[i]) += cell_rhs(i);
                if (matrix)
                  for (unsigned int j = 0; j < dofs_per_cell; ++j)
                    matrix->add(dof_indices[i], dof_indices[j],
                                cell_matrix(i, j));
              }
          }
      }
  }

  template <int dim>
  void SteadySolver<dim>::assemble(bool with_jacobian)
  {
    assemble_system(solution, &update_constraints,
                    with_jacobian ? &system_matrix : nullptr, residual);
    if (with_jacobian)
      for (unsigned int i = 0; i < solution.size(); ++i)
        jacobian_diagonal[i] = system_matrix.diag_element(i);
  }

  template <int dim>
  Vector<double> SteadySolver<dim>::unconstrained_residual() const
  {
    Vector<double> R(dof_handler.n_dofs());
    assemble_system<SparseMatrix<double>>(solution, nullptr, nullptr, R);
    return R;
  }

  template <int dim>
  void
  SteadySolver<dim>::unconstrained_jacobian(SparseMatrix<double> &J) const
  {
    J.reinit(sparsity_pattern);
    Vector<double> R(dof_handler.n_dofs());
    assemble_system(solution, nullptr, &J, R);
  }

  template <int dim>
  double SteadySolver<dim>::scaled_residual_norm(const Vector<double> &R,
                                                 const Vector<double> &u) const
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
          scale = std::max(std::abs(u[i]), 1e-14 * velocity_scale);
        norm = std::max(norm, std::abs(R[i]) / (D * scale));
      }
    return norm;
  }

  template <int dim>
  double SteadySolver<dim>::scaled_residual_rms(const Vector<double> &R) const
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
          (!is_h_dof.empty() && is_h_dof[i]) ? 1. : velocity_scale;
        const double x = R[i] / (D * scale);
        sum += x * x;
      }
    return std::sqrt(sum / R.size());
  }

  template <int dim>
  bool
  SteadySolver<dim>::solve_linearised(const AffineConstraints<double> &constraints,
                                      Vector<double>                  &delta)
  {
    if (banded)
      {
        BandedLU lu;
        if (!lu.factorize(system_matrix))
          return false; // singular
        ++linear_solves;
        lu.solve(delta, residual);
        constraints.distribute(delta);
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
    ++linear_solves;
    direct.vmult(delta, residual);
    constraints.distribute(delta);
    return true;
  }

  template <int dim>
  double SteadySolver<dim>::newton_step(const int    frozen_component,
                                        const double tolerance,
                                        double      &norm)
  {
    const AffineConstraints<double> &constraints =
      frozen_component < 0 ? update_constraints :
                             frozen_constraints[frozen_component];
    assemble_system(solution, &constraints, &system_matrix, residual);
    for (unsigned int i = 0; i < solution.size(); ++i)
      if (!constraints.is_constrained(i))
        jacobian_diagonal[i] = system_matrix.diag_element(i);
    norm = scaled_residual_norm(residual, solution);
    if (norm < tolerance)
      return 0.;

    Vector<double> delta(solution.size());
    if (!solve_linearised(constraints, delta))
      return -1.;

    const double merit0 = scaled_residual_rms(residual);
    // Backtracking (Armijo) on the scaled residual; if no step length gives
    // a decrease, the one with the smallest residual is taken (a
    // non-monotone step, which lets the iteration move the yield point
    // across the kink of g_loc).
    Vector<double> trial(solution.size()), R_trial(solution.size()),
      scaled_delta(solution.size());
    double best_alpha = 0., best_norm = std::numeric_limits<double>::infinity();
    double alpha = 1.;
    for (unsigned int k = 0; k < 12; ++k, alpha *= 0.5)
      {
        scaled_delta.equ(alpha, delta);
        trial = solution;
        trial -= scaled_delta;
        if (!finite(trial))
          continue;
        assemble_system<SparseMatrix<double>>(trial, &constraints, nullptr,
                                              R_trial);
        const double n = scaled_residual_rms(R_trial);
        if (n < best_norm)
          {
            best_norm  = n;
            best_alpha = alpha;
          }
        // The root mean square merit reaches round-off while the relative
        // residual of small omega values can still fall: a step that
        // decreases either is accepted.
        if (!params.solver.line_search || n <= (1. - 1e-4 * alpha) * merit0 ||
            scaled_residual_norm(R_trial, trial) <= (1. - 1e-4 * alpha) * norm)
          {
            best_alpha = alpha;
            break;
          }
      }
    if (best_alpha == 0.)
      return -1.;
    scaled_delta.equ(best_alpha, delta);
    solution -= scaled_delta;
    return best_alpha;
  }

  template <int dim>
  bool SteadySolver<dim>::predict_fluidity(const double tolerance,
                                           double      &start_norm)
  {
    // When A or the wall speeds change, ln g in the creeping tail has to
    // move by decades, and Newton moves it by O(1) per iteration there: the
    // momentum equation is linearised in 1/g = exp(-h). But with mu frozen,
    // g - xi^2(mu) lap g = g_loc(mu) is linear in g, and a Newton
    // correction -delta of h = ln g is a relative correction of g:
    // h += ln(1 - delta) converges in a few steps however many decades the
    // creeping tail has to move (clipped at a factor 1e-4 per step where
    // the linearisation would make g negative).
    const Vector<double> start = solution;
    const unsigned int   solves_before = linear_solves;
    assemble(true);
    start_norm = scaled_residual_norm(residual, solution);
    if (start_norm < tolerance)
      return true;
    double norm;
    // omega at the current g (linear: a step that cannot lower the residual
    // means it is already solved)
    newton_step(h_component, 0., norm);
    // An accepted prediction takes 2-4 corrections; one that needs more is
    // nearly always discarded, so the work spent on it is capped (wide gap:
    // 265 -> 204 linear solves, same iterations).
    solve_fluidity_at_frozen_stress(Vector<double>(solution), 6);
    // omega again, at the predicted g: the stress ratio follows.
    if (finite(solution))
      {
        newton_step(h_component, 0., norm);
        if (finite(solution))
          {
            assemble(true);
            const double predicted_norm =
              scaled_residual_norm(residual, solution);
            const bool better = predicted_norm < start_norm;
            if (params.solver.verbose)
              std::cout << "  fluidity predictor: residual " << std::scientific
                        << std::setprecision(3) << start_norm << " -> "
                        << predicted_norm << (better ? "" : ", discarded")
                        << " (" << linear_solves - solves_before
                        << " linear solves)" << std::endl;
            if (better)
              return true;
          }
      }
    solution = start;
    return false;
  }

  template <int dim>
  unsigned int SteadySolver<dim>::solve_fluidity_at_frozen_stress(
    const Vector<double> &frozen,
    const unsigned int    max_corrections)
  {
    const AffineConstraints<double> &constraints =
      frozen_constraints[omega_component];
    Vector<double> delta(solution.size());
    unsigned int   k = 0;
    while (k < max_corrections)
      {
        assemble_system(solution, &constraints, &system_matrix, residual,
                        &frozen);
        if (!solve_linearised(constraints, delta))
          break;
        ++k;
        double change = 0;
        for (unsigned int i = 0; i < solution.size(); ++i)
          if (is_h_dof[i] && delta[i] != 0)
            {
              const double dh = std::log(std::max(1. - delta[i], 1e-4));
              solution[i] += dh;
              change = std::max(change, std::abs(dh));
            }
        if (change < 1e-2)
          break;
      }
    return k;
  }

  template <int dim>
  bool SteadySolver<dim>::solve_velocity_at_fixed_fluidity()
  {
    const AffineConstraints<double> &constraints =
      frozen_constraints[h_component];
    assemble_system(solution, &constraints, &system_matrix, residual);
    Vector<double> delta(solution.size());
    if (!solve_linearised(constraints, delta))
      return false;
    solution -= delta;
    return finite(solution);
  }

  template <int dim>
  std::vector<typename SteadySolver<dim>::QuadraturePointState>
  SteadySolver<dim>::quadrature_point_states(const Vector<double> &state) const
  {
    const QGauss<dim> quadrature(fe->degree + 2);
    FEValues<dim>     fe_values(*fe, quadrature,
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
          states.push_back({radial_weight(fe_values.quadrature_point(q)),
                            grad_omega[q].norm(), state_h[q], h_values[q],
                            fe_values.JxW(q)});
      }
    return states;
  }

  template <int dim>
  double
  SteadySolver<dim>::implied_speed_difference(const Vector<double> &frozen) const
  {
    double sum = 0;
    for (const auto &q : quadrature_point_states(frozen))
      // mu g / s = |grad omega_frozen| g / g_frozen
      sum += q.grad_omega_norm * std::exp(q.h_solution - q.h_state) * q.JxW;
    return sum;
  }

  template <int dim>
  void SteadySolver<dim>::integrate_velocity(const Vector<double> &frozen)
  {
    // omega(x) = int gamma_dot / s between the walls, accumulated from the
    // wall at rest so that the creeping tail keeps its relative accuracy
    // (a linear solve for omega at fixed g loses it where g spans hundreds
    // of decades: the matrix rows scale with 1/g).
    const auto  &base = fe->base_element(0);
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
    FEValues<dim> fe_values(*fe, quadrature,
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
    std::vector<types::global_dof_index> dof_indices(fe->n_dofs_per_cell());
    for (const auto &c : cells)
      {
        const auto &cell = c.second;
        fe_values.reinit(cell);
        cell->get_dof_indices(dof_indices);
        fe_values[omega].get_function_gradients(frozen, frozen_grad_omega);
        fe_values[h].get_function_values(frozen, frozen_h);
        fe_values[h].get_function_values(solution, h_values);
        if (nodes.empty())
          nodes.push_back(dof_indices[fe->component_to_system_index(
            omega_component, support[0].second)]);
        for (unsigned int k = 0; k + 1 < support.size(); ++k)
          {
            double sum = 0;
            for (unsigned int q = k * piece.size(); q < (k + 1) * piece.size(); ++q)
              // |grad omega| = mu g / s
              sum += frozen_grad_omega[q].norm() *
                     std::exp(h_values[q] - frozen_h[q]) * fe_values.JxW(q);
            pieces.push_back(sum);
            nodes.push_back(dof_indices[fe->component_to_system_index(
              omega_component, support[k + 1].second)]);
          }
      }
    const double u_a = wall_velocity(0), u_b = wall_velocity(1);
    std::vector<double> from_a(nodes.size(), 0.), from_b(nodes.size(), 0.);
    for (std::size_t n = 1; n < nodes.size(); ++n)
      from_a[n] = from_a[n - 1] + pieces[n - 1];
    for (std::size_t n = nodes.size() - 1; n-- > 0;)
      from_b[n] = from_b[n + 1] + pieces[n];
    const double total = from_a.back();
    for (std::size_t n = 0; n < nodes.size(); ++n)
      solution[nodes[n]] = (u_a * from_b[n] + u_b * from_a[n]) / total;
  }

  template <int dim>
  double SteadySolver<dim>::largest_stress_ratio(const Vector<double> &state) const
  {
    double mu_max = 0;
    for (const auto &q : quadrature_point_states(state))
      mu_max = std::max(mu_max, q.s * q.grad_omega_norm * std::exp(-q.h_state));
    return mu_max;
  }

  template <int dim>
  bool SteadySolver<dim>::shoot_stress_level(unsigned int &evaluations)
  {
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
    const double    target = std::abs(wall_velocity(0) - wall_velocity(1));
    if (!(target > 0))
      return false;

    // The shape: omega at the uniform g of the initial guess.
    if (!solve_velocity_at_fixed_fluidity())
      return false;
    Vector<double> shape  = solution;
    const double   mu_max = largest_stress_ratio(shape);
    if (!(mu_max > 0) || !std::isfinite(mu_max))
      return false;
    for (unsigned int i = 0; i < shape.size(); ++i)
      if (!is_h_dof[i])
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
    // -233).
    std::vector<std::pair<double, types::global_dof_index>> nodes;
    {
      std::map<types::global_dof_index, Point<dim>> points;
      DoFTools::map_dofs_to_support_points(MappingQ1<dim>(), dof_handler,
                                           points);
      for (const auto &p : points)
        if (is_h_dof[p.first])
          nodes.emplace_back(p.second[0], p.first);
      std::sort(nodes.begin(), nodes.end());
    }
    auto load = [&](const double x) {
      Point<dim> p;
      p[0] = x;
      return pressure(p) * radial_weight(p) * radial_weight(p);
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
        std::log(std::max(rh.local_fluidity(mu_w, pressure(p_source)).value,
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
      for (std::size_t n = 0; n < nodes.size(); ++n)
        solution[nodes[n].second] = h_source - decay[n];
    };

    Vector<double> frozen = shape;
    bool           first  = true;
    auto           mismatch = [&](const double y) {
      const double mu_w = stress_ratio(y);
      for (unsigned int i = 0; i < frozen.size(); ++i)
        if (!is_h_dof[i])
          frozen[i] = mu_w * shape[i];
      if (first)
        wkb_fluidity(mu_w);
      // From the WKB guess the fluidity needs a few relative corrections;
      // later levels start from the previous fluidity, and one correction
      // is enough for the wall speed, which is set near the wall (the tail
      // is completed at the end).
      const unsigned int corrections =
        solve_fluidity_at_frozen_stress(frozen, first ? 8 : 1);
      first = false;
      ++evaluations;
      const double f = std::log(implied_speed_difference(frozen) / target);
      if (params.solver.verbose)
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
    solve_fluidity_at_frozen_stress(frozen, 8);
    integrate_velocity(frozen);
    return finite(solution);
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_newton()
  {
    return newton_iterations(params.solver.tolerance,
                             params.solver.max_iterations);
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_nonlocal_newton()
  {
    // Continuation along a path t in [0, 1] that starts from an easy
    // problem and ends at the requested one, both geometrically in t:
    // - the non-local amplitude A starts at A_start = 0.08 gap/d, where the
    //   cooperativity length is of the order of the gap and the fluidity is
    //   smooth and close to the uniform initial guess;
    // - the wall speeds start scaled so that the mean inertial number of the
    //   initial guess lies in [1e-3, 3e-3]: creeping flows (mu near mu_s,
    //   where g_loc and xi have their kinks) and near-mu_2 Jop flows are
    //   reached from a moderate flow.
    // When the speeds change by a factor rho, omega and g are both scaled
    // by rho: the stress ratio, hence the stress field, is kept, which is
    // exact where mu(I) is flat (creep) and a good predictor elsewhere.
    // The step in t adapts: it shrinks when a stage fails (restarted from
    // the last converged solution) and grows when a stage converges fast.
    const double A_target = params.rheology.A;
    const auto  &g        = params.geometry;
    const double gap      = g.type == GeometryParameters::Type::plane_shear ?
                              g.height :
                              g.outer_radius - g.inner_radius;
    double A_start = std::max(A_target, 0.08 * gap / params.material.grain_diameter);
    const double speed_start =
      std::clamp(initial_inertial_number, 1e-3, 3e-3) / initial_inertial_number;
    if (A_start == A_target && std::abs(std::log(speed_start)) < 1e-12)
      return solve_newton();

    auto set_amplitude = [&](const double t_new) {
      params.rheology.A = A_start * std::pow(A_target / A_start, t_new);
    };
    auto scale_speeds = [&](const double t_new, const double t_old) {
      const double ratio =
        std::pow(speed_start, 1. - t_new) / std::pow(speed_start, 1. - t_old);
      velocity_factor = std::pow(speed_start, 1. - t_new);
      for (unsigned int i = 0; i < solution.size(); ++i)
        if (!is_h_dof.empty() && is_h_dof[i])
          solution[i] += std::log(ratio);
        else
          solution[i] *= ratio;
      velocity_scale *= ratio;
      apply_boundary_values(solution);
    };

    // The initial guess is remade at the starting speeds, so that its
    // uniform fluidity matches them.
    velocity_factor = speed_start;
    set_initial_guess();
    params.rheology.A = A_start;
    const Vector<double> initial_guess        = solution;
    const double         start_velocity_scale = velocity_scale;

    SolveReport    total;
    unsigned int   smoother_starts = 0;
    // The first step tries the whole path at once (from the converged
    // start, with the predictors this is often enough).
    double         t = 0., dt = 1.;
    Vector<double> last_converged;
    bool           first = true;
    while (true)
      {
        const double t_next = first ? 0. : std::min(1., t + dt);
        last_converged      = solution;
        const double A_before     = params.rheology.A;
        const double speed_before = velocity_factor;
        const bool   final        = t_next >= 1.;
        const double tolerance = final ? params.solver.tolerance : 1e-6;
        // The step in A first, at the old speeds, with the fluidity
        // predicted for it (predict_fluidity: mu frozen, which is right at
        // the speeds mu was computed for); then the speeds, with the
        // scaling predictor. The prediction is kept if it lowers the
        // residual. A step mainly in A whose prediction does not is taken
        // as too long and shortened at once: running Newton from there
        // costs a stage's worth of iterations to fail (unless the step is
        // short already: residual within 100x the stage tolerance).
        set_amplitude(t_next);
        if (params.solver.verbose)
          std::cout << "  continuation: A = " << std::defaultfloat
                    << std::setprecision(4) << params.rheology.A
                    << ", wall speeds x "
                    << std::pow(speed_start, 1. - t_next) << std::endl;
        double     unpredicted_norm = 0;
        const bool prediction_rejected =
          !first && !predict_fluidity(tolerance, unpredicted_norm);
        scale_speeds(t_next, t);
        const bool amplitude_step =
          std::abs(std::log(params.rheology.A / A_before)) >
          std::abs(std::log(velocity_factor / speed_before));
        const bool skip_stage = prediction_rejected && amplitude_step &&
                                unpredicted_norm > 100 * tolerance;
        // Maximum iterations bounds the Newton iterations of all stages.
        const unsigned int remaining =
          params.solver.max_iterations > total.iterations ?
            params.solver.max_iterations - total.iterations :
            0;
        if (remaining == 0)
          {
            total.failure_reason =
              not_converged("Newton", "iterations (all continuation stages)",
                            params.solver.tolerance,
                            params.solver.max_iterations,
                            total.residual_history.empty() ?
                              std::numeric_limits<double>::infinity() :
                              total.residual_history.back());
            params.rheology.A = A_target;
            velocity_factor   = 1.;
            return total;
          }
        SolveReport stage;
        if (skip_stage)
          stage.failure_reason = "the fluidity predictor raised the residual";
        else
          // A long final step gets a stage's budget only: failing fast and
          // shortening it is cheaper than a full budget spent far from the
          // solution.
          stage = newton_iterations(tolerance,
                                    std::min(remaining,
                                             final && t_next - t <= 0.3 ?
                                               params.solver.max_iterations :
                                               30u),
                                    true);
        append_stage(total, stage);
        if (stage.converged)
          {
            total.continuation_stages.push_back(params.rheology.A);
            if (final)
              {
                total.converged = true;
                return total;
              }
            if (!first && stage.iterations < 8)
              dt *= 1.5;
            t     = t_next;
            first = false;
            continue;
          }
        if (first && smoother_starts < 3)
          {
            // Start from an even smoother problem.
            ++smoother_starts;
            A_start *= 4.;
            params.rheology.A = A_start;
            solution          = initial_guess;
            velocity_scale    = start_velocity_scale;
            continue;
          }
        // Back to the last converged point, with a shorter step.
        solution = last_converged;
        set_amplitude(t);
        scale_speeds(t, t_next);
        // scale_speeds rescaled last_converged once more: undo by restoring.
        solution = last_converged;
        dt *= 0.5;
        if (first || dt < 1e-3)
          {
            total.failure_reason =
              stage.failure_reason + " (continuation stalled at A = " +
              format(params.rheology.A) + ", wall speeds x " +
              format(velocity_factor) + ")";
            params.rheology.A = A_target;
            velocity_factor   = 1.;
            return total;
          }
      }
  }

  template <int dim>
  SolveReport SteadySolver<dim>::newton_iterations(const double       tolerance,
                                                   const unsigned int max_iterations,
                                                   const bool give_up_when_stalled)
  {
    // Tiny line-search steps in a row: the iterate is stuck far from the
    // solution, and the remaining budget would be spent without progress.
    constexpr double       tiny_step        = 1. / 64;
    constexpr unsigned int stalled_in_a_row = 4;
    unsigned int           tiny_steps       = 0;
    SolveReport report;
    NonlinearSolverParameters sp = params.solver;
    sp.tolerance      = tolerance;
    sp.max_iterations = max_iterations;
    double norm = 0;
    for (unsigned int it = 0;; ++it)
      {
        const double alpha =
          newton_step(-1, it < sp.max_iterations ? sp.tolerance : 1e300, norm);
        report.residual_history.push_back(norm);
        if (sp.verbose)
          {
            std::cout << "  Newton iteration " << std::setw(2) << it
                      << ": residual " << std::scientific
                      << std::setprecision(3) << norm;
            if (alpha > 0)
              std::cout << "  step " << std::defaultfloat << alpha;
            std::cout << std::endl;
          }
        if (alpha <= 0)
          break;
        report.step_lengths.push_back(alpha);
        report.iterations = it + 1;
        tiny_steps        = alpha < tiny_step ? tiny_steps + 1 : 0;
        if (give_up_when_stalled && tiny_steps == stalled_in_a_row)
          {
            report.failure_reason =
              "Newton stalled: " + std::to_string(stalled_in_a_row) +
              " line-search steps below " + format(tiny_step) +
              " in a row (last residual " + format(norm) + ")";
            return report;
          }
      }
    report.converged = norm < sp.tolerance;
    if (!report.converged)
      report.failure_reason = not_converged("Newton", "iterations",
                                            sp.tolerance, sp.max_iterations,
                                            norm);
    return report;
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_picard()
  {
    SolveReport report;
    const auto &sp = params.solver;
    assemble(true);
    double norm = scaled_residual_norm(residual, solution);
    report.residual_history.push_back(norm);
    for (unsigned int it = 1; it <= sp.max_iterations && !(norm < sp.tolerance);
         ++it)
      {
        double inner;
        newton_step(h_component, 0., inner);     // omega at fixed g
        newton_step(omega_component, 0., inner); // g at fixed omega
        assemble_system<SparseMatrix<double>>(solution, &update_constraints,
                                              nullptr, residual);
        norm = scaled_residual_norm(residual, solution);
        report.residual_history.push_back(norm);
        report.iterations = it;
        if (sp.verbose && (it < 10 || it % 50 == 0))
          std::cout << "  Picard sweep " << std::setw(4) << it << ": residual "
                    << std::scientific << std::setprecision(3) << norm
                    << std::endl;
      }
    report.converged = norm < sp.tolerance;
    if (!report.converged)
      report.failure_reason = not_converged("Picard", "sweeps", sp.tolerance,
                                            sp.max_iterations, norm);
    return report;
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve_local()
  {
    // Continuation on the yield-stress regularisation: each stage starts
    // from the previous, much smoother, solution.
    const double target = params.rheology.local_regularisation;
    std::vector<double> stages;
    for (double I_reg = 1e-2; I_reg > target * 1.0001; I_reg *= 0.1)
      stages.push_back(I_reg);
    stages.push_back(target);

    SolveReport total;
    for (const double I_reg : stages)
      {
        params.rheology.local_regularisation = I_reg;
        if (params.solver.verbose)
          std::cout << "  local model, regularisation I_reg = "
                    << std::defaultfloat << I_reg << std::endl;
        SolveReport stage = solve_newton();
        append_stage(total, stage);
        total.continuation_stages.push_back(I_reg);
        if (!stage.converged)
          {
            total.failure_reason = stage.failure_reason +
                                   " at regularisation I_reg = " +
                                   std::to_string(I_reg);
            return total;
          }
      }
    total.converged = true;
    return total;
  }

  template <int dim>
  SolveReport SteadySolver<dim>::solve()
  {
    Timer timer;
    linear_solves = 0;
    SolveReport          report;
    const Vector<double> plain_guess = solution;
    unsigned int         evaluations = 0;
    const bool           shot =
      nonlocal() && params.solver.shooting && shoot_stress_level(evaluations);
    if (!shot)
      solution = plain_guess;
    bool fell_back = false;
    if (!nonlocal())
      report = solve_local();
    else if (params.solver.method == NonlinearSolverParameters::Method::picard)
      report = solve_picard();
    else if (shot)
      {
        // From the shot state Newton needs 2-8 iterations; a stage's budget,
        // then the continuation from the plain initial guess.
        report = newton_iterations(params.solver.tolerance,
                                   std::min(params.solver.max_iterations, 30u),
                                   true);
        if (!report.converged &&
            report.iterations < params.solver.max_iterations)
          {
            if (params.solver.verbose)
              std::cout << "  Newton from the shooting state failed ("
                        << report.failure_reason
                        << "); continuation from the initial guess" << std::endl;
            solution = plain_guess;
            // the iterations spent count against Maximum iterations
            const unsigned int max_iterations = params.solver.max_iterations;
            params.solver.max_iterations -= report.iterations;
            const SolveReport fallback = solve_nonlocal_newton();
            params.solver.max_iterations = max_iterations;
            append_stage(report, fallback);
            report.converged           = fallback.converged;
            fell_back                  = true;
            report.failure_reason      = fallback.failure_reason;
            report.continuation_stages = fallback.continuation_stages;
          }
      }
    else
      report = solve_nonlocal_newton();
    report.from_shooting        = shot && !fell_back;
    report.shooting_evaluations = evaluations;
    if (report.converged && hit_jop_cap)
      {
        report.converged = false;
        report.failure_reason =
          "the stress ratio reached the Jop cap just below mu_2: the imposed "
          "wall speed needs mu >= mu_2 (reduce the speed or raise mu_2)";
      }
    report.wall_time_s   = timer.wall_time();
    report.linear_solves = linear_solves;
    return report;
  }

  template <int dim>
  std::map<std::string, double> SteadySolver<dim>::wall_loads() const
  {
    const Vector<double> R = unconstrained_residual();
    const FEValuesExtractors::Scalar omega(omega_component);
    const double factor =
      params.coordinate_system == CoordinateSystem::axisymmetric ? 2. * M_PI :
                                                                   1.;
    std::map<std::string, double> loads;
    for (const auto &w : walls())
      {
        const IndexSet wall_dofs = DoFTools::extract_boundary_dofs(
          dof_handler, fe->component_mask(omega), {types::boundary_id(w.second)});
        double sum = 0;
        for (const auto i : wall_dofs)
          sum += R[i];
        loads[w.first] = factor * sum;
      }
    return loads;
  }

  namespace
  {
    template <int dim>
    PointValues derive(const ProblemParameters &p,
                       const Point<dim>        &x,
                       const double             s,
                       const double             P,
                       const double             omega,
                       const Tensor<1, dim>    &grad_omega,
                       const double             h,
                       const bool               nonlocal)
    {
      const Rheology &rh = p.rheology;
      PointValues     v;
      v.coordinate = x[0];
      v.omega      = omega;
      v.velocity   = s * omega;
      v.P          = P;
      v.gamma_dot  = s * grad_omega.norm();
      v.I          = v.gamma_dot / rh.inverse_time_scale(P);
      if (nonlocal)
        {
          v.g  = std::exp(h);
          v.mu = v.gamma_dot / v.g;
        }
      else
        {
          v.mu = rh.local_viscosity(v.gamma_dot, P).value * v.gamma_dot / P;
          v.g  = v.mu > 0 ? v.gamma_dot / v.mu : 0.;
        }
      v.phi = rh.packing_fraction(v.I);
      return v;
    }
  } // namespace

  template <int dim>
  PointValues SteadySolver<dim>::point_values(const Point<dim> &p) const
  {
    const MappingQ1<dim> mapping;
    Vector<double>       values(fe->n_components());
    VectorTools::point_value(mapping, dof_handler, solution, p, values);
    std::vector<Tensor<1, dim>> gradients(fe->n_components());
    VectorTools::point_gradient(mapping, dof_handler, solution, p, gradients);
    return derive<dim>(params, p, radial_weight(p), pressure(p),
                       values[omega_component] + rigid_velocity(),
                       gradients[omega_component],
                       nonlocal() ? values[h_component] : 0., nonlocal());
  }

  template <int dim>
  std::vector<PointValues> SteadySolver<dim>::profile() const
  {
    std::vector<std::pair<double, PointValues>> samples;
    const unsigned int p = fe->degree;
    const FEValuesExtractors::Scalar omega(omega_component);
    const FEValuesExtractors::Scalar h(h_component);

    auto collect = [&](auto &fe_values, unsigned int n) {
      std::vector<double>         omega_values(n), h_values(n, 0.);
      std::vector<Tensor<1, dim>> grad_omega(n);
      fe_values[omega].get_function_values(solution, omega_values);
      fe_values[omega].get_function_gradients(solution, grad_omega);
      if (nonlocal())
        fe_values[h].get_function_values(solution, h_values);
      for (unsigned int q = 0; q < n; ++q)
        {
          const Point<dim> &x = fe_values.quadrature_point(q);
          PointValues       v = derive<dim>(params, x, radial_weight(x),
                                      pressure(x),
                                      omega_values[q] + rigid_velocity(),
                                      grad_omega[q], h_values[q], nonlocal());
          samples.emplace_back(x[0], v);
        }
    };

    if constexpr (dim == 1)
      {
        const QIterated<dim> points(QTrapezoid<1>(), p);
        FEValues<dim>        fe_values(*fe, points,
                                update_values | update_gradients |
                                  update_quadrature_points);
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            fe_values.reinit(cell);
            collect(fe_values, points.size());
          }
      }
    else
      {
        const QIterated<dim - 1> points(QTrapezoid<1>(), p);
        FEFaceValues<dim>        fe_values(*fe, points,
                                    update_values | update_gradients |
                                      update_quadrature_points);
        for (const auto &cell : dof_handler.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 3)
              {
                fe_values.reinit(cell, f);
                collect(fe_values, points.size());
              }
      }

    // Order along the coordinate and drop the duplicates at shared vertices
    // (gradients there are one-sided; the first one is kept).
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto &a, const auto &b) { return a.first < b.first; });
    std::vector<PointValues> result;
    const double             length = samples.back().first - samples.front().first;
    for (const auto &s : samples)
      if (result.empty() ||
          s.first - result.back().coordinate > 1e-12 * length)
        result.push_back(s.second);
    return result;
  }

  template <int dim>
  void SteadySolver<dim>::write_vtu(const std::string &directory) const
  {
    DataOut<dim> data_out;
    data_out.attach_dof_handler(dof_handler);
    std::vector<std::string> names = {params.coordinate_system ==
                                          CoordinateSystem::axisymmetric ?
                                        "omega" :
                                        "v_x"};
    if (nonlocal())
      names.push_back("log_g");
    Vector<double> absolute = solution;
    for (const auto i : DoFTools::extract_dofs(
           dof_handler,
           fe->component_mask(FEValuesExtractors::Scalar(omega_component))))
      absolute[i] += rigid_velocity();
    data_out.add_data_vector(absolute, names);
    data_out.build_patches(fe->degree);
    const std::string vtu = "solution.vtu";
    std::ofstream     out(directory + "/" + vtu);
    data_out.write_vtu(out);
    std::ofstream pvd(directory + "/solution.pvd");
    DataOutBase::write_pvd_record(pvd, {{0., vtu}});
  }

  template class SteadySolver<1>;
  template class SteadySolver<2>;
} // namespace granulo::fem
