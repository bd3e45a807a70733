# common: the mu(I) rheology, the stability theory (Mohr-Coulomb wedge, log
# spiral, Davis's reduced strength, rupture angles, Rumpf-Richefeu, the
# discrete-continuum bridge) and the run machinery shared by both solvers
# (errors and exit codes, parameter files, the run context and summary.json,
# checkpoint records and fingerprints, the signal guard, CSV series, progress
# lines, the plot scripts).
# The version of the source tree when the executables are built (git
# describe; the project's version outside a git checkout), for --version and
# summary.json (build_info.h): rewritten by a target that runs at every
# build, since a version taken when the build is configured goes stale with
# the next commit.
add_custom_target(slump_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DPROJECT_VERSION=${PROJECT_VERSION}
    -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/source/build_version.cc.in
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/build_version.cc
    -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_version.cc
  COMMENT "slump version from git describe")
configure_file(source/build_info.cc.in
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)

add_library(slump_common
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
  ${CMAKE_CURRENT_BINARY_DIR}/build_version.cc
  source/application.cc
  source/checkpoint_record.cc
  source/checks.cc
  source/column_stability.cc
  source/discrete_bridge.cc
  source/external_script.cc
  source/fingerprint.cc
  source/log_spiral_mechanism.cc
  source/mu_i_rheology.cc
  source/non_associated_strength.cc
  source/parameter_file.cc
  source/resources.cc
  source/run_context.cc
  source/run_io.cc
  source/rupture_angles.cc
  source/signal_guard.cc
  source/summary_json.cc
  source/theory_report.cc
  source/threshold_lines.cc
)
target_include_directories(slump_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
slump_setup_target(slump_common)
add_dependencies(slump_common slump_version)

add_executable(slump-theory apps/slump_theory.cc)
target_link_libraries(slump-theory slump_common)
slump_setup_target(slump-theory)
install(TARGETS slump-theory RUNTIME DESTINATION bin)
