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

  namespace
  {
    // The message as one write: std::cerr is unbuffered, so "prefix" <<
    // message << endl is three writes, and under mpirun another process's
    // output (mpirun's own abort notice) could land between the prefix and
    // the message (cli.fit_mpi failed so on a busy machine).
    void report_line(const std::string &prefix, const std::string &message)
    {
      const std::string line = prefix + message + "\n";
      std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
      std::cerr.flush();
    }
  } // namespace

  int run_reporting_errors(const std::function<int()> &body)
  {
    try
      {
        return body();
      }
    catch (const InputError &e)
      {
        report_line("granulo: error: ", e.what());
        return 1;
      }
    catch (const SolveError &e)
      {
        report_line("granulo: solve failed: ", e.what());
        return 3;
      }
    catch (const std::exception &e)
      {
        report_line("granulo: error: ", short_message(e.what()));
        return 1;
      }
  }
} // namespace granulo::core
