#ifndef GRANULO_FEM_RIGID_LIFT_GRADIENT_H
#define GRANULO_FEM_RIGID_LIFT_GRADIENT_H

#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <deal.II/fe/fe_values.h>

#include <granulo/fem/physics.h>

#include <vector>

namespace granulo::fem
{
  /// Adds the gradient of the piecewise-constant rigid lift to @p grad (and
  /// @p frozen_grad) at every point of @p fe_values: sum_i (L_i - L_0) grad
  /// phi_i over the omega shape functions, L_0 the cell's first omega
  /// value. The differences are exact, so a cell whose omega dofs all carry
  /// the same lift gets exactly 0 (summing L_i grad phi_i would leave
  /// round-off of the order of eps L / h, which is what the lift is there
  /// to avoid). Physics::assemble and the output (CellFields) both use it.
  template <int dim, typename VectorType>
  void add_lift_gradient(
    const dealii::FEValuesBase<dim>                    &fe_values,
    const std::vector<dealii::types::global_dof_index> &dof_indices,
    const VectorType                                   &lift,
    std::vector<dealii::Tensor<1, dim>>                &grad,
    std::vector<dealii::Tensor<1, dim>>                *frozen_grad = nullptr)
  {
    const auto &fe    = fe_values.get_fe();
    bool        first = true, uniform = true;
    double      L0    = 0.;
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      if (fe.system_to_component_index(i).first == omega_component)
        {
          const double L = lift(dof_indices[i]);
          if (first)
            L0 = L, first = false;
          else if (L != L0)
            uniform = false;
        }
    if (uniform)
      return;
    const dealii::FEValuesExtractors::Scalar omega(omega_component);
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      if (fe.system_to_component_index(i).first == omega_component)
        {
          const double dL = lift(dof_indices[i]) - L0;
          if (dL == 0.)
            continue;
          for (unsigned int q = 0; q < grad.size(); ++q)
            {
              const dealii::Tensor<1, dim> g =
                dL * fe_values[omega].gradient(i, q);
              grad[q] += g;
              if (frozen_grad)
                (*frozen_grad)[q] += g;
            }
        }
  }
} // namespace granulo::fem

#endif
