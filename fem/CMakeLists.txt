# fem: the continuum solver, one library slump_fem and the thin executable
# slump-fem. The library holds
#   - the flow solver core: incompressible Navier-Stokes with the
#     regularised cohesive mu(I) rheology on Taylor-Hood Q2-Q1 (deal.II with
#     p4est and Trilinos), its boundary conditions, material models, time
#     discretisation, nonlinear and linear solvers, output;
#   - the level set and the interface-following mesh of two-phase runs;
#   - the driver (ContinuumProblem) and its cases (ContinuumCase plugins:
#     single phase, column collapse, registered in case_registry.cc) with
#     the column's material, measurements and stability verdict.
#
# Templates are instantiated for dim = 2 and 3 at the end of each source
# file (the column for 2-D); every source file is one concern, so a change
# recompiles little.
add_library(slump_fem
  source/boundary_conditions.cc
  source/case_registry.cc
  source/column_case.cc
  source/column_measurements.cc
  source/column_parameters.cc
  source/column_two_phase_material.cc
  source/connected_front.cc
  source/continuum_checkpoint.cc
  source/continuum_problem.cc
  source/continuum_problem_output.cc
  source/direct_solver.cc
  source/equations.cc
  source/geometry.cc
  source/interface_refinement.cc
  source/level_set.cc
  source/linear_solver.cc
  source/material_model.cc
  source/navier_stokes_assembly.cc
  source/navier_stokes_cell_data.cc
  source/navier_stokes_nonlinear.cc
  source/primal_dual_stress.cc
  source/navier_stokes_setup.cc
  source/nonlinear_solver_parameters.cc
  source/output.cc
  source/phase_indicator.cc
  source/rupture_line.cc
  source/single_phase_case.cc
  source/time_stepping.cc
)
target_include_directories(slump_fem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(slump_fem slump_common Eigen3::Eigen)
slump_setup_target(slump_fem)

add_executable(slump-fem apps/slump_fem.cc)
target_link_libraries(slump-fem slump_fem)
slump_setup_target(slump-fem)
install(TARGETS slump-fem RUNTIME DESTINATION bin)
