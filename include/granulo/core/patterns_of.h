#ifndef GRANULO_CORE_PATTERNS_OF_H
#define GRANULO_CORE_PATTERNS_OF_H

#include <granulo/core/parameter_handler.h>

#include <string>

namespace granulo::core
{
  /// The pattern constructors of a parameter reader, so that one
  /// declaration serves both readers: deal.II's ParameterHandler (the
  /// finite-element commands in granulo-fem) and core::ParameterHandler
  /// (commands that start without loading deal.II). A component writes
  ///
  ///     template <typename Handler>
  ///     void declare(Handler &prm)
  ///     {
  ///       using P = core::PatternsOf<Handler>;
  ///       prm.declare_entry("mu_s", "0.38", P::Double(0., 10.), "...");
  ///     }
  ///
  /// and instantiates it for each reader; the specialisation for deal.II's
  /// reader is in granulo/core/dealii_patterns_of.h.
  template <typename Handler>
  struct PatternsOf;

  template <>
  struct PatternsOf<ParameterHandler>
  {
    static Pattern Double(const double lower = -1.7976931348623157e308,
                          const double upper = 1.7976931348623157e308)
    {
      return Patterns::Double(lower, upper);
    }
    static Pattern Integer(const long lower = -9223372036854775807L - 1,
                           const long upper = 9223372036854775807L)
    {
      return Patterns::Integer(lower, upper);
    }
    static Pattern Bool() { return Patterns::Bool(); }
    static Pattern Selection(const std::string &alternatives)
    {
      return Patterns::Selection(alternatives);
    }
    static Pattern Anything() { return Patterns::Anything(); }
    /// deal.II's DirectoryName accepts any text as well.
    static Pattern DirectoryName() { return Patterns::Anything(); }
  };
} // namespace granulo::core

#endif
