#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/cell_stress_ratio.h>
#include <granulo/fem/fluidity_floor.h>
#include <granulo/fem/physics.h>
#include <granulo/fem/rigid_lift_gradient.h>

#include <algorithm>
#include <cmath>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  double Physics<dim>::stress_ratio(const double          s,
                                    const Tensor<1, dim> &grad_omega,
                                    const double          h)
  {
    const double a = s * grad_omega.norm() * std::exp(-h);
    return std::sqrt(a * a + mu_smoothing * mu_smoothing);
  }

  template <int dim>
  double Physics<dim>::cell_stress_ratio_width() const
  {
    return dim == 2 ? params.discretization.cell_stress_ratio_width : 0.;
  }

  template <int dim>
  Physics<dim>::Physics(const ProblemParameters &parameters)
    : logarithmic_rows(
        parameters.discretization.logarithmic_fluidity_rows(dim))
    , params(parameters)
  {}

  template <int dim>
  bool Physics<dim>::nonlocal() const
  {
    return params.rheology.model == Rheology::Model::nonlocal;
  }

  template <int dim>
  double Physics<dim>::radial_weight(const Point<dim> &p) const
  {
    return params.coordinate_system == CoordinateSystem::axisymmetric ? p[0] :
                                                                        1.;
  }

  template <int dim>
  double Physics<dim>::surcharge() const
  {
    const auto &L = params.loading;
    if (dim == 2 && !params.boundary.top_plate && L.gravity > 0)
      return L.surcharge * params.material.solid_fraction *
             params.material.grain_density * L.gravity *
             params.material.grain_diameter;
    return 0.;
  }

  template <int dim>
  double Physics<dim>::top_pressure() const
  {
    return params.loading.confining_pressure + surcharge();
  }

  template <int dim>
  double Physics<dim>::pressure(const Point<dim> &p) const
  {
    const auto  &L = params.loading;
    const double H = params.geometry.height;
    double       P = top_pressure();
    const bool   vertical_axis =
      params.coordinate_system == CoordinateSystem::cartesian || dim == 2;
    if (L.gravity > 0 && vertical_axis)
      P += params.material.solid_fraction * params.material.grain_density *
           L.gravity * (H - p[dim - 1]);
    return std::max(P, L.pressure_floor);
  }

  template <int dim>
  template <typename MatrixType, typename VectorType>
  void Physics<dim>::assemble(const DoFHandler<dim>           &dof_handler,
                              const FiniteElement<dim>        &fe_base,
                              const VectorType                &u,
                              const AffineConstraints<double> *constraints,
                              MatrixType                      *matrix,
                              VectorType                      &rhs,
                              const VectorType *frozen_stress_ratio,
                              const VectorType *rigid_lift) const
  {
    const FiniteElement<dim> *fe = &fe_base;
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
    std::vector<double>              shape_value(dofs_per_cell);
    std::vector<Tensor<1, dim>>      shape_grad(dofs_per_cell);
    std::vector<unsigned int>        component(dofs_per_cell);
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      component[i] = fe->system_to_component_index(i).first;
    const double mu_cap = rh.mu_2 - rh.jop_cap * (rh.mu_2 - rh.mu_s);
    hit_jop_cap         = false;
    CellStressRatio cell_mu(cell_stress_ratio_width());
    std::vector<double>              mu_q(n_q), JxW(n_q);
    std::vector<std::vector<double>> dmu_q(n_q,
                                           std::vector<double>(dofs_per_cell));
    std::vector<std::vector<double>> shape_h(dofs_per_cell,
                                             std::vector<double>(n_q, 0.));

    if (matrix)
      *matrix = 0;
    rhs = 0;

    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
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
        if (rigid_lift)
          add_lift_gradient(fe_values, dof_indices, *rigid_lift, grad_omega,
                            frozen_stress_ratio ? &frozen_grad_omega : nullptr);

        // the pointwise stress ratio mu(q) and its derivatives over the
        // cell's dofs, then the one the fluidity source sees
        // (cell_stress_ratio.h)
        if (nonlocal())
          {
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const double s = radial_weight(fe_values.quadrature_point(q));
                JxW[q]         = fe_values.JxW(q);
                if (frozen_stress_ratio)
                  {
                    mu_q[q] = stress_ratio(s, frozen_grad_omega[q], frozen_h[q]);
                    continue;
                  }
                const double inv_g = std::exp(-h_values[q]);
                const double a     = s * grad_omega[q].norm() * inv_g;
                const double mu = std::sqrt(a * a + mu_smoothing * mu_smoothing);
                mu_q[q]         = mu;
                if (!matrix)
                  continue; // residual only: no derivatives
                // s^2 / g^2 overflows below g ~ 1e-154 (an iterate under
                // the fluidity floor): (s / g)^2 / mu as (s / g) (s / g / mu)
                const Tensor<1, dim> dmu_dgrad =
                  (h_values[q] > -300. ? s * s * inv_g * inv_g / mu :
                                         (s * inv_g) * (s * inv_g / mu)) *
                  grad_omega[q];
                const double dmu_dh = -a * a / mu;
                for (unsigned int j = 0; j < dofs_per_cell; ++j)
                  dmu_q[q][j] = component[j] == omega_component ?
                                  dmu_dgrad * fe_values.shape_grad(j, q) :
                                  dmu_dh * fe_values.shape_value(j, q);
              }
            const std::vector<double> &h_of_mu =
              frozen_stress_ratio ? frozen_h : h_values;
            const bool derivatives = matrix && !frozen_stress_ratio;
            if (derivatives && cell_mu.active())
              for (unsigned int j = 0; j < dofs_per_cell; ++j)
                if (component[j] == h_component)
                  for (unsigned int q = 0; q < n_q; ++q)
                    shape_h[j][q] = fe_values.shape_value(j, q);
            cell_mu.reinit(mu_q, h_of_mu, JxW, derivatives ? &dmu_q : nullptr,
                           derivatives ? &shape_h : nullptr);
          }

        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Point<dim> &x  = fe_values.quadrature_point(q);
            const double      s  = radial_weight(x);
            const double      dV = fe_values.JxW(q) * s;
            const double      P  = pressure(x);
            const double      s2 = s * s;
            // every element is primitive: a shape function's value and
            // gradient are those of its one component
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                shape_value[i] = fe_values.shape_value(i, q);
                shape_grad[i]  = fe_values.shape_grad(i, q);
              }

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
                    const Tensor<1, dim> &grad_w = shape_grad[i];
                    const double flux_w = grad_omega[q] * grad_w;
                    cell_rhs(i) += eta.value * s2 * flux_w * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          const Tensor<1, dim> &grad_phi = shape_grad[j];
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
            // the stress ratio of the fluidity source; d mu / d u_j is
            // cell_mu.derivative(q, j) (none with a frozen stress ratio)
            const double mu = cell_mu.value(q);
            if (rh.law == Rheology::Law::jop && mu > mu_cap)
              hit_jop_cap = true;

            // 1D: g_loc plus the fluidity floor (fluidity_floor.h), a
            // constant, so G.derivative is that of g_loc. Not (yet) in 2D,
            // whose results and iteration counts it would change where a
            // rigid zone's g falls below 1e-30 1/s (split bottom).
            auto G = rh.local_fluidity(mu, P);
            if constexpr (dim == 1)
              G.value += fluidity_floor;

            const auto   K     = rh.inverse_xi_squared(mu);
            const double viscosity = P * inv_g * s2;
            // d/dmu of (g - G) K at fixed g
            const double dsource_dmu = -G.derivative * K.value +
                                       (g - G.value) * K.derivative;
            const double f_omega =
              forcing ? forcing->value(x, omega_component) : 0.;
            const double f_h = forcing ? forcing->value(x, h_component) : 0.;

            // The fluidity equation div grad g = (g - g_loc) / xi^2 = K (g -
            // G) in weak form, tested with psi (linear in g):
            //   g grad h . grad psi + (g - G) K psi = f psi,
            // or with psi / g (Riccati in h = ln g, logarithmic_rows):
            //   grad h . grad psi - |grad h|^2 psi + S psi = f / g psi,
            // S = (g - G) K / g.
            const double gh2 = logarithmic_rows ? grad_h[q] * grad_h[q] : 0.;
            const double S   = (g - G.value) * K.value * inv_g;
            // logarithmic rows: dS/dh at fixed mu (with the forcing's
            // -f / g), and dS/dmu; linear rows: d((g - G) K)/dmu
            const double dS_dh  = G.value * K.value * inv_g + f_h * inv_g;
            const double dS_dmu =
              logarithmic_rows ? dsource_dmu * inv_g : dsource_dmu;

            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                if (component[i] == omega_component)
                  {
                    const Tensor<1, dim> &grad_w = shape_grad[i];
                    const double          flux_w = grad_omega[q] * grad_w;
                    cell_rhs(i) += viscosity * flux_w * dV;
                    if (forcing)
                      cell_rhs(i) -= f_omega * shape_value[i] * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          if (component[j] == omega_component)
                            cell_matrix(i, j) +=
                              viscosity * (shape_grad[j] * grad_w) * dV;
                          else
                            cell_matrix(i, j) +=
                              -viscosity * flux_w * shape_value[j] * dV;
                        }
                  }
                else
                  {
                    const double          psi      = shape_value[i];
                    const Tensor<1, dim> &grad_psi = shape_grad[i];
                    const double          flux_psi = grad_h[q] * grad_psi;
                    if (logarithmic_rows)
                      cell_rhs(i) += (flux_psi - gh2 * psi + S * psi) * dV;
                    else
                      cell_rhs(i) +=
                        (g * flux_psi + (g - G.value) * K.value * psi) * dV;
                    if (forcing)
                      cell_rhs(i) -=
                        f_h * (logarithmic_rows ? inv_g : 1.) * psi * dV;
                    if (matrix)
                      for (unsigned int j = 0; j < dofs_per_cell; ++j)
                        {
                          const double dmu_j =
                            frozen_stress_ratio ? 0. :
                                                  cell_mu.derivative(q, j);
                          if (component[j] == h_component)
                            {
                              const double phi = shape_value[j];
                              const Tensor<1, dim> &grad_phi = shape_grad[j];
                              // linear rows: d(g grad h)/dh = g phi grad h +
                              // g grad phi; logarithmic: grad phi, and
                              // d(-|grad h|^2)/dh = -2 grad h . grad phi
                              cell_matrix(i, j) +=
                                (logarithmic_rows ?
                                   (grad_phi * grad_psi) -
                                     2. * (grad_h[q] * grad_phi) * psi +
                                     (dS_dh * phi + dS_dmu * dmu_j) * psi :
                                   g * phi * flux_psi +
                                     g * (grad_phi * grad_psi) +
                                     (g * phi * K.value +
                                      dsource_dmu * dmu_j) *
                                       psi) *
                                dV;
                            }
                          else
                            cell_matrix(i, j) += dS_dmu * dmu_j * psi * dV;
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
  PointValues Physics<dim>::derive(const Point<dim>     &x,
                                   const double          omega,
                                   const Tensor<1, dim> &grad_omega,
                                   const double          h) const
  {
    const Rheology &rh = params.rheology;
    const double    s  = radial_weight(x);
    const double    P  = pressure(x);
    PointValues     v;
    v.coordinate = x[0];
    v.omega      = omega;
    v.velocity   = s * omega;
    v.P          = P;
    v.gamma_dot  = s * grad_omega.norm();
    v.I          = v.gamma_dot / rh.inverse_time_scale(P);
    if (nonlocal())
      {
        v.g  = std::exp(h);
        v.mu = v.gamma_dot / v.g;
      }
    else
      {
        v.mu = rh.local_viscosity(v.gamma_dot, P).value * v.gamma_dot / P;
        v.g  = v.mu > 0 ? v.gamma_dot / v.mu : 0.;
      }
    v.mu_pointwise = v.mu;
    v.phi          = rh.packing_fraction(v.I);
    return v;
  }

  template class Physics<1>;
  template class Physics<2>;
  template void Physics<1>::assemble(const DoFHandler<1> &,
                                     const FiniteElement<1> &,
                                     const Vector<double> &,
                                     const AffineConstraints<double> *,
                                     SparseMatrix<double> *,
                                     Vector<double> &,
                                     const Vector<double> *,
                                     const Vector<double> *) const;
  template void Physics<2>::assemble(const DoFHandler<2> &,
                                     const FiniteElement<2> &,
                                     const Vector<double> &,
                                     const AffineConstraints<double> *,
                                     SparseMatrix<double> *,
                                     Vector<double> &,
                                     const Vector<double> *,
                                     const Vector<double> *) const;
  // the distributed 2D problem (DistributedProblem)
  template void Physics<2>::assemble(const DoFHandler<2> &,
                                     const FiniteElement<2> &,
                                     const TrilinosWrappers::MPI::Vector &,
                                     const AffineConstraints<double> *,
                                     TrilinosWrappers::SparseMatrix *,
                                     TrilinosWrappers::MPI::Vector &,
                                     const TrilinosWrappers::MPI::Vector *,
                                     const TrilinosWrappers::MPI::Vector *) const;
} // namespace granulo::fem
