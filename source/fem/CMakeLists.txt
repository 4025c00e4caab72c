add_library(granulo_fem STATIC
  banded_lu.cc
  rheology.cc
  problem_parameters.cc
  steady_solver.cc
  solve_command.cc)
granulo_setup_target(granulo_fem)
target_link_libraries(granulo_fem granulo_core_dealii granulo_core nlohmann_json::nlohmann_json
  LAPACK::LAPACK)
