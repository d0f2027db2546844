// Tests of common/progress.h: the ETA arithmetic, when a progress line is
// printed in a log and on a terminal, and the stop request of Ctrl-C.
#include "common/progress.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hoptune::common {
namespace {

// Everything a ProgressLine wrote to `f`.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char b[256];
  size_t n;
  while ((n = std::fread(b, 1, sizeof b, f)) > 0) s.append(b, n);
  return s;
}

int countOf(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(ProgressTest, HmsFormatsMinutesAndHours) {
  EXPECT_EQ(hms(0), "0m00s");
  EXPECT_EQ(hms(59.6), "1m00s");
  EXPECT_EQ(hms(3725), "1h02m05s");
  EXPECT_EQ(hms(-1), "--");
  EXPECT_EQ(hms(NAN), "--");
}

TEST(ProgressTest, EtaIsElapsedPerUnitTimesUnitsLeft) {
  EXPECT_DOUBLE_EQ(etaSeconds(10, 2, 10), 40);  // 5 s per unit, 8 left
  EXPECT_DOUBLE_EQ(etaSeconds(3, 10, 10), 0);
  EXPECT_TRUE(std::isnan(etaSeconds(3, 0, 10)));
}

TEST(ProgressTest, InALogPrintsTheFirstUnitEachTenthAndTheEnd) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line("poincare v=1.00", true, 0, f);
    for (int k = 1; k <= 40; ++k) line.update("Jacobian columns", k, 40);
  }
  const std::string log = contents(f);
  // done = 1, then 4, 8, ..., 40: the first unit and the ten tenths.
  EXPECT_EQ(countOf(log, "\n"), 11) << log;
  EXPECT_EQ(countOf(log, "\r"), 0) << log;
  EXPECT_NE(log.find("poincare v=1.00: Jacobian columns 1/40"), std::string::npos) << log;
  EXPECT_NE(log.find("Jacobian columns 40/40"), std::string::npos) << log;
  EXPECT_NE(log.find("phase ETA 0m00s"), std::string::npos) << log;
  std::fclose(f);
}

TEST(ProgressTest, ANewPhaseIsPrintedAtOnceAndRestartsItsCount) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressLine line("study v=1.00", true, 0, f);
  line.update("settling", 0, 1);
  line.update("settling", 1, 1);
  line.update("regression cloud: starts", 1, 48);
  line.update("regression cloud: starts", 2, 48);  // same tenth: not printed
  line.finish();
  const std::string log = contents(f);
  EXPECT_EQ(countOf(log, "\n"), 3) << log;
  EXPECT_NE(log.find("regression cloud: starts 1/48"), std::string::npos) << log;
  EXPECT_EQ(log.find("2/48"), std::string::npos) << log;
  // The last line printed, not the update a log skipped.
  EXPECT_EQ(line.lastLine().find("study v=1.00: regression cloud: starts 1/48"), 0u)
      << line.lastLine();
  std::fclose(f);
}

TEST(ProgressTest, OnATerminalRewritesOneLineAndEndsIt) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line("x", true, 1, f);
    for (int k = 1; k <= 5; ++k) line.update("p", k, 5);
    line.note("done with p");
  }
  const std::string out = contents(f);
  EXPECT_EQ(countOf(out, "\r"), 5) << out;
  // The rewritten line is ended before the note; the note is one line.
  EXPECT_NE(out.find("   \nx: done with p\n"), std::string::npos) << out;
  std::fclose(f);
}

TEST(ProgressTest, OffPrintsNothingButKeepsTheLastLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressLine line("x", false, 0, f);
  line.update("p", 1, 2);
  EXPECT_EQ(contents(f), "");
  EXPECT_EQ(line.lastLine().find("x: p 1/2"), 0u);
  std::fclose(f);
}

TEST(ProgressTest, StopRequestsAndTheirExitCode) {
  clearStop();
  EXPECT_FALSE(stopRequested());
  requestStop(SIGTERM);
  EXPECT_TRUE(stopRequested());
  EXPECT_EQ(stopSignal(), SIGTERM);
  EXPECT_EQ(stopExitCode(), 128 + SIGTERM);
  requestStop(SIGINT);  // the first request stands
  EXPECT_EQ(stopSignal(), SIGTERM);
  clearStop();
  requestStop();
  EXPECT_TRUE(stopRequested());
  EXPECT_EQ(stopExitCode(), 130);
  clearStop();
}

TEST(ProgressTest, TheFirstSigintRequestsAStopInsteadOfEndingTheProcess) {
  clearStop();
  installStopHandler();
  installStopHandler();  // idempotent
  ASSERT_EQ(std::raise(SIGINT), 0);
  // Still running: the handler only recorded the request.
  EXPECT_TRUE(stopRequested());
  EXPECT_EQ(stopSignal(), SIGINT);
  EXPECT_EQ(stopExitCode(), 130);
  clearStop();
}

TEST(ProgressTest, TheSecondSignalEndsTheProcess) {
  // In a child (death test): the second SIGINT restores the default action.
  EXPECT_EXIT(
      {
        clearStop();
        installStopHandler();
        std::raise(SIGINT);
        std::raise(SIGINT);
        std::_Exit(0);  // not reached
      },
      ::testing::KilledBySignal(SIGINT), "");
}

}  // namespace
}  // namespace hoptune::common
