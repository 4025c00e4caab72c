// The parameter handlers of `granulo solve` and `granulo dem`, declared once
// per process and given back their defaults before every input.
//
// Declaring the ~150 entries of `granulo solve` (deal.II ParameterHandler:
// one boost ptree node and one cloned pattern per entry) takes ~15 ms under
// AddressSanitizer, which capped the parameter harnesses at a few dozen
// executions per second. Restoring the defaults instead re-reads the
// handler's own default listing (ShortPRM, printed once after the
// declarations) and restores granulo's own handler in place.
//
// So that a finding stays reproducible from its input alone, set
// GRANULO_FUZZ_CHECK_RESET=1 (ctest does, for the corpus replay): every
// input is then also read by a freshly declared handler, and the outcome
// (the message of the refusal, or every entry's value) must be the same.

#ifndef GRANULO_TESTS_FUZZ_REUSABLE_PARAMETERS_H
#define GRANULO_TESTS_FUZZ_REUSABLE_PARAMETERS_H

#include <deal.II/base/parameter_handler.h>

#include <granulo/core/input_error.h>
#include <granulo/core/parameter_handler.h>
#include <granulo/dem/parameters.h>
#include <granulo/fem/problem_parameters.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>

namespace granulo::fuzz
{
  /// `granulo solve`'s handler (deal.II) in its declared state.
  inline dealii::ParameterHandler &fem_parameters()
  {
    static dealii::ParameterHandler prm;
    static const std::string        defaults = [] {
      fem::ProblemParameters::declare_parameters(prm);
      std::ostringstream out;
      prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::ShortPRM);
      return out.str();
    }();
    // deal.II's parse_input rewinds its subsection stack when a line fails,
    // and core::apply_override leaves every subsection it entered, but a
    // get_double() that throws inside ProblemParameters::parse_parameters
    // leaves the handler in that subsection: back to the top level, which
    // alone holds a subsection "Output".
    while (!prm.subsection_path_exists({"Output"}))
      prm.leave_subsection();
    std::istringstream in(defaults);
    prm.parse_input(in, "defaults");
    return prm;
  }

  /// `granulo dem`'s handler (granulo's own) in its declared state.
  inline core::ParameterHandler &dem_parameters()
  {
    static core::ParameterHandler prm;
    static const bool             declared = [] {
      dem::declare_parameters(prm);
      return true;
    }();
    (void)declared;
    prm.restore_defaults();
    return prm;
  }

  inline std::string state(const dealii::ParameterHandler &prm)
  {
    std::ostringstream out;
    prm.print_parameters(out, dealii::ParameterHandler::OutputStyle::ShortPRM);
    return out.str();
  }

  inline std::string state(const core::ParameterHandler &prm)
  {
    std::ostringstream out;
    prm.print_parameters(out, core::ParameterHandler::OutputStyle::ShortPRM);
    return out.str();
  }

  inline bool check_reset()
  {
    static const bool check = std::getenv("GRANULO_FUZZ_CHECK_RESET") != nullptr;
    return check;
  }

  /// Run @p read on @p prm. When checking: the refusal's message, or every
  /// entry's value after the input (printed even after a refusal, so that
  /// anything a refused input leaves behind shows as well).
  template <class Handler>
  std::string outcome(Handler &prm, const std::function<void(Handler &)> &read)
  {
    std::string result;
    try
      {
        read(prm);
        result = "accepted";
      }
    catch (const core::InputError &e)
      {
        result = std::string("refused: ") + e.what();
      }
    return check_reset() ? result + "\n" + state(prm) : result;
  }

  /// Read one input with the reused handler (and, when checking, with a
  /// fresh one too; a difference aborts, which the fuzzer reports).
  inline void read_fem(const std::function<void(dealii::ParameterHandler &)> &read)
  {
    const std::string reused = outcome(fem_parameters(), read);
    if (check_reset())
      {
        dealii::ParameterHandler fresh;
        fem::ProblemParameters::declare_parameters(fresh);
        if (outcome(fresh, read) != reused)
          {
            std::fprintf(stderr, "reused and fresh handler disagree:\n%s\n", reused.c_str());
            std::abort();
          }
      }
  }

  inline void read_dem(const std::function<void(core::ParameterHandler &)> &read)
  {
    const std::string reused = outcome(dem_parameters(), read);
    if (check_reset())
      {
        core::ParameterHandler fresh;
        dem::declare_parameters(fresh);
        if (outcome(fresh, read) != reused)
          {
            std::fprintf(stderr, "reused and fresh handler disagree:\n%s\n", reused.c_str());
            std::abort();
          }
      }
  }
} // namespace granulo::fuzz

#endif
