granulo_add_gtest(fem_tests
  test_jacobian.cc)
target_link_libraries(fem_tests granulo_fem granulo_core)
