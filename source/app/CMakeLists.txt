# granulo: the command users run. It does not link deal.II: the DEM runs
# in it, and the finite-element commands are handed to granulo-fem.
add_executable(granulo main.cc)
granulo_setup_plain_target(granulo)
target_link_libraries(granulo granulo_fit_light granulo_core)
if(TARGET granulo_dem)
  target_link_libraries(granulo granulo_dem)
  target_compile_definitions(granulo PRIVATE GRANULO_HAVE_DEM)
endif()
set_target_properties(granulo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# granulo-fem: the finite-element commands (deal.II; solve, fit, compare), started by granulo
# from ../libexec/ relative to its own folder.
add_executable(granulo-fem fem_main.cc)
granulo_setup_target(granulo-fem)
target_link_libraries(granulo-fem granulo_fit granulo_fem granulo_core_dealii granulo_core)
set_target_properties(granulo-fem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/libexec)
add_dependencies(granulo granulo-fem)
