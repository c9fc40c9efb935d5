// The --out rules (issue 19, docs/failures.md "The --out folder"): acc-attack replaces or writes
// into a folder only if it made it (the .acc-attack marker); anything else is refused up front
// with exit 2; a symlink is followed; path errors never abort. The real binary on real SUMO.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace accattack {
namespace {

namespace fs = std::filesystem;
using testing::PaperDir;
using testing::Q;
using testing::ReadText;
using testing::RunCli;
using testing::RunShell;
using testing::TempDir;
using testing::WriteText;

std::string RunArgs() { return "run " + Q(PaperDir() / "experiment.xml") + " --no-progress"; }

// The paper scenario copied into `dir` (as a user would: cp -r scenarios/paper p2).
fs::path CopyScenario(const fs::path& dir) {
  fs::copy(PaperDir(), dir, fs::copy_options::recursive);
  return dir;
}

void ExpectRefused(const testing::CommandResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
}

TEST(OutDir, RunNeverReplacesTheScenarioFolder) {
  TempDir dir("out-scenario");
  const fs::path p2 = CopyScenario(dir / "p2");
  const std::string before = ReadText(p2 / "experiment.xml");
  ExpectRefused(RunCli("run " + Q(p2 / "experiment.xml") + " --out " + Q(p2)),
                "holds the input " + (p2 / "experiment.xml").string());
  EXPECT_EQ(ReadText(p2 / "experiment.xml"), before);
  EXPECT_TRUE(fs::exists(p2 / "paper.net.xml"));
  EXPECT_TRUE(fs::exists(p2 / "attacks" / "case3.xml"));
  // --force does not change that.
  ExpectRefused(RunCli("run " + Q(p2 / "experiment.xml") + " --out " + Q(p2) + " --force"),
                "holds the input");
  EXPECT_TRUE(fs::exists(p2 / "paper.net.xml"));
}

TEST(OutDir, RunRefusesAFileAndAFolderItDidNotMake) {
  TempDir dir("out-foreign");
  WriteText(dir / "notes.txt", "mine");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "notes.txt")), "is a regular file");
  EXPECT_EQ(ReadText(dir / "notes.txt"), "mine");
  fs::create_directories(dir / "mine");
  WriteText(dir / "mine" / "thesis.tex", "years of work");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "mine")),
                "content acc-attack did not write (1 entry: thesis.tex)");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "mine") + " --force"), "thesis.tex");
  EXPECT_EQ(ReadText(dir / "mine" / "thesis.tex"), "years of work");
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
}

TEST(OutDir, EveryRunFolderHoldsTheMarkerAndARunReplacesOnlyItsOwnKind) {
  TempDir dir("out-marker");
  const auto first = RunCli(RunArgs() + " --out " + Q(dir / "run"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto marker = nlohmann::json::parse(ReadText(dir / "run" / ".acc-attack"));
  EXPECT_EQ(marker["tool"], "acc-attack");
  EXPECT_EQ(marker["kind"], "run");
  EXPECT_TRUE(marker["version"].is_string());
  // A folder acc-attack made is replaced as a whole (an empty one is fine too).
  WriteText(dir / "run" / "stale.txt", "old");
  const auto again = RunCli(RunArgs() + " --out " + Q(dir / "run"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(fs::exists(dir / "run" / "stale.txt"));
  fs::create_directories(dir / "empty");
  EXPECT_EQ(RunCli(RunArgs() + " --out " + Q(dir / "empty")).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "empty" / "summary.json"));
  // A folder of another kind is not a run's to replace.
  fs::create_directories(dir / "sweep");
  WriteText(dir / "sweep" / ".acc-attack", "{\"tool\": \"acc-attack\", \"kind\": \"sweep\"}\n");
  WriteText(dir / "sweep" / "results.csv", "run\n");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "sweep")),
                "holds a sweep folder of acc-attack (its .acc-attack marker says so), not a run folder");
  EXPECT_TRUE(fs::exists(dir / "sweep" / "results.csv"));
}

TEST(OutDir, AnOldRunFolderWithoutMarkerIsStillARunFolder) {
  TempDir dir("out-legacy");
  ASSERT_EQ(RunCli(RunArgs() + " --out " + Q(dir / "old")).exit_code, 0);
  fs::remove(dir / "old" / ".acc-attack");  // as acc-attack 0.1 before the marker wrote it
  const auto r = RunCli(RunArgs() + " --out " + Q(dir / "old"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "old" / ".acc-attack"));
  // A summary.json of someone else's tool does not make a folder ours.
  fs::create_directories(dir / "other");
  WriteText(dir / "other" / "summary.json", "{\"tool\": \"not-acc-attack\"}");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "other")), "did not write");
}

