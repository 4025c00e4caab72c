// Fuzz harness: the CSV reader of the fit and compare commands
// (fit::DataTable::read_csv). It reads a file, so each input is written to
// a scratch file first. Any input must either be read or refused with
// core::InputError.

#include <granulo/core/input_error.h>
#include <granulo/fit/data_table.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  static const std::string file =
    "/tmp/granulo-fuzz-csv-" + std::to_string(::getpid()) + ".csv";
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char *>(data), size);
  try
    {
      granulo::fit::DataTable::read_csv(file);
    }
  catch (const granulo::core::InputError &)
    {}
  std::remove(file.c_str());
  return 0;
}
