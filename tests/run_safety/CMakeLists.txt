# What a run keeps with its results and what it refuses to touch, for the
# three executables (check_run_safety.py says what each mode asserts):
#   run_safety.self_include.*   a file that includes itself, or two that
#                               include each other: exit 2 naming the file
#                               and the line (not a stack overflow)
#   run_safety.validate.*       --validate: 0 on a good file, 2 on a bad
#                               one, no output directory either way
#   run_safety.memory.*         a column at Maximum level = 20, a discrete
#                               column of 1e5 by 1e5 d: refused by the memory
#                               estimate (exit 2, the entry named), nothing
#                               created
#   run_safety.stale_summary    another input's results refused, and a run
#                               that fails leaves no earlier summary.json
#   run_safety.provenance.*     original.prm and the build in summary.json
#   run_safety.semicolon        an output directory with ';' in its name and
#                               a plot script: no shell runs it
#   run_safety.mpi_*            under mpirun -np 2: one message per error,
#                               exit 4 after SIGTERM
set(RS_OUT ${SLUMP_TEST_OUTPUT}/run_safety)
set(RS_PRM ${CMAKE_CURRENT_BINARY_DIR}/prm)
set(RS_CHECK ${SLUMP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_safety.py)
set(RS_FAIL ${SLUMP_PYTHON} ${CMAKE_SOURCE_DIR}/tests/expect_failure.py)
set(RS_FILES ${CMAKE_SOURCE_DIR}/parameter_files)
file(MAKE_DIRECTORY ${RS_OUT} ${RS_PRM})

# Include cycles.
file(WRITE ${RS_PRM}/self_include.prm "# includes itself\ninclude ${RS_PRM}/self_include.prm\n")
file(WRITE ${RS_PRM}/cycle_a.prm "include ${RS_PRM}/cycle_b.prm\n")
file(WRITE ${RS_PRM}/cycle_b.prm "set End time = 1\ninclude ${RS_PRM}/cycle_a.prm\n")
set(rs_programs slump-theory)
if(TARGET slump-fem)
  list(APPEND rs_programs slump-fem)
endif()
if(TARGET slump-dem)
  list(APPEND rs_programs slump-dem)
endif()
foreach(program ${rs_programs})
  add_test(NAME run_safety.self_include.${program}
    COMMAND ${RS_FAIL} --code 2
      "self_include.prm:2: include .*self_include.prm: an include cycle"
      -- $<TARGET_FILE:${program}> ${RS_PRM}/self_include.prm)
  add_test(NAME run_safety.include_cycle.${program}
    COMMAND ${RS_FAIL} --code 2
      "cycle_b.prm:2: include .*cycle_a.prm: an include cycle"
      -- $<TARGET_FILE:${program}> ${RS_PRM}/cycle_a.prm)
  set_tests_properties(run_safety.self_include.${program}
    run_safety.include_cycle.${program} PROPERTIES LABELS unit)
endforeach()

# A directory given as the parameter file.
add_test(NAME run_safety.directory_as_input
  COMMAND ${RS_FAIL} --code 2 "is a directory"
    -- $<TARGET_FILE:slump-theory> ${RS_PRM})
set_tests_properties(run_safety.directory_as_input PROPERTIES LABELS unit)

if(TARGET slump-fem)
  set(fem_column "include ${RS_FILES}/column_collapse.prm\n")
  file(WRITE ${RS_PRM}/fem_good.prm "${fem_column}subsection Output\n  set Directory = ${RS_OUT}/fem_good\nend\n")
  file(WRITE ${RS_PRM}/fem_bad.prm "${fem_column}subsection Material model\n  subsection mu(I)\n    set Static friction = -0.38\n  end\nend\nsubsection Output\n  set Directory = ${RS_OUT}/fem_bad\nend\n")
  add_test(NAME run_safety.validate.fem
    COMMAND ${RS_CHECK} validate $<TARGET_FILE:slump-fem>
      ${RS_PRM}/fem_good.prm ${RS_OUT}/fem_good
      ${RS_PRM}/fem_bad.prm ${RS_OUT}/fem_bad)
  # The paper's column at finest level 20: some 1e11 cells.
  file(WRITE ${RS_PRM}/fem_level20.prm "${fem_column}subsection Mesh refinement\n  set Maximum level = 20\nend\nsubsection Output\n  set Directory = ${RS_OUT}/fem_level20\nend\n")
  add_test(NAME run_safety.memory.fem_level20
    COMMAND ${RS_FAIL} --code 2 --no-file ${RS_OUT}/fem_level20
      "fem_level20.prm:3: Mesh refinement/Maximum level = 20: the run would need about .* more than Resources/Maximum memory fraction = 0.8"
      -- $<TARGET_FILE:slump-fem> ${RS_PRM}/fem_level20.prm)
  # Poiseuille into a directory, then a failing input (a NaN body force)
  # into the same directory, refused, then allowed to overwrite.
  set(fem_poiseuille "include ${RS_FILES}/fem_poiseuille.prm\nsubsection Output\n  set Directory = ${RS_OUT}/fem_stale\nend\n")
  set(fem_nan "subsection Equations\n  set Use body force = true\n  subsection Body force\n    set Function expression = sqrt(-1); 0\n  end\nend\n")
  file(WRITE ${RS_PRM}/fem_stale_good.prm "${fem_poiseuille}")
  file(WRITE ${RS_PRM}/fem_stale_nan.prm "${fem_poiseuille}${fem_nan}")
  file(WRITE ${RS_PRM}/fem_stale_nan_overwrite.prm "${fem_poiseuille}${fem_nan}subsection Output\n  set Overwrite = true\nend\n")
  add_test(NAME run_safety.stale_summary
    COMMAND ${RS_CHECK} stale_summary $<TARGET_FILE:slump-fem>
      ${RS_PRM}/fem_stale_good.prm ${RS_PRM}/fem_stale_nan.prm
      ${RS_PRM}/fem_stale_nan_overwrite.prm ${RS_OUT}/fem_stale)
  add_test(NAME run_safety.provenance.fem
    COMMAND ${RS_CHECK} provenance $<TARGET_FILE:slump-fem>
      ${SLUMP_TEST_OUTPUT}/fem/poiseuille)
  set_tests_properties(run_safety.provenance.fem PROPERTIES
    FIXTURES_REQUIRED fem_poiseuille)
  set_tests_properties(run_safety.validate.fem run_safety.memory.fem_level20
    run_safety.stale_summary run_safety.provenance.fem PROPERTIES LABELS unit)

  # Under MPI.
  find_program(RS_MPIEXEC NAMES mpiexec mpirun)
  if(RS_MPIEXEC)
    add_test(NAME run_safety.mpi_one_message
      COMMAND ${RS_CHECK} mpi_one_message ${RS_MPIEXEC}
        $<TARGET_FILE:slump-fem> ${RS_PRM}/fem_bad.prm)
    file(WRITE ${RS_PRM}/fem_interrupt.prm "${fem_column}subsection Mesh refinement\n  set Maximum level = 4\nend\nsubsection Output\n  set Directory = ${RS_OUT}/fem_interrupt\n  set Write fields = false\n  set Write PNG = false\nend\n")
    add_test(NAME run_safety.mpi_interrupt
      COMMAND ${RS_CHECK} mpi_interrupt ${RS_MPIEXEC}
        $<TARGET_FILE:slump-fem> ${RS_PRM}/fem_interrupt.prm
        ${RS_OUT}/fem_interrupt)
    set_tests_properties(run_safety.mpi_one_message run_safety.mpi_interrupt
      PROPERTIES LABELS unit PROCESSORS 2)
  endif()
endif()

if(TARGET slump-dem)
  set(dem_column "include ${RS_FILES}/dem_column.prm\n")
  file(WRITE ${RS_PRM}/dem_good.prm "${dem_column}subsection Output\n  set Directory = ${RS_OUT}/dem_good\nend\n")
  file(WRITE ${RS_PRM}/dem_bad.prm "${dem_column}subsection Contact law\n  set Friction = -0.5\nend\nsubsection Output\n  set Directory = ${RS_OUT}/dem_bad\nend\n")
  add_test(NAME run_safety.validate.dem
    COMMAND ${RS_CHECK} validate $<TARGET_FILE:slump-dem>
      ${RS_PRM}/dem_good.prm ${RS_OUT}/dem_good
      ${RS_PRM}/dem_bad.prm ${RS_OUT}/dem_bad)
  # A discrete column of 1e5 d by 1e5 d (some 5e10 grains, tens of TB:
  # refused on any machine; 1e5 d by the default 20 d, 2.3e6 grains and
  # some 3.4 GB, fits in a machine of 8 GB and runs).
  file(WRITE ${RS_PRM}/dem_tall.prm "${dem_column}subsection Column\n  set Height = 1e5\n  set Half width = 5e4\nend\nsubsection Output\n  set Directory = ${RS_OUT}/dem_tall\nend\n")
  add_test(NAME run_safety.memory.dem_tall
    COMMAND ${RS_FAIL} --code 2 --no-file ${RS_OUT}/dem_tall
      "dem_tall.prm:3: Column/Height = 100000, Column/Half width = 50000: the run would need about .* more than Resources/Maximum memory fraction = 0.8"
      -- $<TARGET_FILE:slump-dem> ${RS_PRM}/dem_tall.prm)
  add_test(NAME run_safety.provenance.dem
    COMMAND ${RS_CHECK} provenance $<TARGET_FILE:slump-dem>
      ${SLUMP_TEST_OUTPUT}/dem/example/output-dem-rain-box)
  set_tests_properties(run_safety.provenance.dem PROPERTIES
    FIXTURES_REQUIRED dem_example)
  # A small column whose plot script (here /bin/echo as the interpreter)
  # is given an output directory with a shell command in its name
  # (check_run_safety.py writes the file: a ';' would split a CMake list).
  file(WRITE ${RS_PRM}/dem_small_column.prm "${dem_column}subsection Column\n  set Height = 4\n  set Half width = 4\n  set Maximum preparation time = 0.3\n  set Maximum slump time = 0.2\n  set PNG = true\n  set Python = /bin/echo\nend\nsubsection Output\n  set VTU interval = 0\nend\n")
  add_test(NAME run_safety.semicolon
    COMMAND ${RS_CHECK} semicolon $<TARGET_FILE:slump-dem>
      ${RS_PRM}/dem_small_column.prm ${RS_OUT}/semicolon
    WORKING_DIRECTORY ${RS_OUT})
  set_tests_properties(run_safety.validate.dem run_safety.memory.dem_tall
    run_safety.provenance.dem run_safety.semicolon PROPERTIES LABELS unit)
endif()
