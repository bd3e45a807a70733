# common: the mu(I) rheology, the stability theory (Mohr-Coulomb wedge, log
# spiral, Davis's reduced strength, rupture angles, Rumpf-Richefeu, the
# discrete-continuum bridge) and the run machinery shared by both solvers
# (errors and exit codes, parameter files, the run context and summary.json,
# checkpoint records and fingerprints, the signal guard, CSV series, progress
# lines, the plot scripts).
# The version of the source tree when the build is configured (git
# describe; the project's version outside a git checkout), for --version and
# summary.json (build_info.h).
set(SLUMP_VERSION_TEXT ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _git_describe
    RESULT_VARIABLE _git_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_result EQUAL 0 AND _git_describe)
    set(SLUMP_VERSION_TEXT "${PROJECT_VERSION} (git ${_git_describe})")
  endif()
endif()
configure_file(source/build_info.cc.in
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)

add_library(slump_common
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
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

add_executable(slump-theory apps/slump_theory.cc)
target_link_libraries(slump-theory slump_common)
slump_setup_target(slump-theory)
install(TARGETS slump-theory RUNTIME DESTINATION bin)
