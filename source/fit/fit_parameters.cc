#include <granulo/core/dealii_patterns_of.h>

#include "fit_parameters.templates.h"

namespace granulo::fit
{
  template void FitParameters::declare_parameters(dealii::ParameterHandler &);
  template void FitParameters::parse_parameters(dealii::ParameterHandler &, const std::string &);
} // namespace granulo::fit
