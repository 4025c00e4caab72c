#ifndef GRANULO_FEM_CELL_FIELDS_H
#define GRANULO_FEM_CELL_FIELDS_H

#include <deal.II/base/tensor.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_values.h>

#include <granulo/fem/cell_stress_ratio.h>
#include <granulo/fem/physics.h>

#include <vector>

namespace granulo::fem
{
  /// The derived fields (PointValues) at output points of one cell, from
  /// the iterate and its rigid lift as Physics::assemble sees them: omega
  /// = unknown + lift, its gradient that of the unknown plus the lift's by
  /// differences (rigid_lift_gradient.h, so that a cell turning rigidly with
  /// a wall that is not the reference has no round-off shear rate), and mu
  /// the stress ratio that the fluidity source uses: in 2D the cell stress
  /// ratio mu_c(x) = c mu(x) + (1 - c) mean_K(mu) (cell_stress_ratio.h),
  /// c and the mean from the cell's assembly quadrature points, equal to
  /// the value assemble uses at those points; mu_pointwise = gamma_dot / g
  /// = |tau| / P at the point (the stress of the omega equation).
  /// Serial and distributed post-processing and the VTU fields all use it.
  template <int dim>
  class CellFields
  {
  public:
    /// @p rigid_velocity: the reference wall's speed, added to omega.
    CellFields(const Physics<dim>             &physics,
               const dealii::FiniteElement<dim> &fe,
               double                          rigid_velocity);

    /// The fields at the points of @p at_points (reinit on @p cell, with
    /// update_values, update_gradients and update_quadrature_points), from
    /// the unknown @p u and the lift @p lift (null: none), both with the
    /// cell's values (ghosted on a distributed mesh), into @p values.
    template <typename VectorType>
    void evaluate(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                  const dealii::FEValuesBase<dim> &at_points,
                  const VectorType                &u,
                  const VectorType                *lift,
                  std::vector<PointValues>        &values);

  private:
    const Physics<dim>                         &physics;
    const double                                rigid_velocity;
    dealii::FEValues<dim>                       at_quadrature;
    CellStressRatio                             ratio;
    std::vector<dealii::types::global_dof_index> dof_indices;
    std::vector<dealii::Tensor<1, dim>>         grad_q, grad_p;
    std::vector<double>                         h_q, mu_q, JxW, omega_p, lift_p,
      h_p;
  };
} // namespace granulo::fem

#endif
