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

  /// 2D: heights z of the radial profiles besides the top surface's
  /// (profile.csv): profile_bottom.csv one grain above the bottom (at most
  /// H/2), profile_mid_height.csv at H/2. Profile fits (Fit/Profile) use
  /// the same lines.
  double bottom_profile_height(const ProblemParameters &p);
  double mid_height_profile_height(const ProblemParameters &p);

  /// The contents of summary.json (README, Outputs).
  template <int dim>
  nlohmann::json summary(const SteadySolver<dim> &solver,
                         const SolveReport       &report);
} // namespace granulo::fem::output_files

#endif
