// Fuzz harness: the LAMMPS text dump readers, per-atom (dump custom) and
// local (contacts). The first byte chooses the reader. Any input must
// either be read or refused with core::InputError.

#include <granulo/core/input_error.h>
#include <granulo/dem/lammps_io.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  if (size == 0)
    return 0;
  std::istringstream in(std::string(reinterpret_cast<const char *>(data) + 1, size - 1));
  try
    {
      if (data[0] & 1)
        granulo::dem::read_lammps_contact_dump(in, "fuzz.dump");
      else
        granulo::dem::read_lammps_dump(in, "fuzz.dump", 2500., 2);
    }
  catch (const granulo::core::InputError &)
    {}
  return 0;
}
