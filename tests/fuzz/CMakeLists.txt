# Fuzz harnesses of granulo's own readers (issue 11). Each defines
# LLVMFuzzerTestOneInput. Normal builds link it with replay_main.cc and the
# test suite replays its committed corpus (tests/fuzz/<reader>/) and
# regression inputs (tests/fuzz/regressions/<reader>/). With
# -DGRANULO_FUZZ=ON (clang++ only) they link libFuzzer instead: see
# tests/fuzz/README.md.
#
# The harnesses compile the readers' own sources rather than link the
# libraries, so that a fuzzing build (clang, every flag of libFuzzer) needs
# only these few files and not the solver.
set(_src ${PROJECT_SOURCE_DIR}/source)
set(_lammps_sources ${_src}/dem/lammps_io.cc ${_src}/dem/particles.cc ${_src}/core/input_error.cc)
set(_parameter_sources ${_src}/core/input_error.cc ${_src}/core/command.cc
    ${_src}/core/parameter_handler.cc ${_src}/core/parameter_io.cc ${_src}/core/output_directory.cc
    ${_src}/fem/problem_parameters.cc ${_src}/fem/rheology.cc ${_src}/dem/parameters.cc
    ${_src}/fem/mesh_refinement_parameters.cc ${_src}/fem/parallel_parameters.cc)
set(_sources_lammps_data ${_lammps_sources})
set(_sources_lammps_dump ${_lammps_sources})
set(_sources_parameter_file ${_parameter_sources})
set(_sources_set_override ${_parameter_sources})
set(_sources_fit_csv ${_src}/fit/data_table.cc ${_src}/core/input_error.cc)

set(_fuzzers lammps_data lammps_dump parameter_file set_override)
if(EXISTS ${_src}/fit/data_table.cc)
  list(APPEND _fuzzers fit_csv)
endif()
foreach(name IN LISTS _fuzzers)
  if(GRANULO_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzzer.cc ${_sources_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} ${name}_fuzzer.cc replay_main.cc ${_sources_${name}})
  endif()
  granulo_setup_target(fuzz_${name})
  target_link_libraries(fuzz_${name} OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
  set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND _inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(GRANULO_FUZZ)
    # libFuzzer: a short run from the corpus; new inputs go to the build
    # folder (the first folder given), never into the source tree.
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name}-new)
    add_test(NAME fuzz.${name}
             COMMAND fuzz_${name} -runs=2000 -close_fd_mask=3
                     ${CMAKE_CURRENT_BINARY_DIR}/${name}-new ${_inputs})
  else()
    add_test(NAME fuzz.${name} COMMAND fuzz_${name} ${_inputs})
  endif()
endforeach()
