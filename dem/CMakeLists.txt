# dem: the contact-dynamics (Moreau-Jean, NSGS) library for 2-D rigid disks
# and walls, and the thin executable slump-dem.
add_library(slump_dem
  source/bond_model.cc
  source/cases.cc
  source/checkpoint.cc
  source/column_experiment.cc
  source/column_run.cc
  source/contact_graph.cc
  source/contact_law.cc
  source/contact_set.cc
  source/disks.cc
  source/measures.cc
  source/nsgs.cc
  source/nsgs_kernels.cc
  source/nsgs_scalar.cc
  source/nsgs_team.cc
  source/preparation_store.cc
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
# METIS (deal.II's, Debian's libmetis-dev) for the METIS partition of the
# contact graph (Solver/Partition).
find_path(SLUMP_METIS_INCLUDE_DIR metis.h HINTS ${DEAL_II_METIS_INCLUDE_DIRS})
find_library(SLUMP_METIS_LIBRARY metis HINTS ${DEAL_II_METIS_LIBRARIES})
if(NOT SLUMP_METIS_INCLUDE_DIR OR NOT SLUMP_METIS_LIBRARY)
  message(FATAL_ERROR "slump-dem needs METIS (on Debian 12: apt-get install "
    "libmetis-dev, or run scripts/setup.sh)")
endif()
target_include_directories(slump_dem PRIVATE ${SLUMP_METIS_INCLUDE_DIR})
target_link_libraries(slump_dem slump_common Threads::Threads
  ${SLUMP_METIS_LIBRARY})
slump_setup_target(slump_dem)
# The NSGS kernels (nsgs_kernels.h): the scalar one for any processor, and
# where the compiler can target them an AVX2 and an AVX-512 kernel, each in
# its own translation unit with its own instruction set (the rest of the
# build stays portable: no -march=native), chosen at run time. Every kernel
# is compiled without contraction into fused multiply-adds, so that the
# three give the same bits.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-ffp-contract=off SLUMP_HAVE_FP_CONTRACT_OFF)
if(SLUMP_HAVE_FP_CONTRACT_OFF)
  set(SLUMP_NO_CONTRACTION -ffp-contract=off)
endif()
set_source_files_properties(source/nsgs_scalar.cc PROPERTIES
  COMPILE_OPTIONS "${SLUMP_NO_CONTRACTION}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag(-mavx2 SLUMP_HAVE_MAVX2)
  check_cxx_compiler_flag(-mavx512f SLUMP_HAVE_MAVX512F)
endif()
if(SLUMP_HAVE_MAVX2)
  target_sources(slump_dem PRIVATE source/nsgs_avx2.cc)
  set_source_files_properties(source/nsgs_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2;${SLUMP_NO_CONTRACTION}")
  set_property(SOURCE source/nsgs_kernels.cc APPEND PROPERTY
    COMPILE_DEFINITIONS SLUMP_DEM_AVX2_KERNEL)
endif()
if(SLUMP_HAVE_MAVX512F)
  target_sources(slump_dem PRIVATE source/nsgs_avx512.cc)
  # GCC 12's AVX-512 headers pass _mm512_undefined_*() vectors as the
  # pass-through operand of the masked builtins behind unmasked intrinsics
  # (extracts, permutes, min/max); once inlined, -Wuninitialized and
  # -Wmaybe-uninitialized report these deliberately undefined values (a
  # false positive: with a full mask the pass-through is never read), so
  # they are switched off for this one file.
  set(avx512_options -mavx512f ${SLUMP_NO_CONTRACTION})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND avx512_options -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
  set_source_files_properties(source/nsgs_avx512.cc PROPERTIES
    COMPILE_OPTIONS "${avx512_options}")
  set_property(SOURCE source/nsgs_kernels.cc APPEND PROPERTY
    COMPILE_DEFINITIONS SLUMP_DEM_AVX512_KERNEL)
endif()

add_executable(slump-dem apps/slump_dem.cc)
target_link_libraries(slump-dem slump_dem)
slump_setup_target(slump-dem)
install(TARGETS slump-dem RUNTIME DESTINATION bin)

# Benchmark, built with the project but not run by ctest:
# build-dir/dem/benchmark_dem_nsgs [N_DISKS] [SETTLE_TIME_S] [STEPS]
add_executable(benchmark_dem_nsgs ${CMAKE_SOURCE_DIR}/benchmarks/dem_nsgs.cc)
target_link_libraries(benchmark_dem_nsgs slump_dem)
slump_setup_target(benchmark_dem_nsgs)
