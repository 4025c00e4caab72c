#ifndef GRANULO_FEM_TIMING_H
#define GRANULO_FEM_TIMING_H

#include <map>
#include <string>

namespace granulo::fem::timing
{
  /// Wall and CPU time of one phase of a run, summed over its calls.
  struct Phase
  {
    double        wall_s = 0.;
    double        cpu_s  = 0.; ///< this process's CPU time (all its threads)
    unsigned long calls  = 0;
  };

  /// The phases timed so far in this process, by name. Names nest with '/'
  /// ("newton/line search/omega solve"): a phase includes the ones named
  /// below it, and phases of the same level do not overlap.
  std::map<std::string, Phase> &phases();

  /// Wall time since this process was started (the granulo executable,
  /// before it replaced itself by granulo-fem), from /proc/self/stat:
  /// 0.01 s resolution.
  double process_age_s();

  /// Times the enclosing block as a phase. Cheap (two clock reads at each
  /// end): put around work of 0.1 ms or more.
  class Scope
  {
  public:
    explicit Scope(const char *name);
    ~Scope();
    Scope(const Scope &)            = delete;
    Scope &operator=(const Scope &) = delete;

  private:
    const char *name;
    double      wall0, cpu0;
  };
} // namespace granulo::fem::timing

#endif
