#include <granulo/core/command.h>
#include <granulo/core/input_error.h>

#include <exception>
#include <iostream>

namespace granulo::core
{
  CommandArguments parse_command_arguments(const std::string              &command,
                                           const std::vector<std::string> &args)
  {
    if (args.empty())
      throw InputError(command + ": missing parameter file");
    CommandArguments a;
    a.prm_file = args[0];
    for (std::size_t i = 1; i < args.size(); ++i)
      {
        if (args[i] == "--set" && i + 1 < args.size())
          a.overrides.push_back(args[++i]);
        else if (args[i].rfind("--set=", 0) == 0)
          a.overrides.push_back(args[i].substr(6));
        else
          throw InputError("unexpected argument '" + args[i] + "'");
      }
    return a;
  }

  int run_reporting_errors(const std::function<int()> &body)
  {
    try
      {
        return body();
      }
    catch (const InputError &e)
      {
        std::cerr << "granulo: error: " << e.what() << std::endl;
        return 1;
      }
    catch (const SolveError &e)
      {
        std::cerr << "granulo: solve failed: " << e.what() << std::endl;
        return 3;
      }
    catch (const std::exception &e)
      {
        std::cerr << "granulo: error: " << one_line(e.what()) << std::endl;
        return 1;
      }
  }
} // namespace granulo::core
