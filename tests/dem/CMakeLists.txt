# Tests of the contact-dynamics library and of slump-dem.
add_executable(test_dem_unit test_unit.cc)
target_link_libraries(test_dem_unit slump_dem GTest::gtest_main)
slump_setup_target(test_dem_unit)
gtest_discover_tests(test_dem_unit DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

add_executable(test_dem_verification test_verification.cc)
target_link_libraries(test_dem_verification slump_dem GTest::gtest_main)
slump_setup_target(test_dem_verification)
gtest_discover_tests(test_dem_verification DISCOVERY_TIMEOUT 120 PROPERTIES LABELS verification)

# slump-dem on bad input: a non-zero exit (2, bad input) and a message that
# names what is wrong; no summary.json is written.
set(DEM_BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad_input)
set(DEM_OUT ${SLUMP_TEST_OUTPUT}/dem)
file(MAKE_DIRECTORY ${DEM_OUT})
set(regex_unknown_entry "Frction")
set(regex_wrong_type "Friction.*rough|rough.*Friction")
set(regex_negative_diameter "Rain box/Minimum diameter = -0.004")
set(regex_negative_friction "Contact law/Friction = -0.5")
set(regex_restitution_above_one "Contact law/Restitution = 1.5")
set(regex_negative_bond "Contact law/Bond number = -1")
set(regex_unknown_bond_model "unknown_bond_model.prm:2: .*glue.*Bond model")
set(regex_unknown_kernel "Kernel.*avx1024|avx1024.*Kernel")
foreach(name unknown_entry wrong_type negative_diameter negative_friction
             restitution_above_one negative_bond unknown_bond_model
             unknown_kernel)
  set(regex "${regex_${name}}")
  add_test(NAME dem_bad_${name}
    COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py
            --code 2 --no-file ${DEM_OUT}/bad_${name}/summary.json
            "${regex}" -- $<TARGET_FILE:slump-dem> ${DEM_BAD}/${name}.prm
    WORKING_DIRECTORY ${DEM_OUT})
  set_tests_properties(dem_bad_${name} PROPERTIES LABELS unit)
endforeach()

# The example .prm, run as a user would (its relative output directory in a
# scratch directory), and its output checked (check_rain_box.py).
set(DEM_EXAMPLE_DIR ${DEM_OUT}/example)
file(MAKE_DIRECTORY ${DEM_EXAMPLE_DIR})
add_test(NAME dem_example_rain_box
  COMMAND $<TARGET_FILE:slump-dem>
          ${CMAKE_SOURCE_DIR}/parameter_files/dem_rain_box.prm
  WORKING_DIRECTORY ${DEM_EXAMPLE_DIR})
add_test(NAME dem_example_rain_box_check
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_rain_box.py
          ${DEM_EXAMPLE_DIR}/output-dem-rain-box 400)
set_tests_properties(dem_example_rain_box PROPERTIES
  LABELS verification FIXTURES_SETUP dem_example)
set_tests_properties(dem_example_rain_box_check PROPERTIES
  LABELS verification FIXTURES_REQUIRED dem_example)

# Restart from the example's checkpoint (into another directory) and run on
# to 1.05 s: the example's input with a longer end time, allowed.
file(WRITE ${DEM_OUT}/restart.prm
  "include ${CMAKE_SOURCE_DIR}/parameter_files/dem_rain_box.prm\n"
  "set End time = 1.05\n"
  "subsection Output\n  set Directory = ${DEM_OUT}/restart\nend\n"
  "subsection Checkpoint\n  set Restart file = "
  "${DEM_EXAMPLE_DIR}/output-dem-rain-box/checkpoint.bin\n"
  "  set Allow changed entries = End time\nend\n")
add_test(NAME dem_restart_from_example
  COMMAND $<TARGET_FILE:slump-dem> ${DEM_OUT}/restart.prm)
set_tests_properties(dem_restart_from_example PROPERTIES
  LABELS verification FIXTURES_REQUIRED dem_example
  PASS_REGULAR_EXPRESSION "Restarted from .* at t = 1 s, step 5000")

# Two more restarts into that directory, from a copy of its checkpoint
# (t = 1.05 s, step 5250): on to 1.1 s, then from the copy again, older than
# the series now: steps.csv must hold steps 5001-5500 once each.
add_test(NAME dem_restart_keep_older
  COMMAND ${CMAKE_COMMAND} -E copy ${DEM_OUT}/restart/checkpoint.bin
          ${DEM_OUT}/restart/older.bin)
file(WRITE ${DEM_OUT}/restart_older.prm
  "include ${CMAKE_SOURCE_DIR}/parameter_files/dem_rain_box.prm\n"
  "set End time = 1.1\n"
  "subsection Output\n  set Directory = ${DEM_OUT}/restart\nend\n"
  "subsection Checkpoint\n  set Restart file = ${DEM_OUT}/restart/older.bin\n"
  "  set Allow changed entries = End time\nend\n")
add_test(NAME dem_restart_on COMMAND $<TARGET_FILE:slump-dem>
  ${DEM_OUT}/restart_older.prm)
add_test(NAME dem_restart_from_older COMMAND $<TARGET_FILE:slump-dem>
  ${DEM_OUT}/restart_older.prm)
add_test(NAME dem_restart_series_once
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_restart_series.py
          ${DEM_OUT}/restart 5001 5500)
set_tests_properties(dem_restart_from_example PROPERTIES
  FIXTURES_SETUP dem_restarted)
set_tests_properties(dem_restart_keep_older PROPERTIES
  FIXTURES_REQUIRED dem_restarted FIXTURES_SETUP dem_restart_older)
set_tests_properties(dem_restart_on PROPERTIES
  FIXTURES_REQUIRED dem_restart_older FIXTURES_SETUP dem_restart_on)
set_tests_properties(dem_restart_from_older PROPERTIES
  FIXTURES_REQUIRED dem_restart_on FIXTURES_SETUP dem_restart_from_older)
set_tests_properties(dem_restart_series_once PROPERTIES
  FIXTURES_REQUIRED dem_restart_from_older)
set_tests_properties(dem_restart_keep_older dem_restart_on
  dem_restart_from_older dem_restart_series_once PROPERTIES LABELS unit)

# A restart file is used only by the input that wrote it: the example's
# checkpoint with another friction coefficient, and a column's checkpoint
# in the rain-box case, are refused (exit code 2) naming the entries with
# both values.
file(WRITE ${DEM_OUT}/restart_other_friction.prm
  "include ${CMAKE_SOURCE_DIR}/parameter_files/dem_rain_box.prm\n"
  "subsection Contact law\n  set Friction = 0.3\nend\n"
  "subsection Output\n  set Directory = ${DEM_OUT}/other_friction\nend\n"
  "subsection Checkpoint\n  set Restart file = "
  "${DEM_EXAMPLE_DIR}/output-dem-rain-box/checkpoint.bin\nend\n")
add_test(NAME dem_restart_other_friction_refused
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py
          --code 2 --no-file ${DEM_OUT}/other_friction/summary.json
          "Restart file: .*written with other parameters: Contact law/Friction = 0.5 there, 0.3 here"
          -- $<TARGET_FILE:slump-dem> ${DEM_OUT}/restart_other_friction.prm)
set_tests_properties(dem_restart_other_friction_refused PROPERTIES
  LABELS unit FIXTURES_REQUIRED dem_example)
file(WRITE ${DEM_OUT}/restart_rain_box_from_column.prm
  "include ${CMAKE_SOURCE_DIR}/parameter_files/dem_rain_box.prm\n"
  "subsection Output\n  set Directory = ${DEM_OUT}/rain_box_from_column\nend\n"
  "subsection Checkpoint\n  set Restart file = "
  "${DEM_OUT}/column_bond150_part/checkpoint.bin\nend\n")
add_test(NAME dem_restart_other_case_refused
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py
          --code 2 --no-file ${DEM_OUT}/rain_box_from_column/summary.json
          "Restart file: .*Case = column there, rain box here"
          -- $<TARGET_FILE:slump-dem> ${DEM_OUT}/restart_rain_box_from_column.prm)
set_tests_properties(dem_restart_other_case_refused PROPERTIES
  LABELS validation FIXTURES_REQUIRED dem_column_bond150_part)

# Truncated, wrong-version and corrupted (bytes flipped inside the data)
# checkpoints made from the example's: refused (exit code 2) naming the file
# and the damage, never resumed.
add_test(NAME dem_make_bad_checkpoints
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_bad_checkpoints.py
          ${DEM_EXAMPLE_DIR}/output-dem-rain-box/checkpoint.bin
          ${DEM_OUT}/truncated.bin ${DEM_OUT}/wrong_version.bin
          ${DEM_OUT}/flipped.bin)
set_tests_properties(dem_make_bad_checkpoints PROPERTIES
  LABELS unit FIXTURES_REQUIRED dem_example FIXTURES_SETUP dem_bad_checkpoints)
set(regex_truncated "truncated")
set(regex_wrong_version "format version 99")
set(regex_flipped "corrupt: its data do not match their checksum")
foreach(name truncated wrong_version flipped)
  set(regex "${regex_${name}}")
  file(WRITE ${DEM_OUT}/restart_${name}.prm
    "subsection Output\n  set Directory = ${DEM_OUT}/bad_${name}\nend\n"
    "subsection Checkpoint\n  set Restart file = ${DEM_OUT}/${name}.bin\nend\n")
  add_test(NAME dem_bad_checkpoint_${name}
    COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py
            --code 2 --no-file ${DEM_OUT}/bad_${name}/summary.json
            "Restart file.*${name}.bin.*${regex}"
            -- $<TARGET_FILE:slump-dem> ${DEM_OUT}/restart_${name}.prm)
  set_tests_properties(dem_bad_checkpoint_${name} PROPERTIES
    LABELS unit FIXTURES_REQUIRED dem_bad_checkpoints)
endforeach()

# The verification suite once more with the scalar NSGS kernel (the default
# is the fastest this processor has), as on a processor without AVX2.
add_test(NAME dem_verification_scalar_kernel COMMAND test_dem_verification)
set_tests_properties(dem_verification_scalar_kernel PROPERTIES
  LABELS verification ENVIRONMENT SLUMP_DEM_KERNEL=scalar)

# Column experiments at small size (label validation): a square
# column H0 = R0 = 10 d prepared by rain reaches the paper's solid fraction
# (0.85 +- 0.03; with the core measured one d from the walls we accept
# 0.78-0.88); without cohesion it slumps (dY well above the 0.1 boundary);
# at Bond 150, far above the paper's boundary (H0/d = 0.45 Bond, i.e. Bond 22
# here; the issue asks for Bond > 4 H0/d = 40) it stays (dY < 0.1) with
# cohesive contacts in tension (Z_c > 0.5; the paper's Fig. 12: 0.75-1.3 at
# Bond 50-125); and the same seed gives the same grains bit for bit.
set(DEM_COLUMN ${CMAKE_CURRENT_SOURCE_DIR}/column)
foreach(run column_bond0 column_bond150 column_bond150_again
            column_prep_frictional column_prep_frictionless)
  add_test(NAME dem_${run}
    COMMAND $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/${run}.prm
    WORKING_DIRECTORY ${DEM_OUT})
  set_tests_properties(dem_${run} PROPERTIES LABELS validation
    FIXTURES_SETUP dem_${run})
endforeach()
add_test(NAME dem_column_bond0_slumps
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
          ${DEM_OUT}/column_bond0/summary.json
          dY > 0.3  stable == false  phi_prepared >= 0.78  phi_prepared <= 0.88
          n_grains > 150)
set_tests_properties(dem_column_bond0_slumps PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_column_bond0)
add_test(NAME dem_column_bond150_stays
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
          ${DEM_OUT}/column_bond150/summary.json
          dY < 0.1  stable == true  Zc > 0.5  phi_prepared >= 0.78
          phi_prepared <= 0.88)
set_tests_properties(dem_column_bond150_stays PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_column_bond150)
add_test(NAME dem_column_same_seed_same_grains
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_particles.py
          ${DEM_OUT}/column_bond150 ${DEM_OUT}/column_bond150_again)
set_tests_properties(dem_column_same_seed_same_grains PROPERTIES
  LABELS validation
  FIXTURES_REQUIRED "dem_column_bond150;dem_column_bond150_again")

# The preparation by frictionless rain (friction 0 while the grains rain
# and settle, restored before cohesion): on the same seed it packs denser
# than the frictional rain. The margin 0.01 is above the spread of the
# frictional rain's phi_prepared from one realisation to the next
# (0.798-0.813 over the sizes and seeds of the reduced series B) and below
# the gain measured (0.838 against 0.813 at this size, doc/dem.md): 2-D
# frictionless disks pack towards random close packing, frictional ones
# stop looser (the runs column_prep_*, above).
add_test(NAME dem_frictionless_rain_is_denser
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_summaries.py
          ${DEM_OUT}/column_prep_frictionless/summary.json phi_prepared >
          ${DEM_OUT}/column_prep_frictional/summary.json 0.01)
set_tests_properties(dem_frictionless_rain_is_denser PROPERTIES
  LABELS validation
  FIXTURES_REQUIRED "dem_column_prep_frictional;dem_column_prep_frictionless")

# A column run stopped during the slump (End time 0.55 s, after the release
# at about 0.46 s) and restarted from its checkpoint ends with the same
# grains, bit for bit, as the uninterrupted run.
add_test(NAME dem_column_bond150_part
  COMMAND $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/column_bond150_part.prm
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_column_bond150_part PROPERTIES LABELS validation
  FIXTURES_SETUP dem_column_bond150_part)
add_test(NAME dem_column_bond150_restart
  COMMAND $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/column_bond150_restart.prm
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_column_bond150_restart PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_column_bond150_part
  FIXTURES_SETUP dem_column_bond150_restart)
add_test(NAME dem_column_restart_same_grains
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_particles.py
          ${DEM_OUT}/column_bond150 ${DEM_OUT}/column_bond150_restart)
set_tests_properties(dem_column_restart_same_grains PROPERTIES
  LABELS validation
  FIXTURES_REQUIRED "dem_column_bond150;dem_column_bond150_restart")

# Preparation reuse: the Bond-150 column with its prepared column
# written to a file (after removing any file left by an earlier ctest run,
# so that the first run really prepares it) and then read by a second run;
# both end with the grains of the run without a preparation file, bit for
# bit; another seed pointed at the same file is refused, naming the entry.
add_test(NAME dem_column_prep_clean
  COMMAND ${CMAKE_COMMAND} -E remove -f ${DEM_OUT}/column_prepared.prep)
set_tests_properties(dem_column_prep_clean PROPERTIES LABELS validation
  FIXTURES_SETUP dem_column_prep_clean)
add_test(NAME dem_column_bond150_prep_write
  COMMAND $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/column_bond150_prep_write.prm
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_column_bond150_prep_write PROPERTIES
  LABELS validation FIXTURES_REQUIRED dem_column_prep_clean
  FIXTURES_SETUP dem_column_bond150_prep_write
  PASS_REGULAR_EXPRESSION "prepared column written to column_prepared.prep")
add_test(NAME dem_column_bond150_prep_reuse
  COMMAND $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/column_bond150_prep_reuse.prm
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_column_bond150_prep_reuse PROPERTIES
  LABELS validation FIXTURES_REQUIRED dem_column_bond150_prep_write
  FIXTURES_SETUP dem_column_bond150_prep_reuse
  PASS_REGULAR_EXPRESSION "prepared column \\(t = [0-9.]+ s, [0-9]+ grains\\) read from file")
foreach(run prep_write prep_reuse)
  add_test(NAME dem_column_${run}_same_grains
    COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_particles.py
            ${DEM_OUT}/column_bond150 ${DEM_OUT}/column_bond150_${run})
  set_tests_properties(dem_column_${run}_same_grains PROPERTIES
    LABELS validation
    FIXTURES_REQUIRED "dem_column_bond150;dem_column_bond150_${run}")
endforeach()
add_test(NAME dem_column_prep_mismatch
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py --code 2
          --keep-file ${DEM_OUT}/column_prepared.prep
          "Preparation file 'column_prepared.prep': prepared with Solver/Seed = 1, this run has 7"
          -- $<TARGET_FILE:slump-dem> ${DEM_COLUMN}/column_prep_mismatch.prm
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_column_prep_mismatch PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_column_bond150_prep_reuse)

# The study driver on three tiny columns sharing one prepared column
# (scripts/slump_study.py, results.csv, verdicts, Figs. 9 and 10).
add_test(NAME dem_study_tiny_clean
  COMMAND ${CMAKE_COMMAND} -E remove_directory ${DEM_OUT}/study_tiny)
set_tests_properties(dem_study_tiny_clean PROPERTIES LABELS validation
  FIXTURES_SETUP dem_study_tiny_clean)
add_test(NAME dem_study_tiny
  COMMAND ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/slump_study.py
          ${DEM_COLUMN}/study_tiny.prm --build-dir ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${DEM_OUT})
set_tests_properties(dem_study_tiny PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_study_tiny_clean FIXTURES_SETUP dem_study_tiny)
add_test(NAME dem_study_tiny_results
  COMMAND ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py
          ${DEM_OUT}/study_tiny)
set_tests_properties(dem_study_tiny_results PROPERTIES LABELS validation
  FIXTURES_REQUIRED dem_study_tiny)
