add_test(NAME cli.bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.example_couette_nonlocal
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/couette-1d-nonlocal.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/couette-nonlocal)
add_test(NAME cli.example_couette_local
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/couette-1d-local.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/couette-local)
add_test(NAME cli.example_plane_shear_gravity
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/plane-shear-gravity.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/plane-shear)
add_test(NAME cli.output_safety
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_safety.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.write_faults
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/write_faults.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.example_thesis_cell
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/thesis-cell.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/thesis-cell)
add_test(NAME cli.example_split_bottom
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/split-bottom.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/split-bottom)
add_test(NAME cli.example_annulus_2d
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/annulus-2d.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/annulus-2d)
add_test(NAME cli.fit_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit_bad_input.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.example_fit_couette_xi
         COMMAND $<TARGET_FILE:granulo> fit ${PROJECT_SOURCE_DIR}/prm/fit-couette-xi.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/fit-couette-xi)
add_test(NAME cli.example_fit_split_bottom_xi
         COMMAND $<TARGET_FILE:granulo> fit ${PROJECT_SOURCE_DIR}/prm/fit-split-bottom-xi.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/fit-split-bottom-xi)
add_test(NAME cli.example_fit_mu_of_I
         COMMAND $<TARGET_FILE:granulo> fit ${PROJECT_SOURCE_DIR}/prm/fit-mu-of-I.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/fit-mu-of-I)
add_test(NAME cli.example_compare_couette
         COMMAND $<TARGET_FILE:granulo> compare ${PROJECT_SOURCE_DIR}/prm/compare-couette.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/compare-couette)
add_test(NAME cli.example_compare_thesis_cell
         COMMAND $<TARGET_FILE:granulo> compare ${PROJECT_SOURCE_DIR}/prm/compare-thesis-cell.prm
                 --set "Discretization/Number of cells=12" --set "Discretization/Number of cells along z=6"
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/compare-thesis-cell)
add_test(NAME cli.compare_2d
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_2d.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.executables
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/executables.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.dem_sweep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem_sweep.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.fit_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit_outputs.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.mesh_file_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mesh_file_bad_input.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.example_mesh_file_annulus
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/mesh-file-annulus.prm
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/mesh-file-annulus)
add_test(NAME cli.fit_without_dealii
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit_without_dealii.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.mpi_agreement
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_agreement.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR} thesis-cell)
add_test(NAME cli.mpi_agreement_split_bottom
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_agreement.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR} split-bottom)
# two processes on two cores
set_tests_properties(cli.mpi_agreement cli.mpi_agreement_split_bottom PROPERTIES PROCESSORS 2)
# commands that run in one process refuse mpirun -np 2
add_test(NAME cli.fit_mpi
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/one_process_mpi.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR} fit)
add_test(NAME cli.dem_mpi
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/one_process_mpi.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR} dem)
set_tests_properties(cli.fit_mpi cli.dem_mpi PROPERTIES PROCESSORS 2)
# 2D local model (one unknown: DataOut passes scalar inputs to the derived
# fields; writing solution.vtu used to abort)
add_test(NAME cli.example_thesis_cell_local
         COMMAND $<TARGET_FILE:granulo> solve ${PROJECT_SOURCE_DIR}/prm/thesis-cell.prm
                 --set Rheology/Model=local
                 --set "Discretization/Number of cells=12" --set "Discretization/Number of cells along z=6"
                 --set Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/thesis-cell-local)
# Output/3D view: the 2D solution revolved about the axis (DataOutRotation)
add_test(NAME cli.view_3d
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_3d.sh $<TARGET_FILE:granulo> ${PROJECT_SOURCE_DIR})
