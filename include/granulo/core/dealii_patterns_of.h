#ifndef GRANULO_CORE_DEALII_PATTERNS_OF_H
#define GRANULO_CORE_DEALII_PATTERNS_OF_H

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/patterns_of.h>

namespace granulo::core
{
  /// deal.II's patterns under the names of core::PatternsOf (see
  /// granulo/core/patterns_of.h): P::Double(0., 1.) makes a
  /// dealii::Patterns::Double.
  template <>
  struct PatternsOf<dealii::ParameterHandler>
  {
    static dealii::Patterns::Double
    Double(const double lower = dealii::Patterns::Double::min_double_value,
           const double upper = dealii::Patterns::Double::max_double_value)
    {
      return dealii::Patterns::Double(lower, upper);
    }
    static dealii::Patterns::Integer
    Integer(const int lower = dealii::Patterns::Integer::min_int_value,
            const int upper = dealii::Patterns::Integer::max_int_value)
    {
      return dealii::Patterns::Integer(lower, upper);
    }
    static dealii::Patterns::Bool Bool() { return dealii::Patterns::Bool(); }
    static dealii::Patterns::Selection Selection(const std::string &alternatives)
    {
      return dealii::Patterns::Selection(alternatives);
    }
    static dealii::Patterns::Anything Anything() { return dealii::Patterns::Anything(); }
    static dealii::Patterns::DirectoryName DirectoryName()
    {
      return dealii::Patterns::DirectoryName();
    }
  };
} // namespace granulo::core

#endif
