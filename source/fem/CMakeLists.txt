# The continuum layer (README, Layout): physics (weak forms), the discrete
# problem, the nonlinear strategies, the scenes, post-processing, and the
# SteadySolver that puts them together.
add_library(granulo_fem STATIC
  banded_lu.cc
  rheology.cc
  problem_parameters.cc
  physics.cc
  cell_stress_ratio.cc
  cell_fields.cc
  discrete_problem_base.cc
  discrete_problem.cc
  mesh_refinement_parameters.cc
  mesh_refinement.cc
  parallel_parameters.cc
  distributed_problem.cc
  mumps_solver.cc
  umfpack_solver.cc
  distributed_postprocessing.cc
  point_location.cc
  nonlinear/solve_report.cc
  nonlinear/newton.cc
  nonlinear/fluidity_predictor.cc
  nonlinear/continuation.cc
  nonlinear/picard.cc
  nonlinear/stress_level_shooting.cc
  scenes/registry.cc
  scenes/annulus.cc
  scenes/plane_shear.cc
  scenes/split_bottom.cc
  scenes/mesh_file.cc
  postprocessing.cc
  output_files.cc
  steady_solver.cc
  solve_command.cc
  timing.cc)
granulo_setup_target(granulo_fem)
# MUMPS directly (mumps_solver.cc): Debian's libmumps-dev, which Trilinos's
# Amesos is built on
find_library(GRANULO_DMUMPS_LIBRARY dmumps REQUIRED)
find_path(GRANULO_DMUMPS_INCLUDE dmumps_c.h REQUIRED)
target_include_directories(granulo_fem SYSTEM PRIVATE ${GRANULO_DMUMPS_INCLUDE})
# UMFPACK directly (umfpack_solver.cc): SuiteSparse's, which deal.II is built on
find_library(GRANULO_UMFPACK_LIBRARY umfpack REQUIRED)
find_path(GRANULO_UMFPACK_INCLUDE umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
target_include_directories(granulo_fem SYSTEM PRIVATE ${GRANULO_UMFPACK_INCLUDE})
target_link_libraries(granulo_fem granulo_core_dealii granulo_core nlohmann_json::nlohmann_json
  LAPACK::LAPACK ${GRANULO_DMUMPS_LIBRARY} ${GRANULO_UMFPACK_LIBRARY})
