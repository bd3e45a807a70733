// Unit tests of the shared run I/O: summary.json, CSV, output directories,
// command-line and parameter-file errors.

#include <slump/common/application.h>
#include <slump/common/external_script.h>
#include <slump/common/run_io.h>
#include <slump/common/summary_json.h>

#include <gtest/gtest.h>

#include "scratch_directory.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace
{
  std::string read(const std::string &path)
  {
    std::ifstream     in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

TEST(RunIO, SummaryJson)
{
  slump::Summary s;
  s.set("case", "column \"A\"");
  s.set("stable", false);
  s.set("n_steps", 42);
  s.set("t_end", 5.);
  s.set("rupture_angle_deg", std::optional<double>());
  s.set("bad", std::nan(""));
  s.set("n_steps", 43); // replaces, keeps position
  EXPECT_EQ(s.to_json(),
            "{\n  \"case\": \"column \\\"A\\\"\",\n  \"stable\": "
            "false,\n  \"n_steps\": 43,\n  \"t_end\": 5,\n  "
            "\"rupture_angle_deg\": null,\n  \"bad\": null\n}\n");
  const slump_test::ScratchDirectory scratch;
  const auto                         dir = scratch.path("json");
  slump::prepare_output_directory(dir);
  s.write(dir + "/summary.json");
  EXPECT_EQ(read(dir + "/summary.json"), s.to_json());
  EXPECT_FALSE(fs::exists(dir + "/summary.json.tmp"));
}

TEST(RunIO, CsvHeaderRowsAndAppend)
{
  const slump_test::ScratchDirectory scratch;
  const auto                         dir = scratch.path("csv");
  slump::prepare_output_directory(dir + "/nested/deeper");
  const auto path = dir + "/nested/deeper/series.csv";
  {
    slump::CsvWriter csv(path, {"time", "runout"});
    csv.write_row({0., 2.});
    EXPECT_THROW(csv.write_row({1.}), std::logic_error);
  }
  {
    slump::CsvWriter csv(path, {"time", "runout"}, /*append=*/true);
    csv.write_row({0.5, 2.25});
  }
  EXPECT_EQ(read(path), "time,runout\n0,2\n0.5,2.25\n");
}

TEST(RunIO, OutputDirectoryErrors)
{
  const slump_test::ScratchDirectory scratch;
  const auto                         dir = scratch.path("file");
  slump::prepare_output_directory(dir);
  std::ofstream(dir + "/plain") << "x";
  EXPECT_THROW(slump::prepare_output_directory(dir + "/plain"),
               std::runtime_error);
  EXPECT_THROW(slump::prepare_output_directory(""), std::runtime_error);
}

TEST(RunIO, ParameterFileErrorsNameFileLineAndEntry)
{
  const slump_test::ScratchDirectory scratch;
  const auto                         dir = scratch.path("prm");
  slump::prepare_output_directory(dir);
  const auto file = dir + "/bad.prm";
  std::ofstream(file) << "# comment\nset Known = 1\nset Unknown = 2\n";
  dealii::ParameterHandler prm;
  prm.declare_entry("Known", "0", dealii::Patterns::Double(0.), "doc");
  try
  {
    slump::parse_parameter_file(prm, file);
    FAIL() << "an undeclared entry was accepted";
  }
  catch (const slump::BadInput &e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.prm:3"), std::string::npos) << m;
    EXPECT_NE(m.find("Unknown"), std::string::npos) << m;
  }
  std::ofstream(file) << "set Known = -3\n";
  EXPECT_THROW(slump::parse_parameter_file(prm, file), slump::BadInput);
  EXPECT_THROW(slump::parse_parameter_file(prm, dir + "/missing.prm"),
               slump::BadInput);
}

TEST(RunIO, EntriesSetInTheFileAreLocatedForLaterErrors)
{
  // A value rejected after parsing (by parse_parameters or a solver) is
  // reported with the file and line of its `set`, through an include.
  const slump_test::ScratchDirectory scratch;
  const auto                         dir = scratch.path("prm_locations");
  slump::prepare_output_directory(dir);
  std::ofstream(dir + "/base.prm")
    << "subsection Output\n  set Directory = out\nend\n";
  std::ofstream(dir + "/case.prm")
    << "include " << dir << "/base.prm\n# a comment\n"
    << "subsection Mesh refinement\n  subsection Band\n"
    << "    set Width = \\\n      3\n  end\nend\n"
    << "subsection Output\n  set Directory =\nend\n";
  dealii::ParameterHandler prm;
  prm.enter_subsection("Output");
  prm.declare_entry("Directory", "x", dealii::Patterns::Anything(), "doc");
  prm.leave_subsection();
  prm.enter_subsection("Mesh refinement");
  prm.enter_subsection("Band");
  prm.declare_entry("Width", "1", dealii::Patterns::Double(0.), "doc");
  prm.declare_entry("Unset", "1", dealii::Patterns::Double(0.), "doc");
  prm.leave_subsection();
  prm.leave_subsection();
  slump::parse_parameter_file(prm, dir + "/case.prm");
  // The last set wins (line 10 of case.prm, not line 2 of base.prm); the
  // continued line is located at its first line.
  EXPECT_EQ(slump::entry_location("Output/Directory"), dir + "/case.prm:10");
  EXPECT_EQ(slump::entry_location("Mesh refinement/Band/Width"),
            dir + "/case.prm:5");
  EXPECT_EQ(slump::entry_location("Mesh refinement/Band/Unset"), "");
  EXPECT_EQ(slump::locate_entry_message("Output/Directory: must not be empty"),
            dir + "/case.prm:10: Output/Directory: must not be empty");
  EXPECT_EQ(slump::locate_entry_message("Output/Directory = 'x': not writable"),
            dir + "/case.prm:10: Output/Directory = 'x': not writable");
  // Not an entry path, or an entry that kept its default: unchanged.
  EXPECT_EQ(slump::locate_entry_message("Output/Directoryx: y"),
            "Output/Directoryx: y");
  EXPECT_EQ(slump::locate_entry_message("Mesh refinement/Band/Unset: y"),
            "Mesh refinement/Band/Unset: y");
}

TEST(RunIO, CommandLine)
{
  const char *argv[]
    = {"prog", "--mu_s=0.3", "--table", "case.prm", "--bond", "50"};
  const auto cl = slump::CommandLine::parse(6,
                                            const_cast<char **>(argv),
                                            {"mu_s", "bond"},
                                            {"table"});
  EXPECT_EQ(cl.parameter_file, "case.prm");
  EXPECT_EQ(cl.options.at("mu_s"), "0.3");
  EXPECT_EQ(cl.options.at("bond"), "50");
  EXPECT_TRUE(cl.has_flag("table"));
  const char *bad[] = {"prog", "--nonsense"};
  EXPECT_THROW(slump::CommandLine::parse(2, const_cast<char **>(bad), {}, {}),
               slump::BadInput);
  EXPECT_EQ(slump::run_program("p",
                               []() -> int { throw slump::BadInput("x"); }),
            slump::exit_bad_input);
  EXPECT_EQ(slump::run_program("p",
                               []() -> int { throw slump::RunFailure("x"); }),
            slump::exit_failure);
}

TEST(RunIO, ScriptsRunWithoutAShell)
{
  // A user's path with shell syntax in it reaches the program as one
  // argument: nothing is executed by a shell.
  const slump_test::ScratchDirectory scratch;
  const auto                         dir    = scratch.path("no_shell");
  const std::string                  marker = dir + "/injected";
  slump::prepare_output_directory(dir);
  EXPECT_EQ(slump::run_without_shell({"/bin/echo", "out;touch " + marker}), 0);
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_EQ(slump::run_without_shell({"/bin/sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(slump::run_without_shell({dir + "/no_such_program"}), -1);
}
