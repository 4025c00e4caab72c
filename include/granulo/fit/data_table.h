#ifndef GRANULO_FIT_DATA_TABLE_H
#define GRANULO_FIT_DATA_TABLE_H

#include <map>
#include <string>
#include <vector>

namespace granulo::fit
{
  /// A CSV file read by its header names (first non-comment line). Extra
  /// columns are kept and ignored by whoever does not ask for them; lines
  /// starting with '#' and empty lines are skipped. Every cell must be a
  /// number ("nan" and "inf" are read, and refused when a column that holds
  /// them is asked for). Errors are core::InputError with one line naming
  /// the file, the line and the column.
  class DataTable
  {
  public:
    static DataTable read_csv(const std::string &file);

    bool has(const std::string &column) const;
    /// The first of @p candidates that the file has, or "" if none.
    std::string first_present(const std::vector<std::string> &candidates) const;
    /// The values of @p column; throws naming the file if it is missing
    /// and naming the line of the first NaN or infinite value.
    const std::vector<double> &column(const std::string &name) const;
    /// The values of @p column without the finiteness check.
    const std::vector<double> &raw_column(const std::string &name) const;

    std::size_t n_rows() const { return line_numbers.size(); }
    /// Line of row @p i in the file (1-based), for messages.
    unsigned int line(const std::size_t i) const { return line_numbers[i]; }
    /// "FILE:LINE" of row @p i.
    std::string where(const std::size_t i) const;
    const std::string &file() const { return filename; }
    const std::vector<std::string> &column_names() const { return names; }

  private:
    std::string                                filename;
    std::vector<std::string>                   names;
    std::map<std::string, std::vector<double>> columns;
    std::vector<unsigned int>                  line_numbers;
  };

  /// Throws InputError unless @p x is strictly increasing (no duplicate or
  /// unsorted positions), naming the line of the first offending row.
  void require_increasing(const DataTable &table, const std::string &column);
} // namespace granulo::fit

#endif
