# Embedded DEM: plain C++ with OpenMP below the application; depends on
# granulo_core only (never on granulo_fem or deal.II).
add_library(granulo_dem STATIC
  particles.cc
  neighbor_list.cc
  simulation.cc
  checkpoint.cc
  profiles.cc
  scene.cc
  lammps_io.cc
  snapshot.cc
  run.cc
  parameters.cc
  command.cc)
granulo_setup_plain_target(granulo_dem)
target_link_libraries(granulo_dem granulo_core nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

# The time loop: full optimisation, and sqrt without the errno branch (it
# changes nothing for the non-negative arguments it gets).
# -fno-trapping-math lets the branch-free contact law (computed, then
# selected) be if-converted into SIMD lanes: it only allows speculating
# floating-point operations and changes no value. -ffp-contract=off keeps
# every multiply and add separately rounded whatever the target, so that
# results do not depend on the instruction set (FMA or not): with or
# without GRANULO_DEM_NATIVE the trajectories are bit-identical.
option(GRANULO_DEM_NATIVE
  "Compile the DEM time loop for the build machine (-march=native: wider SIMD lanes in the contact kernel); the binary then needs a CPU like the build machine's"
  ON)
set(granulo_dem_hot_flags -O3 -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(GRANULO_DEM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native GRANULO_DEM_HAVE_MARCH_NATIVE)
  if(GRANULO_DEM_HAVE_MARCH_NATIVE)
    list(APPEND granulo_dem_hot_flags -march=native)
  endif()
endif()
set_source_files_properties(simulation.cc neighbor_list.cc
  PROPERTIES COMPILE_OPTIONS "${granulo_dem_hot_flags}")
