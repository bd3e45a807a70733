# Verification tests of the level set and the interface refinement
# (label verification), added from tests/fem/CMakeLists.txt.
add_executable(test_level_set ${CMAKE_CURRENT_LIST_DIR}/test_level_set.cc)
target_link_libraries(test_level_set slump_fem GTest::gtest_main)
slump_setup_target(test_level_set)
gtest_discover_tests(test_level_set TEST_PREFIX level_set.
  PROPERTIES LABELS verification)

add_executable(test_interface_refinement
  ${CMAKE_CURRENT_LIST_DIR}/test_interface_refinement.cc)
target_link_libraries(test_interface_refinement slump_fem
  GTest::gtest_main)
slump_setup_target(test_interface_refinement)
gtest_discover_tests(test_interface_refinement TEST_PREFIX level_set.
  PROPERTIES LABELS verification)

# The same checks on 2 MPI ranks (p4est partitions the mesh; the figures
# must meet the same tolerances).
find_program(SLUMP_LEVEL_SET_MPIEXEC NAMES mpiexec mpirun)
if(SLUMP_LEVEL_SET_MPIEXEC)
  add_test(NAME level_set_refinement_np2
    COMMAND ${SLUMP_LEVEL_SET_MPIEXEC} -np 2
            $<TARGET_FILE:test_interface_refinement>)
  add_test(NAME level_set_translation_np2
    COMMAND ${SLUMP_LEVEL_SET_MPIEXEC} -np 2 $<TARGET_FILE:test_level_set>
            --gtest_filter=*TranslatedColumn*:*Reinitialization*:*Checkpoint*)
  set_tests_properties(level_set_refinement_np2 level_set_translation_np2
    PROPERTIES LABELS verification PROCESSORS 2
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
