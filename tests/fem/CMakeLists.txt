# Shared by the test executables that read a bundled example's parameters.
add_library(granulo_test_parameters STATIC read_problem_parameters.cc)
granulo_setup_target(granulo_test_parameters)
target_include_directories(granulo_test_parameters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granulo_test_parameters granulo_fem granulo_core)

granulo_add_gtest(fem_tests
  test_rheology.cc
  test_banded_lu.cc
  test_jacobian.cc
  test_cell_stress_ratio.cc
  test_solutions.cc
  test_two_dimensional.cc
  test_mesh_file.cc
  test_parameter_overrides.cc
  test_manufactured.cc
  test_mesh_refinement.cc)
target_link_libraries(fem_tests granulo_test_parameters granulo_fem granulo_core)
