# slump: slumping of cohesive granular columns, continuum (deal.II) and
# discrete (contact dynamics) models with a common stability theory.
cmake_minimum_required(VERSION 3.13)

# deal.II must be found before project() so that it can set the compiler
# and the default build type.
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT deal.II_FOUND)
  message(FATAL_ERROR
    "slump needs deal.II >= 9.4 (on Debian 12: apt-get install libdeal.ii-dev, "
    "or run scripts/setup.sh). Pass -DDEAL_II_DIR=... for another install.")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(slump VERSION 0.1.0 LANGUAGES CXX)

foreach(feature TRILINOS P4EST METIS MPI)
  if(NOT DEAL_II_WITH_${feature})
    message(FATAL_ERROR
      "deal.II at ${DEAL_II_PATH} was configured without ${feature}; slump "
      "needs deal.II with Trilinos, p4est, METIS and MPI.")
  endif()
endforeach()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
# Plots and check scripts use Debian's python3 (python3-matplotlib).
set(SLUMP_PYTHON /usr/bin/python3 CACHE FILEPATH "python3 with matplotlib")

option(SLUMP_BUILD_FEM "Build the continuum (finite-element) solver" ON)
option(SLUMP_BUILD_DEM "Build the discrete (contact-dynamics) solver" ON)
option(SLUMP_BUILD_TESTS "Build the ctest suite" ON)

# Warnings on for the project's own code (deal.II's flags come from
# deal_ii_setup_target).
set(SLUMP_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# Attach deal.II, warnings and the include tree to a slump target.
function(slump_setup_target target)
  deal_ii_setup_target(${target})
  target_compile_options(${target} PRIVATE ${SLUMP_WARNINGS})
endfunction()

# The plot scripts the executables run at the end of a run (Output/Write
# PNG, Column/PNG) sit beside them: share/slump/ of the build tree and of the
# install tree (found from the executable's own path, common/
# external_script.h).
foreach(script plot_column.py plot_dem_column.py)
  configure_file(${CMAKE_SOURCE_DIR}/scripts/${script}
    ${CMAKE_BINARY_DIR}/share/slump/${script} COPYONLY)
  install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/${script}
    DESTINATION share/slump)
endforeach()

enable_testing()
include(GoogleTest)

add_subdirectory(common)
if(SLUMP_BUILD_DEM AND EXISTS ${CMAKE_SOURCE_DIR}/dem/CMakeLists.txt)
  add_subdirectory(dem)
endif()
if(SLUMP_BUILD_FEM AND EXISTS ${CMAKE_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
if(SLUMP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
