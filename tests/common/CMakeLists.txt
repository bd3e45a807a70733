add_executable(test_common
  test_checkpoint_record.cc
  test_mu_i_rheology.cc
  test_column_stability.cc
  test_discrete_bridge.cc
  test_run_io.cc
)
target_link_libraries(test_common slump_common GTest::gtest_main)
slump_setup_target(test_common)
gtest_discover_tests(test_common PROPERTIES LABELS unit)

# slump-theory: the report prints Eq. 3
# for the paper's mu_s = 0.38 (H_c/l_c = 5.799), and bad input fails with a
# message naming the entry.
add_test(NAME theory.report
  COMMAND slump-theory ${CMAKE_SOURCE_DIR}/parameter_files/theory.prm)
set_tests_properties(theory.report PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "H_c/l_c = 5\\.799.*alpha = atan\\(mu_s\\)/2 \\+ pi/4 = 55\\.40")
add_test(NAME theory.bad_friction
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py --code 2
    "Static friction" -- $<TARGET_FILE:slump-theory> --mu_s=-0.3)
add_test(NAME theory.bad_entry
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py --code 2
    "bad_entry.prm:3: .*Cohesion" -- $<TARGET_FILE:slump-theory>
    ${CMAKE_CURRENT_SOURCE_DIR}/bad_entry.prm)
add_test(NAME theory.negative_bond
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py --code 2
    "Bond number" -- $<TARGET_FILE:slump-theory> --bond=-5)
set_tests_properties(theory.bad_friction theory.bad_entry theory.negative_bond
  PROPERTIES LABELS unit)

# The JSON face used by the study report: Eq. 17 and Eq. 20 for the paper's
# discrete values (n = 9.38 for k = 0.45, mu_s = 0.3; 0.430 Bond).
add_test(NAME theory.json
  COMMAND ${SLUMP_PYTHON} -c "import json,subprocess,sys; j=json.loads(subprocess.check_output(sys.argv[1:])); assert abs(j['n']-9.38)<5e-3 and abs(j['rumpf_Hc_over_d_per_bond']-0.430)<5e-4 and abs(j['critical_height_over_lc']-5.799)<5e-4, j"
    $<TARGET_FILE:slump-theory> --json --mu_s=0.38 --k=0.45 --bridge_mu=0.3)
set_tests_properties(theory.json PROPERTIES LABELS unit)
