#ifndef GRANULO_FIT_COMMANDS_H
#define GRANULO_FIT_COMMANDS_H

#include <granulo/core/command.h>

namespace granulo::fit
{
  /// `granulo fit`: calibration of the rheology and fits of xi, lambda.
  core::Command make_fit_command();
  /// `granulo compare`: local vs non-local model on the same scene.
  core::Command make_compare_command();
} // namespace granulo::fit

#endif
