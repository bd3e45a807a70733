#pragma once

// MPI (and p4est) start-up for the GoogleTest executables of the level-set
// tests, which link GTest::gtest_main: a global test environment owns the
// deal.II MPI_InitFinalize object (one TBB thread per rank).

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <memory>

namespace slump_test
{
  class MPIEnvironment : public ::testing::Environment
  {
  public:
    void SetUp() override
    {
      static int   argc        = 1;
      static char  name[]      = "slump_level_set_test";
      static char *arguments[] = {name, nullptr};
      char       **argv        = arguments;
      mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc,
                                                                       argv,
                                                                       1);
    }

    void TearDown() override
    {
      mpi.reset();
    }

  private:
    std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  };

  // Registered before main() runs RUN_ALL_TESTS().
  inline ::testing::Environment *const mpi_environment
    = ::testing::AddGlobalTestEnvironment(new MPIEnvironment);
} // namespace slump_test
