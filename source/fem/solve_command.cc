#include <deal.II/base/parameter_handler.h>

#include <granulo/fem/commands.h>

namespace granulo::fem
{
  core::Command make_solve_command()
  {
    core::Command c;
    c.name    = "solve";
    c.summary = "steady continuum solve (local mu(I) or non-local fluidity)";
    c.declare_parameters = [](dealii::ParameterHandler &) {};
    c.run = [](dealii::ParameterHandler &, const std::string &) { return 0; };
    return c;
  }
} // namespace granulo::fem
