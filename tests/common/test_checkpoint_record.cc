// Unit tests of the run machinery that decides whether a saved state may be
// resumed: the checkpoint record (typed fields, format version, checksum),
// the fingerprint of the input and the resume policy, and the truncation of
// the series of a resumed run.

#include <slump/common/checkpoint_record.h>
#include <slump/common/errors.h>
#include <slump/common/fingerprint.h>
#include <slump/common/run_io.h>

#include <gtest/gtest.h>

#include "scratch_directory.h"

#include <fstream>
#include <sstream>

namespace
{
  slump::CheckpointRecord example()
  {
    slump::CheckpointRecord r("SLUMPTST", 3);
    r.fingerprint.add("Column/Column height", 1.);
    r.fingerprint.add("Time stepping/End time", "5");
    r.set("time", 0.1 + 0.2);
    r.set("step", std::uint64_t(123456789012345ULL));
    r.set("history", std::vector<double>{1., -2.5, 1e-300});
    r.set_bytes("blob", std::string("a\0b", 3));
    return r;
  }

  // The message of the BadInput thrown by f (fails the test when f throws
  // nothing or something else).
  template <typename F> std::string bad_input(F &&f)
  {
    try
    {
      f();
    }
    catch (const slump::BadInput &e)
    {
      return e.what();
    }
    ADD_FAILURE() << "no BadInput thrown";
    return "";
  }
} // namespace

TEST(CheckpointRecord, FieldsRoundTripExactly)
{
  const auto bytes = example().to_bytes();
  const auto r
    = slump::CheckpointRecord::from_bytes(bytes, "memory", "SLUMPTST", 3);
  EXPECT_EQ(r.real("time"), 0.1 + 0.2); // bit for bit
  EXPECT_EQ(r.count("step"), 123456789012345ULL);
  EXPECT_EQ(r.reals("history"), (std::vector<double>{1., -2.5, 1e-300}));
  EXPECT_EQ(r.bytes("blob"), std::string("a\0b", 3));
  EXPECT_EQ(r.fingerprint.to_text(),
            "Column/Column height = 1\nTime stepping/End time = 5\n");
  EXPECT_NE(bad_input([&]() { r.real("missing"); }).find("'missing'"),
            std::string::npos);
  EXPECT_NE(bad_input([&]() { r.count("time"); }).find("is a number"),
            std::string::npos);
}

TEST(CheckpointRecord, EveryFlippedByteAndTruncationIsRefused)
{
  // No corrupted copy may be accepted: each byte of the record flipped in
  // turn, and the record cut at every length, gives BadInput (exit code 2)
  // naming the source, never a wrong state or another exception.
  const auto bytes = example().to_bytes();
  for (std::size_t k = 0; k < bytes.size(); ++k)
  {
    std::string damaged = bytes;
    damaged[k] ^= char(0x5a);
    const auto message = bad_input(
      [&]() {
        slump::CheckpointRecord::from_bytes(damaged, "memory", "SLUMPTST", 3);
      });
    EXPECT_NE(message.find("checkpoint 'memory'"), std::string::npos)
      << "byte " << k << ": " << message;
  }
  for (std::size_t n = 0; n < bytes.size(); ++n)
    bad_input(
      [&]()
      {
        slump::CheckpointRecord::from_bytes(bytes.substr(0, n),
                                            "memory",
                                            "SLUMPTST",
                                            3);
      });
  EXPECT_NE(bad_input(
              [&]()
              {
                slump::CheckpointRecord::from_bytes(bytes.substr(0, 40),
                                                    "memory",
                                                    "SLUMPTST",
                                                    3);
              })
              .find("truncated"),
            std::string::npos);
  EXPECT_NE(
    bad_input(
      [&]()
      { slump::CheckpointRecord::from_bytes(bytes, "memory", "SLUMPTST", 4); })
      .find("format version 3"),
    std::string::npos);
  EXPECT_NE(
    bad_input(
      [&]()
      { slump::CheckpointRecord::from_bytes(bytes, "memory", "SLUMPDEM", 3); })
      .find("no SLUMPDEM header"),
    std::string::npos);
}

TEST(Fingerprint, OfParameterHandlerAndDifferences)
{
  dealii::ParameterHandler prm;
  prm.declare_entry("Case name", "a", dealii::Patterns::Anything());
  prm.enter_subsection("Column");
  prm.declare_entry("Column height", "1", dealii::Patterns::Double());
  prm.declare_entry("Gravity vector", "0, -1", dealii::Patterns::Anything());
  prm.leave_subsection();
  prm.enter_subsection("Output");
  prm.declare_entry("Directory", "out", dealii::Patterns::Anything());
  prm.leave_subsection();
  const std::vector<std::string> excluded = {"Case name", "Output/"};
  const auto                     saved = slump::Fingerprint::of(prm, excluded);
  EXPECT_EQ(saved.to_text(),
            "Column/Column height = 1\nColumn/Gravity vector = 0, -1\n");

  prm.set("Case name", "b");
  prm.enter_subsection("Output");
  prm.set("Directory", "elsewhere");
  prm.leave_subsection();
  prm.enter_subsection("Column");
  prm.set("Gravity vector", "0.0, -1.00"); // the same numbers
  EXPECT_TRUE(saved.differences(slump::Fingerprint::of(prm, excluded)).empty());
  prm.set("Column height", "1.5");
  prm.leave_subsection();
  const auto current = slump::Fingerprint::of(prm, excluded);
  const auto d       = saved.differences(current);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].path, "Column/Column height");
  EXPECT_EQ(d[0].saved, "1");
  EXPECT_EQ(d[0].current, "1.5");

  slump::ResumePolicy policy;
  const auto          message = bad_input(
    [&]() { policy.check(saved, current, "the checkpoint was written", "!"); });
  EXPECT_EQ(message,
            "the checkpoint was written with other parameters: "
            "Column/Column height = 1 there, 1.5 here. !");
  policy.allowed = {"Column height"};
  EXPECT_NO_THROW(policy.check(saved, current, "", ""));
  policy.allowed = {"height"}; // not a whole part of the path
  EXPECT_THROW(policy.check(saved, current, "", ""), slump::BadInput);
  policy.allowed = {"Column/Column height"};
  EXPECT_NO_THROW(policy.check(saved, current, "", ""));
}

TEST(RunIO, TruncateCsvToTheRestartPoint)
{
  const slump_test::ScratchDirectory scratch;
  const std::string                  path = scratch.path("steps.csv");
  // Rows after step 2, then a row cut by a kill.
  std::ofstream(path) << "step,time\n1,0.1\n2,0.2\n3,0.3\n2,0.2\n4,0.";
  slump::truncate_csv(path, "step", 2.);
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  EXPECT_EQ(s.str(), "step,time\n1,0.1\n2,0.2\n2,0.2\n");
  EXPECT_THROW(slump::truncate_csv(path, "cycle", 1.), std::runtime_error);
}
