#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>

#include <fstream>
#include <iostream>
#include <sstream>

namespace granulo::core
{
  namespace
  {
    // deal.II exceptions carry a multi-line banner; print_info() gives only
    // the part that explains the problem.
    std::string describe(const dealii::ExceptionBase &e)
    {
      std::ostringstream s;
      e.print_info(s);
      std::string text = one_line(s.str());
      const std::string prefix = "Additional information:";
      if (text.rfind(prefix, 0) == 0)
        text = one_line(text.substr(prefix.size()));
      return text;
    }

    std::vector<std::string> split(const std::string &s, const char sep)
    {
      std::vector<std::string> parts;
      std::string              part;
      std::istringstream       in(s);
      while (std::getline(in, part, sep))
        parts.push_back(part);
      return parts;
    }

    /// Does the text set anything (a `set` or `include` line)? Comments,
    /// blank lines and bare subsection/end lines set nothing.
    bool sets_anything(const std::string &text)
    {
      std::istringstream in(text);
      std::string        line;
      while (std::getline(in, line))
        {
          std::istringstream words(line.substr(0, line.find('#')));
          std::string        first;
          if (words >> first && (first == "set" || first == "include"))
            return true;
        }
      return false;
    }
  } // namespace

  void parse_parameter_text(dealii::ParameterHandler &prm,
                            const std::string        &text,
                            const std::string        &filename,
                            const bool                allow_all_defaults)
  {
    if (!allow_all_defaults && !sets_anything(text))
      throw InputError(filename + ": " + (text.empty() ? "empty parameter file" :
                                                         "the parameter file sets no entry") +
                       "; to run with every default on purpose, pass --all-defaults");
    std::istringstream in(text);
    try
      {
        prm.parse_input(in, filename);
      }
    catch (const dealii::ExceptionBase &e)
      {
        throw InputError(filename + ": " + describe(e));
      }
  }

  void read_parameters(dealii::ParameterHandler       &prm,
                       const std::string              &filename,
                       const std::vector<std::string> &overrides,
                       const bool                      allow_all_defaults)
  {
    std::ifstream in(filename, std::ios::binary);
    if (!in)
      throw InputError(filename + ": cannot open parameter file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
      throw InputError(filename + ": cannot read parameter file");
    // Command-line overrides count as asking for the rest by default.
    parse_parameter_text(prm, text.str(), filename, allow_all_defaults || !overrides.empty());
    for (const auto &o : overrides)
      apply_override(prm, o);
  }

  void apply_override(dealii::ParameterHandler &prm,
                      const std::string        &override_text)
  {
    const auto eq = override_text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + override_text +
                       ": expected Section/Entry=value");
    const std::string path  = override_text.substr(0, eq);
    const std::string value = override_text.substr(eq + 1);
    const auto        parts = split(path, '/');

    unsigned int depth = 0;
    try
      {
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          {
            prm.enter_subsection(parts[i]);
            ++depth;
          }
        prm.set(parts.back(), value);
      }
    catch (const dealii::ExceptionBase &e)
      {
        for (; depth > 0; --depth)
          prm.leave_subsection();
        throw InputError("--set " + override_text + ": " + describe(e));
      }
    for (; depth > 0; --depth)
      prm.leave_subsection();
  }

  void require(bool               condition,
               const std::string &filename,
               const std::string &entry,
               const std::string &message)
  {
    if (!condition)
      throw InputError(filename + ": " + entry + ": " + message);
  }

  void warn(const std::string &filename, const std::string &entry, const std::string &message)
  {
    std::cerr << "granulo: warning: " << short_message(filename + ": " + entry + ": " + message)
              << std::endl;
  }
} // namespace granulo::core
