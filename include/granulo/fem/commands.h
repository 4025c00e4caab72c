#ifndef GRANULO_FEM_COMMANDS_H
#define GRANULO_FEM_COMMANDS_H

#include <granulo/core/command.h>

namespace granulo::fem
{
  /// `granulo solve`: steady continuum (local or non-local) solve.
  core::Command make_solve_command();
} // namespace granulo::fem

#endif
