# Validation of the two-phase column collapse at reduced
# resolution: finest level 4 (Q2 cells of L_D/64, velocity nodes at
# L_D/128, half the paper's resolution) unless stated, no VTU output.
#
# Every run goes through column_test.py 'run', which takes the real
# parameter file of parameter_files/ and overrides the named entries, so the
# tests check the cases the users run.
set(_col_py ${CMAKE_CURRENT_SOURCE_DIR}/column_test.py)
set(_col_out ${SLUMP_TEST_OUTPUT}/column)
set(_col_prm ${PROJECT_SOURCE_DIR}/parameter_files)
set(_col_reduced
  --set "Mesh refinement/Maximum level=4"
  --set "Output/Write fields=false"
  --set "Output/Write PNG=false"
  --set "Checkpoint/Interval=0"
  --set "Checkpoint/Resume=false")

function(column_run name prm)
  add_test(NAME fem.column.${name}.run
    COMMAND ${SLUMP_PYTHON} ${_col_py} run $<TARGET_FILE:slump-fem>
            ${_col_prm}/${prm} ${_col_out}/${name} ${_col_reduced} ${ARGN})
  set_tests_properties(fem.column.${name}.run PROPERTIES
    LABELS validation FIXTURES_SETUP column_${name}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    TIMEOUT 600)
endfunction()

function(column_check name fixtures)
  add_test(NAME fem.column.${name} COMMAND ${SLUMP_PYTHON} ${_col_py} ${ARGN})
  set_tests_properties(fem.column.${name} PROPERTIES
    LABELS validation FIXTURES_REQUIRED "${fixtures}")
endfunction()

# 1. A column with l_c/H0 = 0.3, 1.7 times Eq. 3's threshold (0.172), run
#    to t = 2 without the early stop. Tolerance 0.02 H0 on the motion of
#    its front (runout) and of its top: the regularised law lets it creep
#    at a shear rate ~ stress / eta_max <= rho g H0 / eta_max = 0.01, i.e.
#    <= 0.01 H0 per unit time over the wedge's thickness H0, decaying as the
#    stresses relax (the resolved peer run crept by 0.005 H0 by t = 5); a
#    collapse moves the front by 0.3 H0 by t = 2 (the reference case).
column_run(stable_t2 column_stable.prm
  --set "Stability/Stop when stable=false" --set "Time stepping/End time=2")
column_check(stable_shape column_stable_t2 stable ${_col_out}/stable_t2 0.02)

# 2. The same column with the early stop: the verdict 'stable' must be
#    certain (decaying creep, extrapolated motion below the threshold)
#    well before t = 2 (it costs a small fraction of a collapse).
column_run(stable_early column_stable.prm)
column_check(stable_early_stop column_stable_early
  stable ${_col_out}/stable_early 0.02 --early 2)

# 2a. A column at rest stays quiet: the same column at the reference
#     resolution (level 5) to t = 5, no early stop. Once the initial
#     transient is over (t > 1) the fastest point anywhere, air included,
#     moves at most 3 times the fastest grain: the air is only dragged by
#     the grains' creep (converged solves: a ratio of 1.7, the same with
#     the nonlinear tolerance at 1e-4 and at 1e-6; 2.2 with the file's 1e-2
#     and the Jacobi-scaled test), whereas a step accepted
#     on |R| alone leaves the air's velocity to the extrapolation, which
#     drifts to 12.6 times the grains by t = 5 ('Nonlinear solver/Jacobi-
#     scaled test', doc/column.md). The granular area is conserved (an
#     incompressible column at rest) to 5e-4 (measured 3.5e-5).
column_run(stable_quiet column_stable.prm
  --set "Mesh refinement/Maximum level=5"
  --set "Stability/Stop when stable=false")
column_check(stable_quiet_air column_stable_quiet
  quiet ${_col_out}/stable_quiet 1 3 5e-4)

# 3. The dry column (tau_c = 0), aspect ratio a = H0/R0 = 0.5, to t = 5.
#    Published 2-D results for small a: (R_inf - R0)/R0 = lambda a with
#    lambda = 1.2 (Lube et al. 2005, JFM 508, quasi-2-D channel, a < 1.8;
#    Lajeunesse et al. 2005, Phys. Fluids 17, 103302), the mu(I) continuum
#    of Lagree et al. (2011, JFM 686) within these data; the coefficient
#    depends on the grains and the channel (Balmforth & Kerswell 2005, JFM
#    538), and this material (mu_s = 0.38, 20.8 deg) is less frictional
#    than most experimental grains. Band: 1.2 a +- 50 %, i.e.
#    (R_inf - R0)/R0 in [0.3, 0.9] (doc/column.md).
column_run(dry column_dry.prm)
column_check(dry_runout column_dry dry ${_col_out}/dry 0.3 0.9)

# 4. The paper's Fig. 4 case (l_c/H0 = 0.1) at the reference resolution
#    (finest level 5), stopping once the flow has stopped: it collapses;
#    the edge of the region that moved faster than 1e-2 sqrt(g R0), fitted
#    by a line, within 10 degrees of Eq. 5 (55.4 deg; the paper's Fig. 5:
#    with cohesion the theory overestimates it); the corner above it
#    undeformed: the best rigid motion maps its initial material points
#    (tracers farther than 0.4 H0 from the line, "Output/Corner margin")
#    onto the final ones to 10 % of the corner's size, after it slid by
#    more than 0.1 H0 (the dry column's corner is sheared by 87 % of its
#    size, doc/column.md); the granular area conserved to 0.5 % (the
#    issue's target).
column_run(cohesive column_collapse.prm
  --set "Mesh refinement/Maximum level=5"
  --set "Stability/Stop when stopped=true")
