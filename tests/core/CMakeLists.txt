granulo_add_plain_gtest(core_tests
  parameter_handler_test.cc
  error_report_test.cc)
target_link_libraries(core_tests granulo_core)
