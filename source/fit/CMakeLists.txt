# Calibration and comparison commands (granulo fit, granulo compare): use
# the continuum solver only through granulo::fem::SteadySolver's public API.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/plot_fit.py GRANULO_PLOT_SCRIPT)
configure_file(plot_script.h.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS plot_fit.py)

add_library(granulo_fit STATIC
  data_table.cc
  least_squares.cc
  fit_parameters.cc
  fit_report.cc
  velocity_data.cc
  profile_fit.cc
  local_rheology_fit.cc
  dem_fields_fit.cc
  shear_band_fit.cc
  fit_command.cc
  compare_command.cc)
granulo_setup_target(granulo_fit)
target_include_directories(granulo_fit PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(granulo_fit granulo_fem granulo_core_dealii granulo_core Eigen3::Eigen
  nlohmann_json::nlohmann_json)
