// Ctrl-C on a long run (issue 21 item 3, "partial output on interruption"):
// `hoptune poincare` writes the report of what it had done, marked partial,
// and exits 130; `hoptune study` stops between batches with every finished
// evaluation in its checkpoint and says how to continue. Both used to die
// with nothing written but the search's checkpoint.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

// Waits until the child's stderr holds `what` (at most `timeout_s`).
bool waitForStderr(const ChildProcess& child, const std::string& what, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (child.errors().find(what) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(stop_cli, PoincareStoppedDuringNewtonWritesAPartialReportAndExits130) {
  const std::string out = tempPath("poincare_stop");
  fs::remove_all(out);
  // A repeating gait, settled briefly at a loose accuracy: Newton starts
  // within seconds and its 3 iterations would take minutes.
  ChildProcess child({HOPTUNE_BINARY, "poincare", "--params",
                      inTree("results/period_one_1ms/best_params.yaml"), "--speed", "1.0",
                      "--method", "newton", "--settle", "3", "--accuracy", "1e-6", "--threads", "2", "--out", out});
  // The first progress line of the Newton Jacobians: the pool is at work.
  ASSERT_TRUE(waitForStderr(child, "Newton iteration 1/3: Jacobian columns", 120))
      << child.errors();
  child.signal(SIGINT);
  const int code = child.wait(120);
  const std::string err = child.errors();
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("hoptune: stopped: partial report"), std::string::npos) << err;
  const std::string md = readFile(out + "/stability.md");
  EXPECT_NE(md.find("**Stopped on request** during Newton iteration 1/3"), std::string::npos) << md;
  EXPECT_EQ(md.find("verdict"), std::string::npos) << md;
  const auto j = nlohmann::json::parse(readFile(out + "/stability.json"));
  EXPECT_TRUE(j.at("stopped").get<bool>());
  EXPECT_FALSE(j.at("ok").get<bool>());
  fs::remove_all(out);
}

TEST(stop_cli, AStudyStoppedDuringItsSearchKeepsItsCheckpointAndSaysResume) {
  const std::string out = tempPath("study_stop");
  fs::remove_all(out);
  ChildProcess child({HOPTUNE_BINARY, "study", inTree("studies/tuning/tiny.yaml"), "--out", out,
                      "--threads", "2"});
  // The progress line of the 10th evaluation: the second generation of 8
  // is done, and the stop comes before or during the third.
  ASSERT_TRUE(waitForStderr(child, "eval 10/32", 120)) << child.errors();
  child.signal(SIGINT);
  const int code = child.wait(120);
  const std::string err = child.errors();
  EXPECT_EQ(code, 130) << err;
  const std::string said = "stopped during the search after ";
  const std::size_t at = err.find(said);
  ASSERT_NE(at, std::string::npos) << err;
  const int kept = std::stoi(err.substr(at + said.size()));
  EXPECT_TRUE(kept == 16 || kept == 24) << err;  // whole generations only
  EXPECT_NE(err.find("continue with --resume"), std::string::npos) << err;
  // Every finished evaluation is in the checkpoint; no report claims a
  // finished search.
  const auto cp = nlohmann::json::parse(readFile(out + "/checkpoint.json"));
  ASSERT_TRUE(cp.at("speeds").contains("1.0000")) << cp.dump();
  EXPECT_EQ(static_cast<int>(cp["speeds"]["1.0000"].size()), kept);
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  EXPECT_FALSE(fs::exists(out + "/best_params.yaml"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace hoptune::apps::test
