#ifndef GRANULO_CORE_PARAMETER_IO_H
#define GRANULO_CORE_PARAMETER_IO_H

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granulo::core
{
  /// Read a parameter file into @p prm (whose entries are already declared),
  /// then apply command-line overrides of the form "Section/Sub/Entry=value".
  /// Every failure (unreadable file, unknown entry or subsection, value not
  /// matching its pattern) is rethrown as a one-line InputError that names
  /// the file and line or the override at fault. A file that sets no entry
  /// (empty, or only comments and subsection lines) is refused unless
  /// @p allow_all_defaults or there is at least one override: an empty file
  /// is more often a mistake than a wish for every default.
  void read_parameters(dealii::ParameterHandler       &prm,
                       const std::string              &filename,
                       const std::vector<std::string> &overrides,
                       bool                            allow_all_defaults = false);

  /// The parameter-file half of read_parameters, on the file's text
  /// (@p filename only names it in messages).
  void parse_parameter_text(dealii::ParameterHandler &prm,
                            const std::string        &text,
                            const std::string        &filename,
                            bool                      allow_all_defaults);

  /// Apply one override "Section/Sub/Entry=value" to @p prm.
  void apply_override(dealii::ParameterHandler &prm,
                      const std::string        &override_text);

  /// Throw an InputError "FILE: Section/Entry: message" unless @p condition.
  void require(bool               condition,
               const std::string &filename,
               const std::string &entry,
               const std::string &message);

  /// Print "granulo: warning: FILE: Section/Entry: message" on stderr: for
  /// inputs that are allowed but likely to give results that mean little.
  void warn(const std::string &filename,
            const std::string &entry,
            const std::string &message);
} // namespace granulo::core

#endif
