#include "common/process.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>

namespace hoptune::common {
namespace {

TEST(common_process, ArgumentsReachTheProgramUnparsed) {
  // Shell syntax in an argument is data: echo prints it, nothing runs it.
  const std::string marker = ::testing::TempDir() + "hoptune_process_" + std::to_string(::getpid());
  const std::string hostile = "x'; touch " + marker + "; echo '$(touch " + marker + ")";
  const auto out = captureProgram({{"echo", hostile}});
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(*out, hostile + "\n");
  EXPECT_FALSE(std::ifstream(marker).good()) << "a shell ran part of the argument";
}

TEST(common_process, ExitStatusDirectoryAndStderrFile) {
  EXPECT_EQ(runProgram({{"true"}}), 0);
  EXPECT_EQ(runProgram({{"false"}}), 1);
  EXPECT_EQ(runProgram({{"hoptune-no-such-program"}}), -1);
  // A child ended by a signal reports 128 + its number, as a shell does.
  EXPECT_EQ(runProgram({{"sh", "-c", "kill -KILL $$"}, "", ""}), 128 + SIGKILL);
  EXPECT_FALSE(captureProgram({{"false"}}).has_value());
  // The child starts in the given directory.
  EXPECT_EQ(captureProgram({{"pwd"}, "/"}).value_or(""), "/\n");
  // Its stderr goes to the named file.
  const std::string err = ::testing::TempDir() + "hoptune_process_err_" + std::to_string(::getpid());
  EXPECT_NE(runProgram({{"ls", "/hoptune-no-such-path"}, "", err}), 0);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("hoptune-no-such-path"), std::string::npos) << text;
  std::remove(err.c_str());
}

TEST(common_process, ProgramOnPath) {
  EXPECT_TRUE(programOnPath("sh"));
  EXPECT_FALSE(programOnPath("hoptune-no-such-program"));
}

}  // namespace
}  // namespace hoptune::common
