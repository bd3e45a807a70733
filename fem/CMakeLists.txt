# fem: the continuum solver core (incompressible Navier-Stokes with the
# regularised cohesive mu(I) rheology on Taylor-Hood Q2-Q1, deal.II with
# p4est and Trilinos). Library slump_fem + the thin executable slump-fem.
#
# Templates are instantiated for dim = 2 and 3 at the end of each source
# file; every source file is one concern, so a change recompiles little.
add_library(slump_fem
  source/boundary_conditions.cc
  source/equations.cc
  source/geometry.cc
  source/direct_solver.cc
  source/linear_solver.cc
  source/material_model.cc
  source/navier_stokes_assembly.cc
  source/navier_stokes_cell_data.cc
  source/navier_stokes_nonlinear.cc
  source/navier_stokes_setup.cc
  source/nonlinear_solver_parameters.cc
  source/output.cc
  source/simulation.cc
  source/time_stepping.cc
)
target_include_directories(slump_fem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(slump_fem slump_common)
slump_setup_target(slump_fem)

add_executable(slump-fem apps/slump_fem.cc)
target_link_libraries(slump-fem slump_fem)
slump_setup_target(slump-fem)
include(${CMAKE_CURRENT_SOURCE_DIR}/level_set.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/column.cmake)
