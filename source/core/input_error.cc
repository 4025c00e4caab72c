#include <granulo/core/input_error.h>
#include <granulo/core/parameter_io.h>

#include <iostream>
#include <sstream>

namespace granulo::core
{
  namespace
  {
    // A message names a value so that the user can find it, not to repeat
    // it: quoted values and words longer than this are abbreviated.
    constexpr std::size_t longest_value   = 120;
    constexpr std::size_t longest_message = 600;

    /// Shorten every <...>, '...' or "..." segment and every run without
    /// blanks that is longer than longest_value.
    std::string shorten_segments(const std::string &text)
    {
      std::string out;
      out.reserve(std::min(text.size(), 2 * longest_message));
      std::size_t i = 0;
      while (i < text.size())
        {
          const char c     = text[i];
          const char close = c == '<' ? '>' : (c == '\'' || c == '"') ? c : '\0';
          std::size_t end  = std::string::npos;
          if (close != '\0')
            end = text.find(close, i + 1);
          if (end != std::string::npos && end - i - 1 > longest_value)
            {
              out += c;
              out += abbreviate(text.substr(i + 1, end - i - 1), longest_value);
              out += close;
              i = end + 1;
              continue;
            }
          if (c != ' ')
            {
              std::size_t word_end = text.find(' ', i);
              if (word_end == std::string::npos)
                word_end = text.size();
              if (word_end - i > longest_value)
                {
                  out += abbreviate(text.substr(i, word_end - i), longest_value);
                  i = word_end;
                  continue;
                }
            }
          out += c;
          ++i;
        }
      return out;
    }
  } // namespace

  InputError::InputError(const std::string &message)
    : std::runtime_error(short_message(message))
  {}

  SolveError::SolveError(const std::string &message)
    : std::runtime_error(short_message(message))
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

  std::string abbreviate(const std::string &value, const std::size_t max_length)
  {
    if (value.size() <= max_length)
      return value;
    const std::size_t head = max_length / 2, tail = max_length / 6;
    return value.substr(0, head) + "...[" + std::to_string(value.size()) + " characters]..." +
           value.substr(value.size() - tail);
  }

  std::string short_message(const std::string &message)
  {
    std::string text = shorten_segments(one_line(message));
    if (text.size() > longest_message)
      text = text.substr(0, longest_message - 100) + " ...[message of " +
             std::to_string(text.size()) + " characters shortened]... " +
             text.substr(text.size() - 60);
    return text;
  }

  void warn(const std::string &filename, const std::string &entry, const std::string &message)
  {
    std::cerr << "granulo: warning: " << short_message(filename + ": " + entry + ": " + message)
              << std::endl;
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
