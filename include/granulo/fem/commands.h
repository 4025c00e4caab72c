#ifndef GRANULO_FEM_COMMANDS_H
#define GRANULO_FEM_COMMANDS_H

#include <granulo/core/command.h>

/// The finite-element commands, one line each: X(name, one-line summary).
/// `granulo --help` lists them without loading deal.II; `granulo NAME ...`
/// starts the `granulo-fem` helper (source/app/fem_main.cc), which runs
/// granulo::fem::make_NAME_command() declared below. To add a command:
/// declare its make_..._command() here, add its line to this list.
#define GRANULO_FEM_COMMANDS(X) \
  X(solve, "steady continuum solve (local mu(I) or non-local fluidity)") \
  X(fit, "calibration: mu(I)/phi(I), A and xi from profiles or DEM fields, shear-band widths") \
  X(compare, "local vs non-local model on the same scene: profiles, torques, lambda, report")

namespace granulo::fem
{
  /// `granulo solve`: steady continuum (local or non-local) solve.
  core::Command make_solve_command();
  /// `granulo fit` (source/fit, library granulo_fit).
  core::Command make_fit_command();
  /// `granulo compare` (source/fit, library granulo_fit).
  core::Command make_compare_command();
} // namespace granulo::fem

#endif
