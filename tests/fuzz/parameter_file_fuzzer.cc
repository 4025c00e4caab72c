// Fuzz harness: the parameter-file front-end (core::parse_parameter_text on
// deal.II's ParameterHandler) followed by the parsing and consistency checks
// of `granulo solve` (first byte even) or `granulo dem` (odd). Any input must
// either be accepted or refused with core::InputError. The handlers are
// declared once per process (reusable_parameters.h).

#include "reusable_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/command.h>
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
  const bool        dem                = data[0] & 1;
  const bool        allow_all_defaults = data[0] & 2;
  const std::string text(reinterpret_cast<const char *>(data) + 1, size - 1);
  if (dem)
    // The DEM reads its parameters with granulo's own reader.
    granulo::fuzz::read_dem([&](granulo::core::ParameterHandler &prm) {
      granulo::core::require_some_entry(text, "fuzz.prm", allow_all_defaults);
      std::istringstream in(text);
      prm.parse_input(in, "fuzz.prm", ".");
      granulo::dem::parse_parameters(prm, "fuzz.prm");
    });
  else
    granulo::fuzz::read_fem([&](dealii::ParameterHandler &prm) {
      granulo::core::parse_parameter_text(prm, text, "fuzz.prm", allow_all_defaults);
      granulo::fem::ProblemParameters p;
      p.parse_parameters(prm, "fuzz.prm");
    });
  return 0;
}
