#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hoptune::common {
namespace {

namespace fs = std::filesystem;

// A path in GoogleTest's temporary folder, unique to this process.
std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hoptune_common_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(common_atomic_file, WritesAndReplacesWithoutLeavingTemporaries) {
  const std::string dir = tempPath("atomic_dir");
  fs::remove_all(dir);
  makeDirectories(dir + "/a/b");
  ASSERT_TRUE(fs::is_directory(dir + "/a/b"));
  makeDirectories(dir + "/a/b");  // existing: fine
  const std::string path = dir + "/a/b/out.csv";
  const std::string binary("t,x\n0,1\n\0tail", 13);  // embedded NUL survives
  writeFileAtomic(path, binary);
  EXPECT_EQ(readAll(path), binary);
  writeFileAtomic(path, "second\n");
  EXPECT_EQ(readAll(path), "second\n");
  // Only the target is left in the directory.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir + "/a/b")) {
    EXPECT_EQ(e.path().filename(), "out.csv");
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(common_atomic_file, FailureNamesThePathAndKeepsTheOldFile) {
  const std::string dir = tempPath("atomic_fail");
  fs::remove_all(dir);
  makeDirectories(dir);
  // A directory in the way of the rename: the old content must stay whole.
  const std::string target = dir + "/result";
  makeDirectories(target + "/occupied");
  try {
    writeFileAtomic(target, "new");
    ADD_FAILURE() << "renaming over a non-empty directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(target + "/occupied"));
  // No temporary left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  // A file where a directory should be.
  const std::string file = dir + "/plain";
  writeFileAtomic(file, "x");
  EXPECT_THROW(makeDirectories(file + "/sub"), std::runtime_error);
  fs::remove_all(dir);
}

// Several files appear together or not at all: when one target cannot be
// replaced, none of the others changes and no temporary is left behind.
TEST(common_atomic_file, FilesTogetherAllOrNothing) {
  const std::string dir = tempPath("together");
  fs::remove_all(dir);
  fs::create_directories(dir + "/summary.json");  // a directory where a file is due
  {
    std::ofstream old(dir + "/timeseries.csv");
    old << "old\n";
  }
  EXPECT_THROW(writeFilesTogether({{dir + "/timeseries.csv", "new\n"}, {dir + "/summary.json", "{}"}}),
               std::runtime_error);
  std::ifstream in(dir + "/timeseries.csv");
  std::stringstream kept;
  kept << in.rdbuf();
  EXPECT_EQ(kept.str(), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // no temporaries

  fs::remove_all(dir + "/summary.json");
  writeFilesTogether({{dir + "/timeseries.csv", "new\n"}, {dir + "/summary.json", "{}"}});
  std::ifstream a(dir + "/timeseries.csv"), b(dir + "/summary.json");
  std::stringstream ta, tb;
  ta << a.rdbuf();
  tb << b.rdbuf();
  EXPECT_EQ(ta.str(), "new\n");
  EXPECT_EQ(tb.str(), "{}");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hoptune::common
