#ifndef GRANULO_CORE_PARAMETER_HANDLER_H
#define GRANULO_CORE_PARAMETER_HANDLER_H

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granulo::core
{
  /// What values an entry accepts, and how to say so in a message and in
  /// --print-parameters. Made by the functions of namespace Patterns.
  struct Pattern
  {
    std::function<bool(const std::string &)> match;
    /// Human description, e.g. "a number in [0, 1]".
    std::string description;
    /// Input file: a relative path read from a parameter file resolves
    /// against the folder of that file.
    bool input_file = false;
  };

  /// The patterns of deal.II's ParameterHandler that granulo's own
  /// commands use, with the same names and matching rules.
  namespace Patterns
  {
    Pattern Double(double lower = -1.7976931348623157e308,
                   double upper = 1.7976931348623157e308);
    Pattern Integer(long lower = -9223372036854775807L - 1,
                    long upper = 9223372036854775807L);
    Pattern Bool();
    /// One of the alternatives separated by '|', e.g. "mono|bidisperse".
    Pattern Selection(const std::string &alternatives);
    /// Between @p min and @p max elements separated by @p separator, each
    /// matching @p element (blanks around elements are ignored).
    Pattern List(const Pattern     &element,
                 unsigned int       min       = 0,
                 unsigned int       max       = 4294967295u,
                 const std::string &separator = ",");
    Pattern Anything();
    /// A file read by the command; see Pattern::input_file.
    Pattern FileName();
  } // namespace Patterns

  /// A parameter reader for granulo's own commands (the DEM) that does not
  /// load deal.II: the same file format as dealii::ParameterHandler and the
  /// subset of its interface the commands use. The format:
  ///
  ///     # comment (to the end of the line)
  ///     set Scene = simple-shear
  ///     subsection Contact
  ///       set Normal stiffness = 1e5      # trailing comments too
  ///     end
  ///
  /// and a line that ends in a backslash continues on the next one.
  ///
  /// Every entry is declared with a default, a pattern and documentation
  /// before reading; an undeclared entry or subsection, a value that does
  /// not match its pattern, an unbalanced subsection/end or a line that is
  /// none of these ends the read with a one-line InputError that names the
  /// file, line and entry.
  class ParameterHandler
  {
  public:
    enum class OutputStyle
    {
      PRM,     ///< every entry with its documentation and accepted values
      ShortPRM ///< entries only (the echo of a run)
    };

    ParameterHandler();
    ~ParameterHandler();

    void declare_entry(const std::string &name,
                       const std::string &default_value,
                       const Pattern     &pattern,
                       const std::string &documentation = "");
    /// Enter (declaring it if new) a subsection of the current one.
    void enter_subsection(const std::string &name);
    void leave_subsection();

    /// Values of entries of the current subsection. An input file's
    /// relative path comes back resolved against the folder of the
    /// parameter file that set it.
    std::string get(const std::string &name) const;
    double      get_double(const std::string &name) const;
    long        get_integer(const std::string &name) const;
    bool        get_bool(const std::string &name) const;

    /// Set an entry of the current subsection; throws InputError if the
    /// value does not match the entry's pattern.
    void set(const std::string &name, const std::string &value);

    /// Read a parameter file (see the class documentation).
    void parse_input(const std::string &filename);
    /// Read parameters from a stream; @p source names it in messages and
    /// relative input files resolve against @p folder.
    void parse_input(std::istream      &in,
                     const std::string &source,
                     const std::string &folder);

    /// Apply a command-line override "Section/Sub/Entry=value". A relative
    /// input file given here stays relative to the working folder.
    void apply_override(const std::string &override_text);

    /// Give every entry its default value back and return to the top level:
    /// the state right after the declarations, without declaring again
    /// (the fuzz harnesses read many inputs with one handler).
    void restore_defaults();

    void print_parameters(std::ostream &out, OutputStyle style) const;
    void print_parameters(const std::string &filename, OutputStyle style) const;

    struct Entry
    {
      std::string value, default_value, documentation;
      Pattern     pattern;
      /// Folder of the parameter file that set the value ("" otherwise).
      std::string folder;
    };
    struct Section
    {
      std::map<std::string, Entry>                    entries;
      std::map<std::string, std::unique_ptr<Section>> subsections;
    };

  private:
    Section                  root;
    std::vector<std::string> path; ///< of the current subsection

    Section           &current();
    const Section     &current() const;
    const Entry       &entry(const std::string &name) const;
    std::string        where(const std::string &name) const;
  };
} // namespace granulo::core

#endif
