// Output sets are all-old or all-new: after a failure or a kill at any step
// of writing, the output directory holds the previous complete set or the
// new complete set, never a mix; a second writer is refused; nothing
// follows a planted symlink; stale temporaries are cleaned.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/sha256.h"
#include "io/output_set.h"
#include "test_support.h"

namespace incal {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = test::ReadFile(e.path().string());
  return out;
}

TEST(OutputSet, ReplacesTheDirectoryAsAWholeAndRefusesForeignFiles) {
  test::TempDir dir("set");
  const std::string out = dir / "out";
  const std::string first = WriteOutputSet(out, {{"a.txt", "one"}, {"b.txt", "two"}}, {"a.txt", "b.txt"});
  std::string why;
  EXPECT_TRUE(VerifyOutputSet(out, &why)) << why;
  EXPECT_EQ(first, Sha256Hex(test::ReadFile(out + "/" + kManifestName)));  // the set's identity, as written
  for (Durability d : {Durability::kSyncEach, Durability::kDeferred}) {
    const std::string again = WriteOutputSet(out, {{"a.txt", "one"}, {"b.txt", "two"}}, {"a.txt", "b.txt"}, d);
    EXPECT_EQ(again, first);
  }
  WriteOutputSet(out, {{"a.txt", "three"}}, {"a.txt", "b.txt"});
  const auto c = Contents(out);
  EXPECT_EQ(c.size(), 2u);  // a.txt and the manifest: b.txt of the old set is gone
  EXPECT_EQ(c.at("a.txt"), "three");
  test::WriteFile(out + "/a.txt", "tampered");
  EXPECT_FALSE(VerifyOutputSet(out, &why));
  EXPECT_NE(why.find("a.txt"), std::string::npos) << why;
  test::WriteFile(out + "/notes.txt", "mine");
  try {
    WriteOutputSet(out, {{"a.txt", "four"}}, {"a.txt"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitOutput);
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::ReadFile(out + "/notes.txt"), "mine");
}

// A case folder with a simulated stand, an old complete output set from one
// config, and the new set another config writes (to compare against).
class OutputSetFaults : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<test::TempDir>("faults");
    fs::create_directories(dir_->path() / "data");
    test::WriteFile(*dir_ / "sim.yaml", "output: {dir: data, file: stand.csv}\nseed: 5\n"
                                        "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                                        "model: {plugin: linear21}\n");
    ASSERT_EQ(Run("simulate sim.yaml").exit_code, 0);
    test::WriteFile(*dir_ / "fit.yaml", "dataset: {path: data/stand.csv}\n"
                                        "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                                        "model: {plugin: linear21}\nevaluation: {holdout: {every: 5}}\n");
    ASSERT_EQ(Run("fit fit.yaml --quiet --out new-ref").exit_code, 0);
  }
  test::CommandResult Run(const std::string& args, const std::string& env = "") const {
    return test::RunIncal(args, dir_->path().string(), env);
  }
  // out/ holds a complete set of the holdout-free fit: the "old" set.
  std::map<std::string, std::string> WriteOldSet() const {
    fs::remove_all(dir_->path() / "out");
    EXPECT_EQ(Run("fit fit.yaml --quiet --out out --set evaluation.holdout=none").exit_code, 0);
    return Contents(dir_->path() / "out");
  }
  // The property: out/ is the old set exactly, or a complete new set.
  void ExpectOldOrNew(const std::map<std::string, std::string>& old, const std::string& label) const {
    const auto now = Contents(dir_->path() / "out");
    if (now == old) return;
    std::string why;
    ASSERT_TRUE(VerifyOutputSet((dir_->path() / "out").string(), &why)) << label << ": a mixed set: " << why;
    const auto ref = Contents(dir_->path() / "new-ref");
    EXPECT_EQ(now.at("coefficients.yaml"), ref.at("coefficients.yaml")) << label;
    EXPECT_EQ(now.at("stations.csv"), ref.at("stations.csv")) << label;
  }
  std::unique_ptr<test::TempDir> dir_;
};

TEST_F(OutputSetFaults, EveryFailureOrKillLeavesTheOldOrTheNewCompleteSet) {
  // Calls of each operation while writing a fit's set: 4 files (open,
  // write), 4 file + 2 directory fsyncs, 1 rename, 2 mkdir points.
  const std::map<std::string, int> calls = {{"open", 4}, {"write", 4}, {"fsync", 6}, {"rename", 1}, {"mkdir", 2}};
  int failures_seen = 0, kills_seen = 0;
  for (const auto& [op, count] : calls)
    for (int n = 1; n <= count; ++n)
      for (const char* action : {"fail", "kill"}) {
        const auto old = WriteOldSet();
        const std::string label = op + ":" + std::to_string(n) + ":" + action;
        const test::CommandResult r = Run("fit fit.yaml --quiet --out out", "INCAL_FAULT_INJECT=" + label);
        if (std::string(action) == "fail") {
          EXPECT_EQ(r.exit_code, kExitOutput) << label << "\n" << r.output;
          EXPECT_NE(r.output.find("Input/output error"), std::string::npos) << label << "\n" << r.output;
          ++failures_seen;
        } else {
          // Killed by SIGKILL: the shell running it reports 128 + 9.
          EXPECT_TRUE(r.exit_code == 128 + SIGKILL || r.exit_code == -1)
              << label << ": the process should have been killed (exit " << r.exit_code << ")\n" << r.output;
          ++kills_seen;
        }
        ExpectOldOrNew(old, label);
        // The next run cleans up what the failed one left, and succeeds.
        ASSERT_EQ(Run("fit fit.yaml --quiet --out out").exit_code, 0) << label;
        for (const auto& e : fs::directory_iterator(dir_->path()))
          EXPECT_EQ(e.path().filename().string().find(".incal-new-"), std::string::npos)
              << label << ": stale " << e.path();
      }
  EXPECT_EQ(failures_seen, 17);
  EXPECT_EQ(kills_seen, 17);
}

TEST_F(OutputSetFaults, ASecondWriterIsRefusedWhileTheFirstHoldsTheLock) {
  const auto old = WriteOldSet();
  const std::string lock = (dir_->path() / ".out.incal-lock").string();
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const test::CommandResult r = Run("fit fit.yaml --quiet --out out");
  ::close(fd);
  EXPECT_EQ(r.exit_code, kExitOutput) << r.output;
  EXPECT_NE(r.output.find("another incal is writing"), std::string::npos) << r.output;
  EXPECT_EQ(Contents(dir_->path() / "out"), old);
}

TEST_F(OutputSetFaults, ConcurrentWritersEndWithOneCompleteSet) {
  for (int round = 0; round < 3; ++round) {
    fs::remove_all(dir_->path() / "out");
    const std::string incal = "'" INCAL_CLI_PATH "' fit fit.yaml --quiet --out out";
    test::WriteFile(*dir_ / "race.sh", "cd '" + dir_->path().string() + "'\n" + incal + " > a.log 2>&1 &\n" + incal +
                                           " > b.log 2>&1 &\nwait\n");
    ASSERT_EQ(std::system(("sh '" + (*dir_ / "race.sh") + "'").c_str()), 0);
    std::string why;
    EXPECT_TRUE(VerifyOutputSet((dir_->path() / "out").string(), &why)) << why;
    for (const char* log : {"a.log", "b.log"}) {
      const std::string text = test::ReadFile(*dir_ / log);
      // Each either wrote its set (quietly) or was refused cleanly.
      EXPECT_TRUE(text.empty() || text.find("another incal is writing") != std::string::npos) << text;
    }
  }
}

TEST_F(OutputSetFaults, APlantedSymlinkIsNeverFollowed) {
  const std::string victim = *dir_ / "victim.txt";
  test::WriteFile(victim, "precious");
  fs::create_symlink(victim, dir_->path() / ".out.incal-lock");
  const test::CommandResult r = Run("fit fit.yaml --quiet --out out");
  EXPECT_EQ(r.exit_code, kExitOutput) << r.output;
  EXPECT_EQ(test::ReadFile(victim), "precious");
  fs::remove(dir_->path() / ".out.incal-lock");
  // An output directory that is a symlink is refused too.
  fs::create_directories(dir_->path() / "elsewhere");
  fs::create_directory_symlink(dir_->path() / "elsewhere", dir_->path() / "linked");
  EXPECT_EQ(Run("fit fit.yaml --quiet --out linked").exit_code, kExitOutput);
  EXPECT_TRUE(fs::is_empty(dir_->path() / "elsewhere"));
}

}  // namespace
}  // namespace incal