column_check(cohesive_rupture column_cohesive
  cohesive ${_col_out}/cohesive 10 0.10 0.005)

# 5. 2 MPI ranks against 1 on the reference case to t = 1: the runout to
#    1e-3 (solver tolerance and p4est's partition-dependent coarsening,
#    not bitwise).
column_run(serial_t1 column_collapse.prm --set "Time stepping/End time=1")
column_run(mpi2_t1 column_collapse.prm --set "Time stepping/End time=1"
  --np 2)
column_check(mpi_runout "column_serial_t1;column_mpi2_t1"
  compare ${_col_out}/serial_t1 ${_col_out}/mpi2_t1 1e-3)

# 5a. 'Stop when collapsed' (for threshold studies: the collapse verdict is
#     final) ends the reference case at the first step whose displacement
#     exceeds 0.05 H0.
column_run(collapse_stop column_collapse.prm
  --set "Stability/Stop when collapsed=true")
column_check(collapse_stop_at_verdict column_collapse_stop
  collapse_stop ${_col_out}/collapse_stop 0.05)

# 5b. With the default nonlinear settings (Picard with Anderson
#     acceleration) every step meets its tolerance: on the reference case
#     to t = 1 (level 4), serial and on 2 ranks, and at the reference
#     resolution until the flow has stopped (run 4).
column_check(serial_converged column_serial_t1 converged
  ${_col_out}/serial_t1)
column_check(mpi2_converged column_mpi2_t1 converged ${_col_out}/mpi2_t1)
column_check(cohesive_converged column_cohesive converged
  ${_col_out}/cohesive)

# 6. Checkpoint/restart on the reference case to t = 1 with a checkpoint
#    every 10 steps: killed (SIGKILL) after its second checkpoint and
#    resumed, the run ends with the runout of the uninterrupted run to 1e-8;
#    SIGTERM writes a checkpoint and exits with code 4, and the run resumed
#    from it also repeats the uninterrupted one to 1e-8. The direct solver
#    refactorises every matrix here ('Direct solver reuse = analysis'):
#    with the default, the kept factors precondition FGMRES, whose answer
#    then depends, within the solve's tolerance, on when the factors were
#    made, which a resumed run (no factors yet) cannot repeat bit for bit.
add_test(NAME fem.column.restart
  COMMAND ${SLUMP_PYTHON} ${_col_py} restart $<TARGET_FILE:slump-fem>
          ${_col_prm}/column_collapse.prm ${_col_out}/restart
          --set "Linear solver/Direct solver reuse=analysis"
          --set "Mesh refinement/Maximum level=4"
          --set "Output/Write fields=false"
          --set "Output/Write PNG=false"
          --set "Checkpoint/Interval=10"
          --set "Time stepping/End time=1")
set_tests_properties(fem.column.restart PROPERTIES LABELS validation
  TIMEOUT 600)

# 7. A checkpoint is resumed only by the input that wrote it, and only when
#    it is intact: at finest level 3, killed (SIGKILL) a few steps after a
#    checkpoint, the run is refused (exit 2) from a copy with a byte of its
#    mesh file flipped and from one with its record cut in half, and again
#    with l_c/H0 changed from 0.1 to 0.3 (the message names the entry with
#    both values); with that entry in Checkpoint/Allow changed entries it
#    resumes, and its series has every step once (the rows written after
#    the checkpoint by the killed run are gone).
add_test(NAME fem.column.resume_checks
  COMMAND ${SLUMP_PYTHON} ${_col_py} resume_checks $<TARGET_FILE:slump-fem>
          ${_col_prm}/column_collapse.prm ${_col_out}/resume_checks
          --set "Mesh refinement/Maximum level=3"
          --set "Mesh refinement/Minimum level=1"
          --set "Output/Write fields=false"
          --set "Output/Write PNG=false"
          --set "Checkpoint/Interval=5"
          --set "Time stepping/End time=1")
set_tests_properties(fem.column.resume_checks PROPERTIES LABELS validation
  TIMEOUT 600)

# 8. Bad input: a misspelt entry and an out-of-range value name the entry;
#    an entry of the column's old schema names its replacement.
add_test(NAME fem.column.bad_entry
  COMMAND ${SLUMP_PYTHON} ${PROJECT_SOURCE_DIR}/tests/expect_failure.py
          --code 2 "Column width"
          -- $<TARGET_FILE:slump-fem> ${CMAKE_CURRENT_SOURCE_DIR}/bad_column.prm)
add_test(NAME fem.column.removed_entry
  COMMAND ${SLUMP_PYTHON} ${PROJECT_SOURCE_DIR}/tests/expect_failure.py
          --code 2
          "old_schema.prm:5: Rheology/Cohesive length over H0: this entry was removed.*Material model/mu\\(I\\)/Cohesive length over H0"
          -- $<TARGET_FILE:slump-fem> ${CMAKE_CURRENT_SOURCE_DIR}/old_schema.prm)
set_tests_properties(fem.column.bad_entry fem.column.removed_entry
  PROPERTIES LABELS validation)
