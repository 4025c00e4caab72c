#include <granulo/core/input_error.h>
#include <granulo/fit/data_table.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace granulo::fit
{
  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto b = s.find_first_not_of(" \t\r");
      if (b == std::string::npos)
        return "";
      const auto e = s.find_last_not_of(" \t\r");
      return s.substr(b, e - b + 1);
    }

    std::vector<std::string> split(const std::string &line)
    {
      std::vector<std::string> cells;
      std::stringstream        ss(line);
      std::string              cell;
      while (std::getline(ss, cell, ','))
        cells.push_back(trim(cell));
      if (!line.empty() && line.back() == ',')
        cells.push_back("");
      return cells;
    }
    std::string number(const double v)
    {
      std::ostringstream s;
      s << std::setprecision(10) << v;
      return s.str();
    }
  } // namespace

  DataTable DataTable::read_csv(const std::string &file)
  {
    std::ifstream in(file);
    if (!in)
      throw core::InputError(file + ": cannot open data file");
    DataTable    t;
    t.filename = file;
    std::string  text;
    unsigned int line_number = 0;
    bool         have_header = false;
    while (std::getline(in, text))
      {
        ++line_number;
        const std::string line = trim(text);
        if (line.empty() || line[0] == '#')
          continue;
        const auto cells = split(line);
        if (!have_header)
          {
            for (const auto &c : cells)
              {
                if (c.empty())
                  throw core::InputError(file + ":" + std::to_string(line_number) +
                                         ": empty column name in the header");
                if (t.columns.count(c))
                  throw core::InputError(file + ":" + std::to_string(line_number) +
                                         ": column '" + c + "' appears twice");
                t.names.push_back(c);
                t.columns[c];
              }
            have_header = true;
            continue;
          }
        if (cells.size() != t.names.size())
          throw core::InputError(file + ":" + std::to_string(line_number) + ": " +
                                 std::to_string(cells.size()) + " cells, the header has " +
                                 std::to_string(t.names.size()));
        for (std::size_t k = 0; k < cells.size(); ++k)
          {
            const char *begin = cells[k].c_str();
            char       *end   = nullptr;
            const double v    = std::strtod(begin, &end);
            if (cells[k].empty() || *end != '\0')
              throw core::InputError(file + ":" + std::to_string(line_number) +
                                     ": column '" + t.names[k] + "': '" + cells[k] +
                                     "' is not a number");
            t.columns[t.names[k]].push_back(v);
          }
        t.line_numbers.push_back(line_number);
      }
    if (!have_header)
      throw core::InputError(file + ": no header line (the data file is empty)");
    return t;
  }

  bool DataTable::has(const std::string &column) const
  {
    return columns.count(column) > 0;
  }

  std::string DataTable::first_present(const std::vector<std::string> &candidates) const
  {
    for (const auto &c : candidates)
      if (has(c))
        return c;
    return "";
  }

  const std::vector<double> &DataTable::raw_column(const std::string &name) const
  {
    const auto it = columns.find(name);
    if (it == columns.end())
      {
        std::string list;
        for (const auto &n : names)
          list += (list.empty() ? "" : " ") + n;
        throw core::InputError(filename + ": no column '" + name + "' (columns: " + list + ")");
      }
    return it->second;
  }

  const std::vector<double> &DataTable::column(const std::string &name) const
  {
    const auto &c = raw_column(name);
    for (std::size_t i = 0; i < c.size(); ++i)
      if (!std::isfinite(c[i]))
        throw core::InputError(where(i) + ": column '" + name + "' is not finite (" +
                               number(c[i]) + ")");
    return c;
  }

  std::string DataTable::where(const std::size_t i) const
  {
    return filename + ":" + std::to_string(line_numbers[i]);
  }

  void require_increasing(const DataTable &table, const std::string &column)
  {
    const auto &x = table.column(column);
    for (std::size_t i = 1; i < x.size(); ++i)
      if (!(x[i] > x[i - 1]))
        throw core::InputError(table.where(i) + ": column '" + column + "': " +
                               (x[i] == x[i - 1] ? "duplicate" : "unsorted") +
                               " position " + number(x[i]) +
                               " (positions must increase strictly)");
  }
} // namespace granulo::fit
