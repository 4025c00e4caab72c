cmake_minimum_required(VERSION 3.13)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(granulo LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)

# Apply deal.II's compile flags, include paths and libraries to a target,
# in the configuration matching CMAKE_BUILD_TYPE.
function(granulo_setup_target target)
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    deal_ii_setup_target(${target} DEBUG)
  else()
    deal_ii_setup_target(${target} RELEASE)
  endif()
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include)
endfunction()

# Library dependency order: core <- fem, core <- dem, app uses all.
add_subdirectory(source/core)
add_subdirectory(source/fem)
if(EXISTS ${PROJECT_SOURCE_DIR}/source/dem/CMakeLists.txt)
  add_subdirectory(source/dem)
endif()
add_subdirectory(source/app)

enable_testing()
add_subdirectory(tests)
