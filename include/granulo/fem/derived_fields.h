#ifndef GRANULO_FEM_DERIVED_FIELDS_H
#define GRANULO_FEM_DERIVED_FIELDS_H

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/thread_local_storage.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <granulo/fem/cell_fields.h>
#include <granulo/fem/physics.h>

#include <cmath>
#include <memory>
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

  /// The derived fields of every output point of a VTU (DataOut,
  /// DataOutRotation): omega (absolute), v_theta (or v_x), g, mu, I, P,
  /// gamma_dot, phi, mu_pointwise, as CellFields gives them from the
  /// iterate @p u and its rigid lift (mu: the stress ratio of the fluidity
  /// source, in 2D the cell stress ratio). The vector DataOut is given with
  /// this postprocessor only serves to name the cells: the fields come from
  /// @p u and @p lift (with the cell's values: ghosted on a distributed
  /// mesh) at the patch points, the (n + 1)^dim points of
  /// QIterated(QTrapezoid, n) of DataOut's n subdivisions.
  template <int dim, typename VectorType>
  class DerivedFields : public dealii::DataPostprocessor<dim>
  {
  public:
    DerivedFields(const Physics<dim>               &physics,
                  const dealii::FiniteElement<dim> &fe,
                  const double                      rigid_velocity,
                  const bool                        axisymmetric,
                  const VectorType                 &u,
                  const VectorType                 *lift)
      : physics(physics)
      , fe(fe)
      , rigid_velocity(rigid_velocity)
      , axisymmetric(axisymmetric)
      , u(u)
      , lift(lift)
    {}

    void evaluate_vector_field(
      const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override
    {
      evaluate(inputs.template get_cell<dim>(), inputs.evaluation_points,
               computed);
    }

    /// The local model has the single unknown omega: DataOut then passes
    /// scalar inputs (without this override, writing the VTU of a 2D local
    /// solve aborted with deal.II's ExcPureFunctionCalled).
    void evaluate_scalar_field(
      const dealii::DataPostprocessorInputs::Scalar<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override
    {
      evaluate(inputs.template get_cell<dim>(), inputs.evaluation_points,
               computed);
    }

    std::vector<std::string> get_names() const override
    {
      return {axisymmetric ? "omega" : "v_x_unknown",
              axisymmetric ? "v_theta" : "v_x",
              "g", "mu", "I", "P", "gamma_dot", "phi", "mu_pointwise"};
    }

    std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override
    {
      return std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
        9, dealii::DataComponentInterpretation::component_is_scalar);
    }

    /// The points only (to check them): the values come from CellFields.
    dealii::UpdateFlags get_needed_update_flags() const override
    {
      return dealii::update_quadrature_points;
    }

  private:
    /// A thread's evaluator (DataOut builds patches on several threads).
    struct Scratch
    {
      Scratch(const DerivedFields &d, const unsigned int n)
        : n_subdivisions(n)
        , at_points(d.fe,
                    dealii::QIterated<dim>(dealii::QTrapezoid<1>(), n),
                    dealii::update_values | dealii::update_gradients |
                      dealii::update_quadrature_points)
        , fields(d.physics, d.fe, d.rigid_velocity)
      {}
      unsigned int             n_subdivisions;
      dealii::FEValues<dim>    at_points;
      CellFields<dim>          fields;
      std::vector<PointValues> values;
    };

    void evaluate(const typename dealii::DoFHandler<dim>::cell_iterator &cell,
                  const std::vector<dealii::Point<dim>> &points,
                  std::vector<dealii::Vector<double>>   &computed) const
    {
      const unsigned int n =
        static_cast<unsigned int>(
          std::lround(std::pow(double(points.size()), 1. / dim))) -
        1;
      auto &scratch = thread_scratch.get();
      if (!scratch || scratch->n_subdivisions != n)
        scratch = std::make_shared<Scratch>(*this, n);
      const typename dealii::DoFHandler<dim>::active_cell_iterator active(cell);
      scratch->at_points.reinit(active);
      AssertThrow(scratch->at_points.n_quadrature_points == points.size(),
                  dealii::ExcMessage("DerivedFields: unexpected patch points"));
      const double tolerance = 1e-10 * active->diameter();
      for (unsigned int q = 0; q < points.size(); ++q)
        AssertThrow(scratch->at_points.quadrature_point(q).distance(points[q]) <=
                      tolerance,
                    dealii::ExcMessage("DerivedFields: the patch points are "
                                       "not those of QIterated(QTrapezoid)"));
      scratch->fields.evaluate(active, scratch->at_points, u, lift,
                               scratch->values);
      for (unsigned int q = 0; q < points.size(); ++q)
        store(scratch->values[q], computed[q]);
    }

    /// The nine fields in the order of get_names().
    static void store(const PointValues &v, dealii::Vector<double> &out)
    {
      out[0] = v.omega;
      out[1] = v.velocity;
      out[2] = v.g;
      out[3] = v.mu;
      out[4] = v.I;
      out[5] = v.P;
      out[6] = v.gamma_dot;
      out[7] = v.phi;
      out[8] = v.mu_pointwise;
    }

    const Physics<dim>               &physics;
    const dealii::FiniteElement<dim> &fe;
    const double                      rigid_velocity;
    const bool                        axisymmetric;
    const VectorType                 &u;
    const VectorType                 *lift;
    mutable dealii::Threads::ThreadLocalStorage<std::shared_ptr<Scratch>>
      thread_scratch;
  };
} // namespace granulo::fem::postprocessing

#endif
