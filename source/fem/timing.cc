#include <granulo/fem/timing.h>

#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <unistd.h>

namespace granulo::fem::timing
{
  namespace
  {
    double seconds(const clockid_t clock)
    {
      timespec t{};
      clock_gettime(clock, &t);
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    }
  } // namespace

  std::map<std::string, Phase> &phases()
  {
    static std::map<std::string, Phase> all;
    return all;
  }

  double process_age_s()
  {
    // field 22 of /proc/self/stat: start time in clock ticks after boot
    std::ifstream stat("/proc/self/stat");
    std::string   text((std::istreambuf_iterator<char>(stat)),
                       std::istreambuf_iterator<char>());
    const auto    paren = text.rfind(')');
    if (paren == std::string::npos)
      return 0.;
    std::istringstream fields(text.substr(paren + 2));
    std::string        field;
    // after the command name: state is field 3, start time field 22
    for (int k = 3; k < 22 && (fields >> field); ++k)
      {
      }
    unsigned long long start_ticks = 0;
    if (!(fields >> start_ticks))
      return 0.;
    double        uptime = 0.;
    std::ifstream proc_uptime("/proc/uptime");
    if (!(proc_uptime >> uptime))
      return 0.;
    return uptime - static_cast<double>(start_ticks) /
                      static_cast<double>(sysconf(_SC_CLK_TCK));
  }

  Scope::Scope(const char *name)
    : name(name)
    , wall0(seconds(CLOCK_MONOTONIC))
    , cpu0(seconds(CLOCK_PROCESS_CPUTIME_ID))
  {}

  Scope::~Scope()
  {
    Phase &p = phases()[name];
    p.wall_s += seconds(CLOCK_MONOTONIC) - wall0;
    p.cpu_s += seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
    ++p.calls;
  }
} // namespace granulo::fem::timing
