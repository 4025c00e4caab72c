#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <granulo/fem/cell_fields.h>
#include <granulo/fem/rigid_lift_gradient.h>

namespace granulo::fem
{
  using namespace dealii;

  template <int dim>
  CellFields<dim>::CellFields(const Physics<dim>       &physics,
                              const FiniteElement<dim> &fe,
                              const double              rigid_velocity)
    : physics(physics)
    , rigid_velocity(rigid_velocity)
    // the quadrature of Physics::assemble
    , at_quadrature(fe, QGauss<dim>(fe.degree + 2),
                    update_values | update_gradients |
                      update_quadrature_points | update_JxW_values)
    , ratio(physics.cell_stress_ratio_width())
    , dof_indices(fe.n_dofs_per_cell())
  {}

  template <int dim>
  template <typename VectorType>
  void CellFields<dim>::evaluate(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const FEValuesBase<dim>                              &at_points,
    const VectorType                                     &u,
    const VectorType                                     *lift,
    std::vector<PointValues>                             &values)
  {
    const FEValuesExtractors::Scalar omega(omega_component);
    const FEValuesExtractors::Scalar h(h_component);
    const bool nonlocal = physics.nonlocal();
    const bool cell_ratio = nonlocal && ratio.active();
    cell->get_dof_indices(dof_indices);

    // the cell's c and mean stress ratio, as assemble computes them
    if (cell_ratio)
      {
        const unsigned int n_q = at_quadrature.n_quadrature_points;
        at_quadrature.reinit(cell);
        grad_q.resize(n_q);
        h_q.resize(n_q);
        mu_q.resize(n_q);
        JxW.resize(n_q);
        at_quadrature[omega].get_function_gradients(u, grad_q);
        at_quadrature[h].get_function_values(u, h_q);
        if (lift)
          add_lift_gradient(at_quadrature, dof_indices, *lift, grad_q);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            mu_q[q] = Physics<dim>::stress_ratio(
              physics.radial_weight(at_quadrature.quadrature_point(q)),
              grad_q[q], h_q[q]);
            JxW[q] = at_quadrature.JxW(q);
          }
        ratio.reinit(mu_q, h_q, JxW, nullptr, nullptr);
      }

    const unsigned int n = at_points.n_quadrature_points;
    omega_p.resize(n);
    grad_p.resize(n);
    h_p.assign(n, 0.);
    at_points[omega].get_function_values(u, omega_p);
    at_points[omega].get_function_gradients(u, grad_p);
    if (nonlocal)
      at_points[h].get_function_values(u, h_p);
    if (lift)
      {
        lift_p.resize(n);
        at_points[omega].get_function_values(*lift, lift_p);
        for (unsigned int p = 0; p < n; ++p)
          omega_p[p] += lift_p[p];
        add_lift_gradient(at_points, dof_indices, *lift, grad_p);
      }
    values.resize(n);
    for (unsigned int p = 0; p < n; ++p)
      {
        const Point<dim> &x = at_points.quadrature_point(p);
        values[p] =
          physics.derive(x, omega_p[p] + rigid_velocity, grad_p[p], h_p[p]);
        if (cell_ratio)
          values[p].mu = ratio.at(Physics<dim>::stress_ratio(
            physics.radial_weight(x), grad_p[p], h_p[p]));
      }
  }

  template class CellFields<1>;
  template class CellFields<2>;
  template void CellFields<1>::evaluate(
    const DoFHandler<1>::active_cell_iterator &, const FEValuesBase<1> &,
    const Vector<double> &, const Vector<double> *, std::vector<PointValues> &);
  template void CellFields<2>::evaluate(
    const DoFHandler<2>::active_cell_iterator &, const FEValuesBase<2> &,
    const Vector<double> &, const Vector<double> *, std::vector<PointValues> &);
  template void CellFields<2>::evaluate(
    const DoFHandler<2>::active_cell_iterator &, const FEValuesBase<2> &,
    const TrilinosWrappers::MPI::Vector &, const TrilinosWrappers::MPI::Vector *,
    std::vector<PointValues> &);
} // namespace granulo::fem
