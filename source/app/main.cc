// granulo: one executable, one sub-command per task. This file only
// dispatches; each library declares and runs its own command.

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>
#include <granulo/fem/commands.h>
#include <granulo/fit/commands.h>
#ifdef GRANULO_HAVE_DEM
#  include <granulo/dem/command.h>
#endif

#include <iostream>
#include <string>
#include <vector>

namespace
{
  std::vector<granulo::core::Command> all_commands()
  {
    std::vector<granulo::core::Command> commands;
    commands.push_back(granulo::fem::make_solve_command());
    commands.push_back(granulo::fit::make_fit_command());
    commands.push_back(granulo::fit::make_compare_command());
#ifdef GRANULO_HAVE_DEM
    commands.push_back(granulo::dem::make_dem_command());
#endif
    return commands;
  }

  void print_usage(std::ostream &out)
  {
    out << "usage: granulo COMMAND FILE.prm [--set Section/Entry=value]...\n"
           "       granulo --print-parameters COMMAND\n\ncommands:\n";
    for (const auto &c : all_commands())
      out << "  " << c.name << "\t" << c.summary << "\n";
  }

  const granulo::core::Command *find_command(
    const std::vector<granulo::core::Command> &commands,
    const std::string                         &name)
  {
    for (const auto &c : commands)
      if (c.name == name)
        return &c;
    return nullptr;
  }
} // namespace

int main(int argc, char **argv)
{
  const std::vector<std::string> args(argv + 1, argv + argc);
  const auto                     commands = all_commands();

  if (args.empty() || args[0] == "--help" || args[0] == "-h")
    {
      print_usage(args.empty() ? std::cerr : std::cout);
      return args.empty() ? 2 : 0;
    }

  try
    {
      if (args[0] == "--print-parameters")
        {
          if (args.size() != 2 || !find_command(commands, args[1]))
            throw granulo::core::InputError(
              "--print-parameters needs one command name (see granulo --help)");
          dealii::ParameterHandler prm;
          find_command(commands, args[1])->declare_parameters(prm);
          prm.print_parameters(std::cout,
                               dealii::ParameterHandler::OutputStyle::PRM);
          return 0;
        }

      const auto *command = find_command(commands, args[0]);
      if (!command)
        throw granulo::core::InputError("unknown command '" + args[0] +
                                        "' (see granulo --help)");
      if (args.size() < 2)
        throw granulo::core::InputError(command->name +
                                        ": missing parameter file");
      const std::string        prm_file = args[1];
      std::vector<std::string> overrides;
      for (std::size_t i = 2; i < args.size(); ++i)
        {
          if (args[i] == "--set" && i + 1 < args.size())
            overrides.push_back(args[++i]);
          else if (args[i].rfind("--set=", 0) == 0)
            overrides.push_back(args[i].substr(6));
          else
            throw granulo::core::InputError("unexpected argument '" +
                                            args[i] + "'");
        }

      dealii::ParameterHandler prm;
      command->declare_parameters(prm);
      granulo::core::read_parameters(prm, prm_file, overrides);
      return command->run(prm, prm_file);
    }
  catch (const granulo::core::InputError &e)
    {
      std::cerr << "granulo: error: " << e.what() << std::endl;
      return 1;
    }
  catch (const granulo::core::SolveError &e)
    {
      std::cerr << "granulo: solve failed: " << e.what() << std::endl;
      return 3;
    }
  catch (const std::exception &e)
    {
      std::cerr << "granulo: error: "
                << granulo::core::one_line(e.what()) << std::endl;
      return 1;
    }
}
