find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one GoogleTest executable per library.
function(granulo_add_gtest name)
  add_executable(${name} ${ARGN})
  granulo_setup_target(${name})
  target_link_libraries(${name} GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# The same for tests of the libraries that do not use deal.II.
function(granulo_add_plain_gtest name)
  add_executable(${name} ${ARGN})
  granulo_setup_plain_target(${name})
  target_link_libraries(${name} GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

set(GRANULO_EXECUTABLE $<TARGET_FILE:granulo>)

foreach(dir core fem fit dem cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
