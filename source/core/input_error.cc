#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>

#include <sstream>

namespace granulo::core
{
  InputError::InputError(const std::string &message)
    : std::runtime_error(message)
  {}

  SolveError::SolveError(const std::string &message)
    : std::runtime_error(message)
  {}

  std::string one_line(const std::string &text)
  {
    std::istringstream in(text);
    std::string        word, result;
    while (in >> word)
      {
        if (!result.empty())
          result += ' ';
        result += word;
      }
    return result;
  }

  void require(bool               condition,
               const std::string &filename,
               const std::string &entry,
               const std::string &message)
  {
    if (!condition)
      throw InputError(filename + ": " + entry + ": " + message);
  }
} // namespace granulo::core
