// Fuzz harness: the LAMMPS data file reader (atom_style sphere). Any input
// must either be read or refused with core::InputError; anything else (a
// crash, another exception, a sanitizer report) is a bug.

#include <granulo/core/input_error.h>
#include <granulo/dem/lammps_io.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  std::istringstream       in(std::string(reinterpret_cast<const char *>(data), size));
  granulo::dem::Particles  particles;
  granulo::dem::Box        box;
  try
    {
      granulo::dem::read_lammps_data(in, "fuzz.data", particles, box, 2);
    }
  catch (const granulo::core::InputError &)
    {}
  return 0;
}
