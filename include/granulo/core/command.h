#ifndef GRANULO_CORE_COMMAND_H
#define GRANULO_CORE_COMMAND_H

#include <functional>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::core
{
  /// One sub-command of the granulo executable. Each library registers its
  /// own: the application only dispatches.
  struct Command
  {
    std::string name;
    std::string summary;
    /// Declare every entry the command reads, with documentation.
    std::function<void(dealii::ParameterHandler &)> declare_parameters;
    /// Run with parsed parameters; @p prm_file is used in messages.
    /// Returns the process exit code.
    std::function<int(dealii::ParameterHandler &, const std::string &prm_file)>
      run;
  };
} // namespace granulo::core

#endif