TEST(OutDir, ASymlinkIsFollowedNotReplaced) {
  TempDir dir("out-link");
  fs::create_directories(dir / "target");
  fs::create_directory_symlink(dir / "target", dir / "link");
  for (int i = 0; i < 2; ++i) {  // a fresh target, then a run folder behind the link
    const auto r = RunCli(RunArgs() + " --out " + Q(dir / "link"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::is_symlink(dir / "link"));
    EXPECT_TRUE(fs::exists(dir / "target" / "summary.json"));
    EXPECT_TRUE(fs::exists(dir / "target" / ".acc-attack"));
  }
  fs::create_directory_symlink(dir / "nowhere", dir / "dangling");
  ExpectRefused(RunCli(RunArgs() + " --out " + Q(dir / "dangling")), "which does not exist");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
}

// "a/../run" used to rename the old run away, then fail to find "a/.." (exit 3, two leftovers).
TEST(OutDir, APathWithDotDotIsReplacedByItsOwnName) {
  TempDir dir("out-dotdot");
  fs::create_directories(dir / "a");
  for (const char* out : {"a/../run", "a/../run", "./run/", "run/."}) {
    const auto r = RunCli(RunArgs() + " --out " + Q(dir / out));
    ASSERT_EQ(r.exit_code, 0) << out << "\n" << r.output;
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a", "run"}));
  EXPECT_TRUE(fs::exists(dir / "run" / "summary.json"));
}

// --out . used to run the whole simulation and then fail with "cannot replace .".
TEST(OutDir, TheCurrentFolderNeedsForceAndIsCheckedBeforeTheRun) {
  TempDir dir("out-cwd");
  fs::create_directories(dir / "here");
  const std::string cd = "cd " + Q(dir / "here") + " && '" + ACC_ATTACK_BINARY + "' ";
  ExpectRefused(RunShell(cd + RunArgs() + " --out ."), "is the current folder");
  const auto refused = RunShell(cd + RunArgs() + " --out .");
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_TRUE(fs::is_empty(dir / "here"));
  const auto forced = RunShell(cd + RunArgs() + " --out . --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(fs::exists(dir / "here" / "summary.json"));
}

TEST(OutDir, RootAndHomeAreRefusedEvenWithForce) {
  TempDir dir("out-home");
  fs::create_directories(dir / "home");
  const std::string home = "HOME=" + Q(dir / "home") + " '" + ACC_ATTACK_BINARY + "' ";
  ExpectRefused(RunShell(home + RunArgs() + " --out " + Q(dir / "home") + " --force"),
                "is the home folder");
  ExpectRefused(RunShell(home + RunArgs() + " --out " + Q(dir.path()) + " --force"),
                "holds the home folder");
  ExpectRefused(RunCli(RunArgs() + " --out / --force"), "is the root folder");
}

// Path errors are messages with exit 2, never std::filesystem_error aborts (exit 134).
TEST(OutDir, EmptyFileAndOverlongOutAreErrorsForEveryCommand) {
  TempDir dir("out-paths");
  ASSERT_EQ(RunCli(RunArgs() + " --out " + Q(dir / "run")).exit_code, 0);
  const fs::path study = testing::SourceDir() / "tests" / "study" / "data" / "grid.xml";
  WriteText(dir / "file", "keep");
  const std::string too_long = (dir / std::string(300, 'x')).string() + "/" + std::string(5000, 'y');
  const std::vector<std::string> commands = {
      RunArgs(),
      "sweep " + Q(study) + " --no-progress",
      "dataset " + Q(study) + " --no-progress",
      "optimize " + Q(study) + " --maximize asv_mps --global-evals 2 --local-evals 0 --no-confirm",
      "plot " + Q(dir / "run"),
      "reproduce " + Q(PaperDir()),
      "roc " + Q(dir / "run"),
  };
  for (const auto& c : commands) {
    SCOPED_TRACE(c);
    ExpectRefused(RunCli(c + " --out ''"), "--out is empty");
    ExpectRefused(RunCli(c + " --out " + Q(dir / "file")), "is a regular file");
    ExpectRefused(RunCli(c + " --out " + Q(too_long)), "characters long");
    ExpectRefused(RunCli(c + " --out " + Q(dir / "file" / "below")), "Not a directory");
  }
  EXPECT_EQ(ReadText(dir / "file"), "keep");
}

TEST(OutDir, WriteIntoCommandsRefuseForeignFoldersAndMarkTheirOwn) {
  TempDir dir("out-kinds");
  ASSERT_EQ(RunCli(RunArgs() + " --out " + Q(dir / "run")).exit_code, 0);
  const fs::path study = testing::SourceDir() / "tests" / "study" / "data" / "grid.xml";
  fs::create_directories(dir / "mine");
  WriteText(dir / "mine" / "data.csv", "1,2\n");
  ExpectRefused(RunCli("sweep " + Q(study) + " --no-progress --out " + Q(dir / "mine")), "data.csv");
  ExpectRefused(RunCli("plot " + Q(dir / "run") + " --out " + Q(dir / "mine")), "data.csv");
  ExpectRefused(RunCli("sweep " + Q(study) + " --no-progress --out " + Q(dir / "run")),
                "holds a run folder of acc-attack");
  EXPECT_FALSE(fs::exists(dir / "mine" / "runs.d"));
  EXPECT_FALSE(fs::exists(dir / "run" / "runs.d"));
  const auto sweep = RunCli("sweep " + Q(study) + " --no-progress --out " + Q(dir / "sweep"));
  ASSERT_EQ(sweep.exit_code, 0) << sweep.output;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir / "sweep" / ".acc-attack"))["kind"], "sweep");
  const auto resumed = RunCli("sweep " + Q(study) + " --no-progress --resume --out " + Q(dir / "sweep"));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto plot = RunCli("plot " + Q(dir / "run") + " --out " + Q(dir / "figures"));
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir / "figures" / ".acc-attack"))["kind"], "figures");
  EXPECT_EQ(RunCli("plot " + Q(dir / "run") + " --out " + Q(dir / "figures")).exit_code, 0);
}

}  // namespace
}  // namespace accattack
