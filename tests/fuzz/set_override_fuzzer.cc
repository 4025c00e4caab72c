// Fuzz harness: the `--set Section/Entry=value` parser
// (core::apply_override), one override per input line, on the entries of
// `granulo solve` (first byte even) or `granulo dem` (odd), followed by the
// parsing of the result. Any input must either be accepted or refused with
// core::InputError. The handlers are declared once per process
// (reusable_parameters.h).

#include "reusable_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>
#include <granulo/core/parameter_io.h>
#include <granulo/dem/parameters.h>
#include <granulo/fem/problem_parameters.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  if (size == 0)
    return 0;
  const bool        dem = data[0] & 1;
  const std::string text(reinterpret_cast<const char *>(data) + 1, size - 1);
  if (dem)
    granulo::fuzz::read_dem([&](granulo::core::ParameterHandler &prm) {
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);)
        prm.apply_override(line);
      granulo::dem::parse_parameters(prm, "fuzz.prm");
    });
  else
    granulo::fuzz::read_fem([&](dealii::ParameterHandler &prm) {
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);)
        granulo::core::apply_override(prm, line);
      granulo::fem::ProblemParameters p;
      p.parse_parameters(prm, "fuzz.prm");
    });
  return 0;
}
