# Verification and bad-input tests of the continuum solver core (slump-fem
# on single-phase problems with exact solutions). Included from
# tests/fem/CMakeLists.txt.
#
# Each case is a .prm file here that includes the user's parameter file
# from parameter_files/ and sets its output directory; a run test writes
# the output (fixture), a check test (check_fem.py) compares it with the
# exact solution computed independently in python.
set(FEM_PARAMETER_FILES ${CMAKE_SOURCE_DIR}/parameter_files)
set(FEM_TEST_OUTPUT ${SLUMP_TEST_OUTPUT}/fem)
set(FEM_TEST_PRM ${CMAKE_CURRENT_BINARY_DIR}/prm)
file(MAKE_DIRECTORY ${FEM_TEST_OUTPUT} ${FEM_TEST_PRM})
file(GLOB _fem_test_prms ${CMAKE_CURRENT_LIST_DIR}/*.prm)
foreach(_prm ${_fem_test_prms})
  get_filename_component(_name ${_prm} NAME)
  configure_file(${_prm} ${FEM_TEST_PRM}/${_name} @ONLY)
endforeach()

find_package(MPI COMPONENTS C QUIET)
if(NOT MPIEXEC_EXECUTABLE)
  find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
endif()
if(NOT MPIEXEC_NUMPROC_FLAG)
  set(MPIEXEC_NUMPROC_FLAG -np)
endif()
set(FEM_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set(FEM_CHECK ${SLUMP_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_fem.py)

# fem_run(NAME [NP n]): run slump-fem on prm/NAME.prm (fixture fem_NAME).
function(fem_run name)
  cmake_parse_arguments(A "" "NP" "" ${ARGN})
  if(A_NP)
    add_test(NAME fem.${name}.run
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${A_NP}
              $<TARGET_FILE:slump-fem> ${FEM_TEST_PRM}/${name}.prm)
    set_tests_properties(fem.${name}.run PROPERTIES PROCESSORS ${A_NP}
      ENVIRONMENT "${FEM_MPI_ENV}")
  else()
    add_test(NAME fem.${name}.run
      COMMAND $<TARGET_FILE:slump-fem> ${FEM_TEST_PRM}/${name}.prm)
  endif()
  set_tests_properties(fem.${name}.run PROPERTIES LABELS verification
    FIXTURES_SETUP fem_${name} TIMEOUT 300)
endfunction()

# fem_check(NAME REQUIRES fixtures... ARGS check arguments...)
function(fem_check name)
  cmake_parse_arguments(A "" "" "REQUIRES;ARGS" ${ARGN})
  add_test(NAME fem.${name}.check COMMAND ${FEM_CHECK} ${A_ARGS})
  set(_fixtures)
  foreach(f ${A_REQUIRES})
    list(APPEND _fixtures fem_${f})
  endforeach()
  set_tests_properties(fem.${name}.check PROPERTIES LABELS verification
    FIXTURES_REQUIRED "${_fixtures}")
endfunction()

fem_run(poiseuille)
fem_check(poiseuille REQUIRES poiseuille
  ARGS poiseuille ${FEM_TEST_OUTPUT}/poiseuille)

fem_run(manufactured)
fem_check(manufactured REQUIRES manufactured
  ARGS manufactured ${FEM_TEST_OUTPUT}/manufactured)
fem_run(manufactured_fgmres NP 2)
fem_check(manufactured_fgmres REQUIRES manufactured_fgmres
  ARGS manufactured ${FEM_TEST_OUTPUT}/manufactured_fgmres)

foreach(eta_max 100 1000 10000)
  fem_run(bingham_${eta_max})
endforeach()
fem_check(bingham REQUIRES bingham_100 bingham_1000 bingham_10000
  ARGS bingham ${FEM_TEST_OUTPUT}/bingham_100 ${FEM_TEST_OUTPUT}/bingham_1000
       ${FEM_TEST_OUTPUT}/bingham_10000)

fem_run(bagnold_22)
fem_check(bagnold_22 REQUIRES bagnold_22
  ARGS bagnold ${FEM_TEST_OUTPUT}/bagnold_22 22 0.547)
fem_run(bagnold_25)
fem_check(bagnold_25 REQUIRES bagnold_25
  ARGS bagnold ${FEM_TEST_OUTPUT}/bagnold_25 25 2.640)
fem_run(bagnold_3d)
fem_check(bagnold_3d REQUIRES bagnold_3d
  ARGS bagnold ${FEM_TEST_OUTPUT}/bagnold_3d 22 0.547)
fem_run(bagnold_yield)
fem_check(bagnold_yield REQUIRES bagnold_yield
  ARGS bagnold_yield ${FEM_TEST_OUTPUT}/bagnold_yield)
fem_run(bagnold_yield_primal_dual)
fem_check(bagnold_yield_primal_dual REQUIRES bagnold_yield_primal_dual
  ARGS bagnold_yield ${FEM_TEST_OUTPUT}/bagnold_yield_primal_dual)
fem_run(bagnold_stop)
fem_check(bagnold_stop REQUIRES bagnold_stop
  ARGS creep ${FEM_TEST_OUTPUT}/bagnold_stop)
if(MPIEXEC_EXECUTABLE)
  fem_run(bagnold_22_np2 NP 2)
  fem_check(bagnold_22_np2 REQUIRES bagnold_22_np2
    ARGS bagnold ${FEM_TEST_OUTPUT}/bagnold_22_np2 22 0.547)
  fem_check(bagnold_22_serial_vs_np2 REQUIRES bagnold_22 bagnold_22_np2
    ARGS compare ${FEM_TEST_OUTPUT}/bagnold_22 ${FEM_TEST_OUTPUT}/bagnold_22_np2)
endif()

# Bad input (exit code 2) and failing runs (exit code 3): a message naming
# the entry or the failure, and no summary.json.
set(fem_bad_unknown_entry "2;Viscosityy")
set(fem_bad_wrong_type "2;Global refinements")
set(fem_bad_negative_eta_max "2;Maximum viscosity")
set(fem_bad_negative_mu_s "2;Static friction")
set(fem_bad_boundary_id
  "2;bad_boundary_id.prm:4: Boundary conditions/No-slip: boundary id 7 does not exist")
set(fem_bad_missing_boundary "2;boundary id 3 of the mesh has no condition")
set(fem_bad_output_dir "2;Output/Directory")
set(fem_diverge_velocity "3;Divergence velocity")
set(fem_fail_nonlinear "3;nonlinear solver did not converge")
set(fem_fail_linear "3;FGMRES did not converge")
set(fem_fail_nan "3;not finite")
foreach(name bad_unknown_entry bad_wrong_type bad_negative_eta_max
             bad_negative_mu_s bad_boundary_id bad_missing_boundary
             bad_output_dir diverge_velocity fail_nonlinear fail_linear
             fail_nan)
  list(GET fem_${name} 0 code)
  list(GET fem_${name} 1 regex)
  add_test(NAME fem.${name}
    COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py
            --code ${code} --no-file ${FEM_TEST_OUTPUT}/${name}/summary.json
            "${regex}" -- $<TARGET_FILE:slump-fem> ${FEM_TEST_PRM}/${name}.prm)
  set_tests_properties(fem.${name} PROPERTIES LABELS unit)
endforeach()
