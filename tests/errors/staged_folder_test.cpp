// StagedFolder (sim_host/results/staged_folder.hpp): a results folder replaced whole or not at
// all, on both swap paths (RENAME_EXCHANGE and rename-aside), a failed run kept beside the old
// result, and the folders it refuses to replace.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <fmt/format.h>

#include "sim_host/results/staged_folder.hpp"

namespace fs = std::filesystem;
using gw::sim::StagedFolder;

namespace {

class StagedFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / fmt::format("gw_staged_{}_{}", ::getpid(),
                                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static void put(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  static std::string get(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Every entry below `dir`, as relative paths.
  static std::set<std::string> tree(const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
    return out;
  }
  // An earlier 20-vehicle result.
  void old_result(const fs::path& dir) {
    put(dir / "summary.json", "{\"old\": true}");
    for (int k = 1; k <= 20; ++k) put(dir / "timeseries" / fmt::format("vehicle_{:02}.csv", k), "old");
  }

  fs::path root_;
};

TEST_F(StagedFolderTest, CommitIntoANewFolder) {
  const fs::path out = root_ / "results" / "run";
  StagedFolder f;
  ASSERT_EQ(f.open(out.string()), "");
  EXPECT_EQ(fs::path(f.path()).parent_path(), out.parent_path()) << "the staging folder is beside --out";
  EXPECT_FALSE(fs::exists(out)) << "nothing at --out before the commit";
  put(fs::path(f.path()) / "summary.json", "new");
  ASSERT_EQ(f.commit(), "");
  EXPECT_EQ(get(out / "summary.json"), "new");
  EXPECT_EQ(tree(root_ / "results"), (std::set<std::string>{"run", "run/summary.json"}));
}

TEST_F(StagedFolderTest, CommitReplacesTheOldResultWholeOnBothSwapPaths) {
  for (const bool exchange : {true, false}) {
    const fs::path out = root_ / (exchange ? "x" : "a");
    old_result(out);
    StagedFolder f;
    ASSERT_EQ(f.open(out.string()), "");
    EXPECT_EQ(get(out / "summary.json"), "{\"old\": true}") << "the old result stays until the swap";
    for (int k = 1; k <= 5; ++k) put(fs::path(f.path()) / "timeseries" / fmt::format("vehicle_{:02}.csv", k), "new");
    put(fs::path(f.path()) / "summary.json", "new");
    ASSERT_EQ(StagedFolder::swap_into_place(f.path(), out.string(), exchange), "");
    std::set<std::string> want{"summary.json", "timeseries"};
    for (int k = 1; k <= 5; ++k) want.insert(fmt::format("timeseries/vehicle_{:02}.csv", k));
    EXPECT_EQ(tree(out), want) << (exchange ? "exchange" : "rename aside") << ": no stale vehicle_06..20";
    EXPECT_EQ(get(out / "summary.json"), "new");
    // Nothing else is left beside it: no staging folder, no previous result.
    std::set<std::string> beside;
    for (const auto& e : fs::directory_iterator(root_)) beside.insert(e.path().filename().string());
    EXPECT_EQ(beside.count(out.filename().string()), 1U);
    for (const auto& name : beside) EXPECT_EQ(name.find(out.filename().string() + "."), std::string::npos) << name;
  }
}

TEST_F(StagedFolderTest, AFailedRunIsKeptBesideTheOldResult) {
  const fs::path out = root_ / "run";
  old_result(out);
  put(root_ / "run.incomplete" / "stale.txt", "an earlier failure");
  StagedFolder f;
  ASSERT_EQ(f.open(out.string()), "");
  put(fs::path(f.path()) / "summary.json", "partial");
  std::string error;
  const std::string kept = f.keep_incomplete(error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(kept, (root_ / "run.incomplete").string());
  EXPECT_EQ(tree(root_ / "run.incomplete"), (std::set<std::string>{"summary.json"})) << "the earlier failure is replaced";
  EXPECT_EQ(get(out / "summary.json"), "{\"old\": true}");
  EXPECT_EQ(tree(out).size(), 22U);
}

TEST_F(StagedFolderTest, DiscardLeavesNothing) {
  const fs::path out = root_ / "run";
  old_result(out);
  StagedFolder f;
  ASSERT_EQ(f.open(out.string()), "");
  put(fs::path(f.path()) / "summary.json", "pending");
  f.discard();
  EXPECT_EQ(tree(root_).size(), tree(out).size() + 1);  // run/ and its files only
}

TEST_F(StagedFolderTest, RefusesWhatItMustNotReplace) {
  put(root_ / "file", "x");
  EXPECT_EQ(StagedFolder::check((root_ / "file").string()), "exists and is not a directory");
  // A folder with other things in it (a home directory, a folder of results) is not replaced.
  put(root_ / "mine" / "notes.txt", "keep me");
  EXPECT_NE(StagedFolder::check((root_ / "mine").string()).find("is not a results folder (no summary.json)"),
            std::string::npos);
  EXPECT_EQ(get(root_ / "mine" / "notes.txt"), "keep me");
  EXPECT_NE(StagedFolder::check("/proc").find("is a mount point"), std::string::npos);
  EXPECT_EQ(StagedFolder::check("/proc/x"), "cannot create the directory: No such file or directory (a run writes its "
                                            "folder beside --out, in /proc, and renames it into place)");
  EXPECT_EQ(StagedFolder::check(""), "empty path");
  // An empty folder and an earlier results folder may be replaced; a trailing slash is the same.
  fs::create_directories(root_ / "empty");
  EXPECT_EQ(StagedFolder::check((root_ / "empty").string() + "/"), "");
  old_result(root_ / "old");
  EXPECT_EQ(StagedFolder::check((root_ / "old").string()), "");
  EXPECT_EQ(tree(root_).count("old.partial-" + std::to_string(::getpid()) + "-check"), 0U) << "the check leaves no folder";
}

}  // namespace
