# granulo_core: no deal.II (used by the granulo executable and the DEM).
add_library(granulo_core STATIC
  input_error.cc
  command.cc
  parameter_handler.cc
  output_directory.cc)
granulo_setup_plain_target(granulo_core)

# granulo_core_dealii: reading parameters with deal.II's ParameterHandler
# (the finite-element commands).
add_library(granulo_core_dealii STATIC
  parameter_io.cc)
granulo_setup_target(granulo_core_dealii)
target_link_libraries(granulo_core_dealii granulo_core nlohmann_json::nlohmann_json)
