#ifndef GRANULO_FEM_DERIVED_FIELDS_H
#define GRANULO_FEM_DERIVED_FIELDS_H

#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <granulo/fem/physics.h>

#include <string>
#include <vector>

namespace granulo::fem::postprocessing
{
  /// Names of the unknowns in the VTU files (serial and distributed).
  inline std::vector<std::string> unknown_names(const bool nonlocal)
  {
    if (nonlocal)
      return {"omega_relative", "log_g"};
    return {"omega_relative"};
  }

  /// The derived fields of every output point: omega (absolute), v_theta
  /// (or v_x), g, mu, I, P, gamma_dot, phi.
  template <int dim, typename ProblemType>
  class DerivedFields : public dealii::DataPostprocessor<dim>
  {
  public:
    DerivedFields(const ProblemType &problem)
      : problem(problem)
    {}

    void evaluate_vector_field(
      const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override
    {
      for (unsigned int q = 0; q < inputs.solution_values.size(); ++q)
        {
          const auto v = problem.physics_of().derive(
            inputs.evaluation_points[q],
            inputs.solution_values[q][omega_component] +
              problem.rigid_velocity(),
            inputs.solution_gradients[q][omega_component],
            problem.nonlocal() ? inputs.solution_values[q][h_component] : 0.);
          store(v, computed[q]);
        }
    }

    /// The local model has the single unknown omega: DataOut then passes
    /// scalar inputs (without this override, writing the VTU of a 2D local
    /// solve aborted with deal.II's ExcPureFunctionCalled).
    void evaluate_scalar_field(
      const dealii::DataPostprocessorInputs::Scalar<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override
    {
      for (unsigned int q = 0; q < inputs.solution_values.size(); ++q)
        {
          const auto v = problem.physics_of().derive(
            inputs.evaluation_points[q],
            inputs.solution_values[q] + problem.rigid_velocity(),
            inputs.solution_gradients[q], 0.);
          store(v, computed[q]);
        }
    }

  private:
    /// The eight fields in the order of get_names().
    template <typename Derived>
    static void store(const Derived &v, dealii::Vector<double> &out)
    {
      out[0] = v.omega;
      out[1] = v.velocity;
      out[2] = v.g;
      out[3] = v.mu;
      out[4] = v.I;
      out[5] = v.P;
      out[6] = v.gamma_dot;
      out[7] = v.phi;
    }

  public:
    std::vector<std::string> get_names() const override
    {
      const bool axisymmetric = problem.parameters().coordinate_system ==
                                CoordinateSystem::axisymmetric;
      return {axisymmetric ? "omega" : "v_x_unknown",
              axisymmetric ? "v_theta" : "v_x",
              "g", "mu", "I", "P", "gamma_dot", "phi"};
    }

    std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override
    {
      return std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
        8, dealii::DataComponentInterpretation::component_is_scalar);
    }

    dealii::UpdateFlags get_needed_update_flags() const override
    {
      return dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points;
    }

  private:
    const ProblemType &problem;
  };
} // namespace granulo::fem::postprocessing

#endif
