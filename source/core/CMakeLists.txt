add_library(granulo_core STATIC
  input_error.cc
  parameter_io.cc
  output_directory.cc)
granulo_setup_target(granulo_core)
