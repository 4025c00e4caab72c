granulo_add_gtest(fit_tests
  test_fits.cc
  test_profile_fit_2d.cc
  test_least_squares.cc)
target_link_libraries(fit_tests granulo_test_parameters granulo_fit granulo_fem granulo_core_dealii granulo_core)
