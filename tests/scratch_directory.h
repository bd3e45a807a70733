#pragma once

// The scratch directory of one test: a directory of its own in the
// system's temporary directory (GoogleTest's TempDir()), named after the
// test and the process, created empty and removed with its contents at the
// end of the test. Two test runs at the same time (two builds on one
// machine, two ctest runs, a test and its MPI variant) therefore never write
// or read each other's files, as they did through one fixed file name.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace slump_test
{
  class ScratchDirectory
  {
  public:
    /// The directory <TempDir>/slump_<suite>.<test>_<id>. @p id: the
    /// process id by default. The @p owner creates the directory afresh and
    /// removes it at the end; the ranks of an MPI test pass the id of rank 0
    /// so that they name one directory, which rank 0 owns (the others wait
    /// for it to be created and, at the end, for all to be done with it).
    explicit ScratchDirectory(const long id    = ::getpid(),
                              const bool owner = true)
        : owner(owner)
    {
      const auto *test
        = ::testing::UnitTest::GetInstance()->current_test_info();
      std::string name = "slump_";
      name += test ? std::string(test->test_suite_name()) + "." + test->name()
                   : std::string("outside_a_test");
      for (char &c : name)
        if (c == '/')
          c = '_'; // parameterised tests are named Suite/Test/index
      directory = std::filesystem::path(::testing::TempDir())
                  / (name + "_" + std::to_string(id));
      if (!owner)
        return;
      std::error_code error;
      std::filesystem::remove_all(directory, error); // of an earlier process
      std::filesystem::create_directories(directory, error);
      if (!std::filesystem::is_directory(directory))
        throw std::runtime_error("cannot create the scratch directory '"
                                 + directory.string() + "'");
    }

    ScratchDirectory(const ScratchDirectory &)            = delete;
    ScratchDirectory &operator=(const ScratchDirectory &) = delete;

    ~ScratchDirectory()
    {
      std::error_code error; // nothing to do if it is already gone
      if (owner)
        std::filesystem::remove_all(directory, error);
    }

    /// The directory itself.
    std::string path() const
    {
      return directory.string();
    }

    /// The path of @p name in the directory (not created).
    std::string path(const std::string &name) const
    {
      return (directory / name).string();
    }

  private:
    std::filesystem::path directory;
    bool                  owner;
  };
} // namespace slump_test
