# The continuum solver core (verification and bad input).
include(${CMAKE_CURRENT_SOURCE_DIR}/core_tests.cmake)
add_subdirectory(level_set)
add_subdirectory(column)

# Anderson acceleration of the Picard iteration (label unit).
add_executable(test_anderson_acceleration
  ${CMAKE_CURRENT_SOURCE_DIR}/nonlinear/test_anderson_acceleration.cc)
target_link_libraries(test_anderson_acceleration slump_fem GTest::gtest_main)
slump_setup_target(test_anderson_acceleration)
gtest_discover_tests(test_anderson_acceleration TEST_PREFIX fem.
  DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

# The deposit's front on rasters of prescribed phases, with and without a
# detached lens (unit).
add_executable(test_connected_front ${CMAKE_CURRENT_SOURCE_DIR}/test_connected_front.cc)
target_link_libraries(test_connected_front slump_fem GTest::gtest_main)
slump_setup_target(test_connected_front)
gtest_discover_tests(test_connected_front TEST_PREFIX fem.
  DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

# The rupture-line measure on prescribed fields with a known edge (unit).
add_executable(test_rupture_line ${CMAKE_CURRENT_SOURCE_DIR}/test_rupture_line.cc)
target_link_libraries(test_rupture_line slump_fem GTest::gtest_main)
slump_setup_target(test_rupture_line)
gtest_discover_tests(test_rupture_line TEST_PREFIX fem.
  DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
