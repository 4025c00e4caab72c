# Calibration and comparison commands (granulo fit, granulo compare): use
# the continuum solver only through granulo::fem::SteadySolver's public API.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_fit.py GRANULO_PLOT_SCRIPT)
configure_file(plot_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS plot_fit.py)

# granulo_fit_light: the fits that need no finite-element solver and the
# output writers, without deal.II: linked into the granulo executable,
# which runs local-rheology fits itself (light_fit_command.cc).
add_library(granulo_fit_light STATIC
  data_table.cc
  least_squares.cc
  fit_report.cc
  run_fit.cc
  local_rheology_fit.cc
  light_fit_command.cc)
granulo_setup_plain_target(granulo_fit_light)
target_include_directories(granulo_fit_light PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(granulo_fit_light granulo_core Eigen3::Eigen nlohmann_json::nlohmann_json)

add_library(granulo_fit STATIC
  fit_parameters.cc
  solve_parameters.cc
  velocity_data.cc
  profile_fit.cc
  dem_fields_fit.cc
  shear_band_fit.cc
  fit_command.cc
  compare_command.cc
  compare_2d.cc)
granulo_setup_target(granulo_fit)
target_include_directories(granulo_fit PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(granulo_fit granulo_fit_light granulo_fem granulo_core_dealii granulo_core
  Eigen3::Eigen nlohmann_json::nlohmann_json)
