#ifndef GRANULO_CORE_INPUT_ERROR_H
#define GRANULO_CORE_INPUT_ERROR_H

#include <stdexcept>
#include <string>

namespace granulo::core
{
  /// Error in user input (parameter file, command line, data file).
  /// The message is one line (see short_message) and names the file, entry or line at fault;
  /// the application prints it and exits non-zero.
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message);
  };

  /// A computation that ran but failed (for instance a solve that did not
  /// converge). Reported like InputError, but with its own exit code.
  class SolveError : public std::runtime_error
  {
  public:
    explicit SolveError(const std::string &message);
  };

  /// Collapse white space (including newlines) to single blanks, so that
  /// messages coming from libraries fit on one line.
  std::string one_line(const std::string &text);

  /// @p value itself when it has at most @p max_length characters, else its
  /// start and end around "...[N characters]...".
  std::string abbreviate(const std::string &value, std::size_t max_length = 120);

  /// @p message on one line, every quoted value (<...>, '...', "...") and
  /// every word of more than 120 characters abbreviated, at most about 600
  /// characters in all. Every InputError and SolveError message goes
  /// through it: a parameter line of a million characters gives a short
  /// message.
  std::string short_message(const std::string &message);
} // namespace granulo::core

#endif
