// The parameters of a bundled example as a test uses them: declared, read
// with the given --set style overrides, parsed, and with the solver's
// per-iteration output silenced.

#pragma once

#include <granulo/fem/problem_parameters.h>

#include <string>
#include <vector>

namespace granulo::fem::testing
{
  ProblemParameters read_prm(const std::string              &file,
                             const std::vector<std::string> &overrides = {});
} // namespace granulo::fem::testing
