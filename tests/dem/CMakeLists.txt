granulo_add_plain_gtest(dem_tests
  contact_test.cc
  motion_test.cc
  lees_edwards_test.cc
  simple_shear_test.cc
  stress_definitions_test.cc
  steady_window_test.cc
  reliability_test.cc
  lammps_io_test.cc
  wall_bins_test.cc
  annular_bottom_test.cc)
target_link_libraries(dem_tests granulo_dem granulo_core)
# The end-to-end tests run the executable (bad input, exit codes).
add_dependencies(dem_tests granulo)
target_compile_definitions(dem_tests PRIVATE
  GRANULO_EXECUTABLE="$<TARGET_FILE:granulo>"
  GRANULO_DEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
