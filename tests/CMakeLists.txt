# ctest suite. Labels: unit (pure functions), verification (exact solutions,
# convergence orders), validation (the paper's results at reduced size).
# Each module's tests are in tests/<module>/: executables run on .prm files
# in their own output directories under SLUMP_TEST_OUTPUT, and check scripts
# (python) assert the physical numbers of the runs; bad input goes through
# tests/expect_failure.py.
set(SLUMP_TEST_OUTPUT ${CMAKE_BINARY_DIR}/test_output)
file(MAKE_DIRECTORY ${SLUMP_TEST_OUTPUT})
# Helpers shared by the tests of every module (scratch_directory.h).
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(common)
if(TARGET slump_dem AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt)
  add_subdirectory(dem)
endif()
if(TARGET slump_fem AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
add_subdirectory(run_safety)

# The study driver (scripts/slump_study.py, on Dask) with a stand-in solver
# (tests/scripts/fake_solver.py, known boundary H0/d = 0.45 Bond), each on a
# local cluster of 2 workers:
#   study.driver      grid, resume, bisection to tolerance, derived entries,
#                     2-core cases one at a time, boundary fit
#   study.reuse       a case is reused only for the same expanded input and
#                     executable (base, include, executable, summary edited)
#   study.safety      --validate refuses a study, a second invocation is
#                     refused, unknown Executable, failures reported, no Dask,
#                     --help examples exist
#   study.interrupt   Ctrl-C stops the study (checkpoints, exit 4), a rerun
#                     resumes; an edited study does not resume
# and on a real dask-scheduler with two dask-workers on 127.0.0.1:
#   study.cluster_faults  a killed worker's case re-run once, Ctrl-C cancels
#                     the queued cases, 2-core cases refused on 1-core workers
foreach(name driver reuse safety interrupt cluster_faults)
  add_test(NAME study.${name}
    COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_study_${name}.py)
  set_tests_properties(study.${name} PROPERTIES LABELS unit PROCESSORS 2
    TIMEOUT 600)
endforeach()

# A two-run continuum study through the driver (stable and collapsing
# columns at reduced resolution, their verdicts and the Fig. 6 plot).
if(TARGET slump-fem)
  add_test(NAME study.fem_small
    COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_fem_study_small.py
      ${CMAKE_BINARY_DIR}
    WORKING_DIRECTORY ${SLUMP_TEST_OUTPUT})
  set_tests_properties(study.fem_small PROPERTIES LABELS validation PROCESSORS 2
    FIXTURES_SETUP study_fem_small)
endif()

# --help of the study driver: the example study's entries are slump-dem's
# parameters, the example and the --dry-run commands run.
if(TARGET slump-dem)
  add_test(NAME study.help
    COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_study_help.py
      ${CMAKE_BINARY_DIR})
  set_tests_properties(study.help PROPERTIES LABELS unit)
endif()

# The continuum study of study.fem_small and the discrete one of
# dem_study_tiny again, through a dask-scheduler with two dask-workers on
# 127.0.0.1: every figure equal to the local run's.
if(TARGET slump-fem AND TARGET slump-dem)
  add_test(NAME study.cluster
    COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_study_cluster.py
      ${CMAKE_BINARY_DIR} ${SLUMP_TEST_OUTPUT}/fem_study_small
      ${SLUMP_TEST_OUTPUT}/dem/study_tiny
    WORKING_DIRECTORY ${SLUMP_TEST_OUTPUT})
  set_tests_properties(study.cluster PROPERTIES LABELS validation PROCESSORS 2
    TIMEOUT 1200 FIXTURES_REQUIRED "study_fem_small;dem_study_tiny")
endif()

# The Richardson extrapolation of the mesh study, on exact power laws.
add_test(NAME study.richardson_estimate
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_richardson_estimate.py)
set_tests_properties(study.richardson_estimate PROPERTIES LABELS verification)
add_test(NAME study.threshold_ratio
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_threshold_ratio.py)
set_tests_properties(study.threshold_ratio PROPERTIES LABELS verification)

# A small version of each continuum study (2 runs each, 6 for the friction
# one; finest level <= 4; 2 jobs), through the driver; each
# check_fem_*_small.py asserts the study's physical numbers against
# tolerances justified in its docstring (the map's is study.fem_small):
#   fem_threshold_small    Fig. 6 vertical line: one bisection round brackets
#                          the 2-D invariant wedge's H_c, above Eq. 3's
#   fem_eta_max_small      Fig. 3: eta_max = 10 creeps further than 1000,
#                          creep ~ 1/eta_max
#   fem_rupture_angle_small Fig. 5: dry rupture angle rises with mu_s, in a
#                          band below Eq. 5
#   fem_mesh_small         mesh study at levels 3, 4 against the mesh table
#   fem_threshold_friction_small  horizontal line for mu_s = 0.3, 0.38, 0.5
#                          (one round, 6 runs): the invariant wedge's
#                          threshold bracketed, Eq. 3's above a standing
#                          column for mu_s = 0.38, 0.5
if(TARGET slump-fem)
  foreach(study fem_threshold_small fem_eta_max_small fem_rupture_angle_small
                fem_mesh_small fem_threshold_friction_small)
    string(REPLACE "fem_" "study.fem_" test_name ${study})
    add_test(NAME ${test_name}
      COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_${study}.py
        ${CMAKE_BINARY_DIR}
      WORKING_DIRECTORY ${SLUMP_TEST_OUTPUT})
    set_tests_properties(${test_name} PROPERTIES LABELS validation PROCESSORS 2
      TIMEOUT 600)
  endforeach()
endif()
