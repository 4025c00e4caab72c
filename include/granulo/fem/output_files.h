#ifndef GRANULO_FEM_OUTPUT_FILES_H
#define GRANULO_FEM_OUTPUT_FILES_H

#include <granulo/fem/steady_solver.h>

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace granulo::fem::output_files
{
  /// profile.csv: r,omega,v_theta,g,mu,I,P,gamma_dot,phi (cartesian:
  /// y,v_x,g,...).
  void write_profile_csv(const std::string              &file,
                         const std::vector<PointValues> &profile,
                         bool                            axisymmetric);

  /// The contents of summary.json (README, Outputs).
  template <int dim>
  nlohmann::json summary(const SteadySolver<dim> &solver,
                         const SolveReport       &report);
} // namespace granulo::fem::output_files

#endif
