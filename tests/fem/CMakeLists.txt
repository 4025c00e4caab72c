granulo_add_gtest(fem_tests
  test_rheology.cc
  test_banded_lu.cc
  test_jacobian.cc
  test_solutions.cc
  test_two_dimensional.cc
  test_manufactured.cc
  test_mesh_refinement.cc)
target_link_libraries(fem_tests granulo_fem granulo_core)
