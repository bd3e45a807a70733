# dem: the contact-dynamics (Moreau-Jean, NSGS) library for 2-D rigid disks
# and walls, and the thin executable slump-dem.
add_library(slump_dem
  source/bond_model.cc
  source/checkpoint.cc
  source/column_experiment.cc
  source/contact_graph.cc
  source/contact_law.cc
  source/disks.cc
  source/measures.cc
  source/nsgs.cc
  source/nsgs_simd.cc
  source/rain_box.cc
  source/run_parameters.cc
  source/runner.cc
  source/simulation.cc
  source/system.cc
  source/vtu_output.cc
  source/wall.cc
)
target_include_directories(slump_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(slump_dem slump_common Threads::Threads)
slump_setup_target(slump_dem)
# GCC 12's AVX-512 headers pass _mm512_undefined_*() vectors as the
# pass-through operand of the masked builtins behind unmasked intrinsics
# (gathers, extracts, permutes, min/max); once inlined, -Wuninitialized and
# -Wmaybe-uninitialized report these deliberately undefined values (a false
# positive: with a full mask the pass-through is never read). A pragma after
# <immintrin.h> does not reach diagnostics located in the header, so the two
# warnings are switched off for this one file only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(source/nsgs_simd.cc PROPERTIES
    COMPILE_OPTIONS "-Wno-uninitialized;-Wno-maybe-uninitialized")
endif()

add_executable(slump-dem apps/slump_dem.cc)
target_link_libraries(slump-dem slump_dem)
# Column/PNG runs this script when Column/Plot script is empty.
target_compile_definitions(slump-dem PRIVATE
  SLUMP_DEM_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/scripts/plot_dem_column.py")
slump_setup_target(slump-dem)

# Benchmark (issue 4), built with the project but not run by ctest:
# build-dir/dem/benchmark_dem_nsgs [N_DISKS] [SETTLE_TIME_S] [STEPS]
add_executable(benchmark_dem_nsgs ${CMAKE_SOURCE_DIR}/benchmarks/dem_nsgs.cc)
target_link_libraries(benchmark_dem_nsgs slump_dem)
slump_setup_target(benchmark_dem_nsgs)
