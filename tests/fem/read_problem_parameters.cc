#include "read_problem_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/parameter_io.h>

namespace granulo::fem::testing
{
  ProblemParameters read_prm(const std::string &file, const std::vector<std::string> &overrides)
  {
    dealii::ParameterHandler prm;
    ProblemParameters::declare_parameters(prm);
    granulo::core::read_parameters(prm, file, overrides);
    ProblemParameters p;
    p.parse_parameters(prm, file);
    p.solver.verbose = false;
    return p;
  }
} // namespace granulo::fem::testing
