granulo_add_gtest(fit_tests
  test_fits.cc
  test_profile_fit_2d.cc)
target_link_libraries(fit_tests granulo_fit granulo_fem granulo_core_dealii granulo_core)
