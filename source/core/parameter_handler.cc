// granulo's own reader of deal.II-format parameter files, so that the DEM
// (and everything else in the granulo executable) runs without loading
// deal.II and its ~200 shared libraries. Matching rules follow
// dealii::ParameterHandler and dealii::Patterns (deal.II 9.4).

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace granulo::core
{
  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t\r\n");
      if (first == std::string::npos)
        return "";
      const auto last = s.find_last_not_of(" \t\r\n");
      return s.substr(first, last - first + 1);
    }

    std::vector<std::string> split(const std::string &s, const std::string &separator)
    {
      std::vector<std::string> parts;
      std::size_t              start = 0;
      for (std::size_t pos; (pos = s.find(separator, start)) != std::string::npos;
           start = pos + separator.size())
        parts.push_back(s.substr(start, pos - start));
      parts.push_back(s.substr(start));
      return parts;
    }

    std::string number(const double x)
    {
      std::ostringstream s;
      s << std::setprecision(6) << x;
      return s.str();
    }

    /// The whole string is one number of type T (no trailing characters).
    template <typename T>
    bool parse_whole(const std::string &text, T &value)
    {
      std::istringstream in(text);
      in >> value;
      if (in.fail())
        return false;
      char c;
      return !(in >> c);
    }

    std::string join_keys(const std::vector<std::string> &names)
    {
      std::string out;
      for (const auto &n : names)
        out += (out.empty() ? "" : ", ") + n;
      return out.empty() ? "none" : out;
    }

    /// `keyword` followed by a blank at the start of `line` (lower or upper
    /// case, as deal.II accepts).
    bool starts_with_keyword(const std::string &line, const std::string &keyword)
    {
      if (line.size() <= keyword.size() || line[keyword.size()] != ' ')
        return false;
      std::string upper = keyword;
      for (auto &c : upper)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string head = line.substr(0, keyword.size());
      return head == keyword || head == upper;
    }

    bool is_keyword(const std::string &line, const std::string &keyword)
    {
      std::string upper = keyword;
      for (auto &c : upper)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      return line == keyword || line == upper;
    }

    std::vector<std::string> wrap(const std::string &text, const std::size_t width)
    {
      std::vector<std::string> lines;
      std::istringstream       in(text);
      std::string              word, line;
      while (in >> word)
        {
          if (!line.empty() && line.size() + 1 + word.size() > width)
            {
              lines.push_back(line);
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        lines.push_back(line);
      return lines;
    }
  } // namespace

  namespace Patterns
  {
    Pattern Double(const double lower, const double upper)
    {
      const bool  no_lower = lower <= std::numeric_limits<double>::lowest();
      const bool  no_upper = upper >= std::numeric_limits<double>::max();
      std::string d        = "a number";
      if (!no_lower && !no_upper)
        d += " in [" + number(lower) + ", " + number(upper) + "]";
      else if (!no_lower)
        d += " >= " + number(lower);
      else if (!no_upper)
        d += " <= " + number(upper);
      return {[lower, upper](const std::string &s) {
                double x;
                return parse_whole(s, x) && x >= lower && x <= upper;
              },
              d};
    }

    Pattern Integer(const long lower, const long upper)
    {
      const bool  no_lower = lower == std::numeric_limits<long>::min();
      const bool  no_upper = upper == std::numeric_limits<long>::max();
      std::string d        = "an integer";
      if (!no_lower && !no_upper)
        d += " in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
      else if (!no_lower)
        d += " >= " + std::to_string(lower);
      else if (!no_upper)
        d += " <= " + std::to_string(upper);
      return {[lower, upper](const std::string &s) {
                long x;
                return parse_whole(s, x) && x >= lower && x <= upper;
              },
              d};
    }

    Pattern Bool()
    {
      return {[](const std::string &s) { return s == "true" || s == "false"; }, "true or false"};
    }

    Pattern Selection(const std::string &alternatives)
    {
      std::vector<std::string> options;
      for (const auto &o : split(alternatives, "|"))
        options.push_back(trim(o));
      return {[options](const std::string &s) {
                return std::find(options.begin(), options.end(), s) != options.end();
              },
              "one of " + alternatives};
    }

    Pattern List(const Pattern &element, const unsigned int min, const unsigned int max,
                 const std::string &separator)
    {
      std::string count = min == max ? std::to_string(min) :
                          max == 4294967295u ?
                                       "at least " + std::to_string(min) :
                                       std::to_string(min) + " to " + std::to_string(max);
      return {[element, min, max, separator](const std::string &s) {
                if (trim(s).empty())
                  return min == 0;
                const auto items = split(s, separator);
                if (items.size() < min || items.size() > max)
                  return false;
                return std::all_of(items.begin(), items.end(), [&](const std::string &i) {
                  return element.match(trim(i));
                });
              },
              count + " values separated by '" + separator + "', each " + element.description};
    }

    Pattern Anything()
    {
      return {[](const std::string &) { return true; }, "any text"};
    }

    Pattern FileName()
    {
      return {[](const std::string &) { return true; },
              "a file name (a relative one is relative to the folder of the parameter file)",
              true};
    }
  } // namespace Patterns

  ParameterHandler::ParameterHandler()  = default;
  ParameterHandler::~ParameterHandler() = default;

  ParameterHandler::Section &ParameterHandler::current()
  {
    Section *s = &root;
    for (const auto &p : path)
      s = s->subsections.at(p).get();
    return *s;
  }

  const ParameterHandler::Section &ParameterHandler::current() const
  {
    const Section *s = &root;
    for (const auto &p : path)
      s = s->subsections.at(p).get();
    return *s;
  }

  std::string ParameterHandler::where(const std::string &name) const
  {
    std::string w;
    for (const auto &p : path)
      w += p + "/";
    return w + name;
  }

  void ParameterHandler::declare_entry(const std::string &name, const std::string &default_value,
                                       const Pattern &pattern, const std::string &documentation)
  {
    if (!pattern.match(default_value))
      throw std::logic_error("default '" + default_value + "' of " + where(name) +
                             " does not match " + pattern.description);
    current().entries[name] = Entry{default_value, default_value, documentation, pattern, ""};
  }

  void ParameterHandler::enter_subsection(const std::string &name)
  {
    auto &subs = current().subsections;
    if (subs.find(name) == subs.end())
      subs[name] = std::make_unique<Section>();
    path.push_back(name);
  }

  void ParameterHandler::leave_subsection()
  {
    if (path.empty())
      throw std::logic_error("leave_subsection() at the top level");
    path.pop_back();
  }

  const ParameterHandler::Entry &ParameterHandler::entry(const std::string &name) const
  {
    const auto &entries = current().entries;
    const auto  it      = entries.find(name);
    if (it == entries.end())
      throw std::logic_error("entry " + where(name) + " was never declared");
    return it->second;
  }

  std::string ParameterHandler::get(const std::string &name) const
  {
    const Entry &e = entry(name);
    if (e.pattern.input_file && !e.value.empty() && !e.folder.empty() &&
        std::filesystem::path(e.value).is_relative())
      return (std::filesystem::path(e.folder) / e.value).lexically_normal().string();
    return e.value;
  }

  double ParameterHandler::get_double(const std::string &name) const
  {
    return std::stod(entry(name).value);
  }

  long ParameterHandler::get_integer(const std::string &name) const
  {
    return std::stol(entry(name).value);
  }

  bool ParameterHandler::get_bool(const std::string &name) const
  {
    const std::string &v = entry(name).value;
    return v == "true" || v == "yes";
  }

  void ParameterHandler::set(const std::string &name, const std::string &value)
  {
    auto &entries = current().entries;
    auto  it      = entries.find(name);
    if (it == entries.end())
      {
        std::vector<std::string> known;
        for (const auto &e : entries)
          known.push_back(e.first);
        throw InputError(where(name) + ": no such entry (entries here: " + join_keys(known) + ")");
      }
    if (!it->second.pattern.match(value))
      throw InputError(where(name) + " = " + value + ": expected " +
                       it->second.pattern.description);
    it->second.value  = value;
    it->second.folder = "";
  }

  namespace
  {
    void restore_section_defaults(ParameterHandler::Section &section)
    {
      for (auto &[name, e] : section.entries)
        {
          e.value = e.default_value;
          e.folder.clear();
        }
      for (auto &[name, sub] : section.subsections)
        restore_section_defaults(*sub);
    }
  } // namespace

  void ParameterHandler::restore_defaults()
  {
    restore_section_defaults(root);
    path.clear();
  }

  void ParameterHandler::parse_input(const std::string &filename)
  {
    std::ifstream in(filename);
    if (!in)
      throw InputError(filename + ": cannot open parameter file");
    const auto folder = std::filesystem::path(filename).parent_path().string();
    parse_input(in, filename, folder.empty() ? "." : folder);
  }

  void ParameterHandler::parse_input(std::istream &in, const std::string &source,
                                     const std::string &folder)
  {
    const std::size_t                          depth_at_start = path.size();
    std::vector<std::pair<std::string, long>> opened; // subsection, line
    std::string                                raw, line;
    long                                       line_number = 0, statement_line = 0;
    bool                                       continued   = false;
    while (std::getline(in, raw))
      {
        ++line_number;
        // As deal.II: each physical line is trimmed; one ending in '\' is
        // joined with the next (without the backslash).
        std::string part = trim(raw);
        if (!continued)
          {
            line.clear();
            statement_line = line_number;
          }
        if (!part.empty() && part.back() == '\\')
          {
            line += part.substr(0, part.size() - 1);
            continued = true;
            continue;
          }
        line += part;
        continued = false;

        std::string text = line.substr(0, line.find('#'));
        std::replace(text.begin(), text.end(), '\t', ' ');
        text = trim(text);
        if (text.empty())
          continue;
        const std::string at = source + ":" + std::to_string(statement_line) + ": ";

        if (starts_with_keyword(text, "subsection"))
          {
            const std::string name = trim(text.substr(text.find(' ') + 1));
            const auto       &subs = current().subsections;
            if (subs.find(name) == subs.end())
              {
                std::vector<std::string> known;
                for (const auto &s : subs)
                  known.push_back(s.first);
                throw InputError(at + "no subsection '" + where(name) +
                                 "' (subsections here: " + join_keys(known) + ")");
              }
            path.push_back(name);
            opened.emplace_back(name, statement_line);
          }
        else if (is_keyword(text, "end"))
          {
            if (opened.empty())
              throw InputError(at + "'end' without a subsection to leave");
            path.pop_back();
            opened.pop_back();
          }
        else if (starts_with_keyword(text, "set"))
          {
            const std::string rest = text.substr(4);
            const auto        eq   = rest.find('=');
            if (eq == std::string::npos)
              throw InputError(at + "expected 'set Entry = value', got '" + text + "'");
            const std::string name  = trim(rest.substr(0, eq));
            const std::string value = trim(rest.substr(eq + 1));
            try
              {
                set(name, value);
              }
            catch (const InputError &e)
              {
                throw InputError(at + e.what());
              }
            current().entries[name].folder = folder;
          }
        else if (starts_with_keyword(text, "include"))
          {
            std::string file = trim(text.substr(8));
            if (std::filesystem::path(file).is_relative())
              file = (std::filesystem::path(folder) / file).string();
            std::ifstream included(file);
            if (!included)
              throw InputError(at + "cannot open included file '" + file + "'");
            const auto sub_folder = std::filesystem::path(file).parent_path().string();
            parse_input(included, file, sub_folder.empty() ? "." : sub_folder);
          }
        else
          throw InputError(at + "cannot read '" + text +
                           "' (expected set, subsection, end, include or a # comment)");
      }
    if (!opened.empty())
      {
        const auto unclosed = opened.back();
        path.resize(depth_at_start);
        throw InputError(source + ":" + std::to_string(unclosed.second) + ": subsection '" +
                         unclosed.first + "' has no 'end'");
      }
  }

  void ParameterHandler::apply_override(const std::string &override_text)
  {
    const auto eq = override_text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + override_text + ": expected Section/Entry=value");
    const auto        parts = split(override_text.substr(0, eq), "/");
    const std::string value = override_text.substr(eq + 1);
    const auto        saved = path;
    try
      {
        for (std::size_t i = 0; i + 1 < parts.size(); ++i)
          {
            const auto &subs = current().subsections;
            if (subs.find(parts[i]) == subs.end())
              {
                std::vector<std::string> known;
                for (const auto &s : subs)
                  known.push_back(s.first);
                throw InputError("no subsection '" + where(parts[i]) +
                                 "' (subsections here: " + join_keys(known) + ")");
              }
            path.push_back(parts[i]);
          }
        set(parts.back(), value);
      }
    catch (const InputError &e)
      {
        path = saved;
        throw InputError("--set " + override_text + ": " + e.what());
      }
    path = saved;
  }

  namespace
  {
    void print_section(std::ostream &out, const ParameterHandler::Section &section,
                       const ParameterHandler::OutputStyle style, const unsigned int depth)
    {
      const bool        full   = style == ParameterHandler::OutputStyle::PRM;
      const std::string indent(2 * depth, ' ');
      std::size_t       width = 0;
      for (const auto &e : section.entries)
        width = std::max(width, e.first.size());
      bool first = true;
      for (const auto &[name, e] : section.entries)
        {
          if (full)
            {
              if (!first)
                out << '\n';
              std::string doc = e.documentation;
              doc += (doc.empty() ? "" : " ") + std::string("[") + e.pattern.description + "]";
              for (const auto &l : wrap(doc, 76 - indent.size()))
                out << indent << "# " << l << '\n';
            }
          first = false;
          out << indent << "set " << name << std::string(full ? width - name.size() : 0, ' ')
              << " = " << e.value;
          if (full && e.value != e.default_value)
            out << " # default: " << e.default_value;
          out << '\n';
        }
      for (const auto &[name, sub] : section.subsections)
        {
          if (full)
            out << "\n\n";
          out << indent << "subsection " << name << '\n';
          print_section(out, *sub, style, depth + 1);
          out << indent << "end\n";
        }
    }

    /// A copy of @p section in which relative input files are resolved to
    /// absolute paths (the echo of a run must read the same files from
    /// wherever it is used).
    void resolve_input_files(ParameterHandler::Section &section)
    {
      for (auto &[name, e] : section.entries)
        if (e.pattern.input_file && !e.value.empty() &&
            std::filesystem::path(e.value).is_relative())
          e.value = std::filesystem::absolute(std::filesystem::path(e.folder.empty() ? "." : e.folder) /
                                              e.value)
                      .lexically_normal()
                      .string();
      for (auto &[name, sub] : section.subsections)
        resolve_input_files(*sub);
    }

    std::unique_ptr<ParameterHandler::Section> copy(const ParameterHandler::Section &s)
    {
      auto c     = std::make_unique<ParameterHandler::Section>();
      c->entries = s.entries;
      for (const auto &[name, sub] : s.subsections)
        c->subsections[name] = copy(*sub);
      return c;
    }
  } // namespace

  void ParameterHandler::print_parameters(std::ostream &out, const OutputStyle style) const
  {
    if (style == OutputStyle::PRM)
      {
        out << "# Listing of Parameters\n# ---------------------\n";
        print_section(out, root, style, 0);
        return;
      }
    auto resolved = copy(root);
    resolve_input_files(*resolved);
    print_section(out, *resolved, style, 0);
  }

  void ParameterHandler::print_parameters(const std::string &filename, const OutputStyle style) const
  {
    std::ofstream out(filename);
    print_parameters(out, style);
    out.flush();
    if (!out)
      throw InputError(filename + ": cannot write (disk full or no permission?)");
  }
} // namespace granulo::core
