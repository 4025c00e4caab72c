#include <granulo/core/dealii_patterns_of.h>
#include <granulo/fem/rheology.templates.h>

namespace granulo::fem
{
  template void Rheology::declare_parameters(dealii::ParameterHandler &);
  template void Rheology::parse_parameters(dealii::ParameterHandler &, const std::string &);
} // namespace granulo::fem
