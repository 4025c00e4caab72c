#include <granulo/core/command.h>
#include <granulo/core/input_error.h>

#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>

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
        else if (args[i] == "--all-defaults")
          a.all_defaults = true;
        else
          throw InputError("unexpected argument '" + args[i] + "'");
      }
    return a;
  }

  void require_some_entry(const std::string &text, const std::string &filename, const bool allowed)
  {
    if (allowed)
      return;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      {
        std::istringstream words(line.substr(0, line.find('#')));
        std::string        first;
        if (words >> first && (first == "set" || first == "include"))
          return;
      }
    throw InputError(filename + ": " +
                     (text.empty() ? "empty parameter file" : "the parameter file sets no entry") +
                     "; to run with every default on purpose, pass --all-defaults");
  }

  void require_some_entry_in_file(const std::string &filename, const bool allowed)
  {
    std::ifstream in(filename, std::ios::binary);
    if (allowed || !in)
      return;
    std::ostringstream text;
    text << in.rdbuf();
    require_some_entry(text.str(), filename, allowed);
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
        std::cerr << "granulo: error: " << short_message(e.what()) << std::endl;
        return 1;
      }
  }
} // namespace granulo::core
