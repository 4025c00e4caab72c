#ifndef GRANULO_CORE_COMMAND_H
#define GRANULO_CORE_COMMAND_H

#include <functional>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::core
{
  class ParameterHandler;

  /// One sub-command of granulo. Each library registers its own: the
  /// applications only dispatch. `Handler` is the parameter reader the
  /// command declares its entries in.
  template <typename Handler>
  struct BasicCommand
  {
    std::string name;
    std::string summary;
    /// Declare every entry the command reads, with documentation.
    std::function<void(Handler &)> declare_parameters;
    /// Run with parsed parameters; @p prm_file is used in messages.
    /// Returns the process exit code.
    std::function<int(Handler &, const std::string &prm_file)> run;
  };

  /// A finite-element command: reads its parameters with deal.II's
  /// ParameterHandler and runs in the `granulo-fem` helper executable,
  /// which the `granulo` executable starts only for these commands (see
  /// include/granulo/fem/commands.h).
  using Command = BasicCommand<dealii::ParameterHandler>;

  /// A command of the `granulo` executable itself (the DEM): reads its
  /// parameters with granulo's own core::ParameterHandler, so that it
  /// starts without loading deal.II.
  using LightCommand = BasicCommand<ParameterHandler>;

  /// `COMMAND FILE.prm [--set Section/Entry=value]...` after the command
  /// name: the parameter file and the overrides, in order.
  struct CommandArguments
  {
    std::string              prm_file;
    std::vector<std::string> overrides;
  };

  /// Parse the arguments that follow the command name; InputError if the
  /// file is missing or an argument is not an override.
  CommandArguments parse_command_arguments(const std::string              &command,
                                           const std::vector<std::string> &args);

  /// Run @p body and turn what it throws into granulo's exit codes and
  /// one-line messages: InputError 1, SolveError 3, anything else 1.
  int run_reporting_errors(const std::function<int()> &body);
} // namespace granulo::core

#endif
