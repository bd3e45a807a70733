add_executable(test_common
  test_checkpoint_record.cc
  test_mu_i_rheology.cc
  test_column_stability.cc
  test_log_spiral_mechanism.cc
  test_discrete_bridge.cc
  test_non_associated_strength.cc
  test_rupture_angles.cc
  test_run_io.cc
  test_threshold_lines.cc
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

# The bracketing lines through the JSON face for the paper's mu_s = 0.38:
# the log spiral of the vertical cut below each planar wedge (3.83/4 of it
# at phi = 0, Chen 1975), and Davis's non-dilatant reduction of the 2-D
# invariant law equal to Eq. 3 (5.799) to round-off.
add_test(NAME theory.json_lines
  COMMAND ${SLUMP_PYTHON} -c "import json,subprocess,sys; j=json.loads(subprocess.check_output(sys.argv[1:])); k='critical_height_over_lc'; assert abs(j[k+'_reduced_invariant']-5.799)<5e-4 and abs(j[k+'_reduced_spiral_invariant']-j[k+'_spiral'])<1e-9, j; assert j[k+'_spiral']<j[k] and j[k+'_spiral_invariant']<j[k+'_invariant'] and abs(j['roscoe_angle_deg']-45)<1e-12, j"
    $<TARGET_FILE:slump-theory> --json --mu_s=0.38)
# The Fig. 6 lines for the solved half column (R0 = 2, symmetry plane):
# zero at l_c = 0, Eq. 3 = 5.799 l_c while the wedge fits (l_c = 0.2), and
# above it once the critical wedge (4.0 l_c wide) no longer fits (l_c = 0.6).
add_test(NAME theory.map
  COMMAND ${SLUMP_PYTHON} -c "import csv,io,subprocess,sys; r=list(csv.DictReader(io.StringIO(subprocess.check_output(sys.argv[1:],text=True)))); f=lambda i,k: float(r[i][k]); assert len(r)==4 and f(0,'H_c')==0 and abs(f(1,'H_c')-0.2*5.799)<1e-4 and f(3,'H_c')>0.6*5.7991 and f(1,'H_c_spiral_invariant')<f(1,'H_c_invariant'), r"
    $<TARGET_FILE:slump-theory> --map --mu_s=0.38 --width=2 "--far_side=symmetry plane" --map_max=0.6 --map_rows=4)
add_test(NAME theory.bad_dilatancy
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py --code 2
    "Dilatancy angle" -- $<TARGET_FILE:slump-theory> --mu_s=0.38 --psi=30)
set_tests_properties(theory.json_lines theory.map theory.bad_dilatancy
  PROPERTIES LABELS unit)
