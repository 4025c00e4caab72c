#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <granulo/core/command.h>
#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>

#include <nlohmann/json.hpp>

#include <cctype>
#include <filesystem>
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
  } // namespace

  namespace
  {
    /// deal.II stores names mangled (every character other than a letter
    /// or digit as '_' and two hex digits); undo it when it was done.
    std::string demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() &&
            std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2])))
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    /// Resolve, in @p prm, every relative path of an input-file entry
    /// (Patterns::FileName of type input) against @p folder.
    void resolve_input_files(dealii::ParameterHandler &prm, const nlohmann::json &tree,
                             const std::filesystem::path &folder)
    {
      for (const auto &[key, node] : tree.items())
        {
          if (!node.is_object())
            continue;
          const std::string name = demangle(key);
          if (node.contains("value") && node.contains("pattern_description"))
            {
              const std::string pattern = node["pattern_description"].get<std::string>();
              const std::string value   = node["value"].get<std::string>();
              if (pattern.rfind("[FileName", 0) == 0 && pattern.find("input") != std::string::npos &&
                  !value.empty() && std::filesystem::path(value).is_relative())
                prm.set(name, (folder / value).lexically_normal().string());
            }
          else
            {
              prm.enter_subsection(name);
              resolve_input_files(prm, node, folder);
              prm.leave_subsection();
            }
        }
    }
  } // namespace

  void parse_parameter_text(dealii::ParameterHandler &prm,
                            const std::string        &text,
                            const std::string        &filename,
                            const bool                allow_all_defaults)
  {
    require_some_entry(text, filename, allow_all_defaults);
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
    try
      {
        // A relative input file in a parameter file is relative to the
        // folder of that file (one given with --set, to the working folder).
        std::ostringstream tree;
        prm.print_parameters(tree, dealii::ParameterHandler::OutputStyle::JSON);
        const auto folder = std::filesystem::path(filename).parent_path();
        resolve_input_files(prm, nlohmann::json::parse(tree.str()),
                            folder.empty() ? std::filesystem::path(".") : folder);
      }
    catch (const dealii::ExceptionBase &e)
      {
        throw InputError(filename + ": " + describe(e));
      }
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
            // deal.II's enter_subsection creates a missing subsection,
            // which would stay in the handler after the refusal (found by
            // fuzz_set_override: a later print_parameters then failed).
            if (!prm.subsection_path_exists({parts[i]}))
              {
                for (; depth > 0; --depth)
                  prm.leave_subsection();
                throw InputError("--set " + override_text + ": no subsection '" + parts[i] +
                                 "'" + (i > 0 ? " in '" + parts[i - 1] + "'" : std::string()));
              }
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

} // namespace granulo::core
