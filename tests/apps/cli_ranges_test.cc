// The command line of `hoptune`: every numeric option refuses NaN and values
// outside its range, naming the option, the value, the range and its unit;
// every usage error exits 2 (issue 18 finding 6, issue 21 item 2). The old
// binary let `--duration nan` through CLI::Range and hung, aborted on
// `--accuracy 1e300`, accepted `--speed 4` where xdot_d's range is
// [-3, 3] m/s, and exited 105/106/109.

#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

struct Refusal {
  std::vector<std::string> args;  ///< After `hoptune`.
  std::string message;            ///< Expected in stderr.
};

// Names the case by its arguments in test output.
void PrintTo(const Refusal& r, std::ostream* os) {
  for (const std::string& a : r.args) *os << a << ' ';
}

class CliRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(CliRefusalTest, ExitsTwoNamingTheOptionValueAndRange) {
  std::vector<std::string> args = {HOPTUNE_BINARY};
  const Refusal& r = GetParam();
  args.insert(args.end(), r.args.begin(), r.args.end());
  // A refusal happens while parsing, before any simulation: 20 s is ample,
  // and a hang (the old --duration nan) fails instead of blocking CTest.
  const ProcessResult result = runProcess(args, 20.0);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(r.message), std::string::npos) << result.err;
}

INSTANTIATE_TEST_SUITE_P(
    Hoptune, CliRefusalTest,
    ::testing::Values(
        Refusal{{"simulate", "--duration", "nan", "--out", "unused"},
                "--duration: nan is not a number in [0, 3600] s"},
        Refusal{{"simulate", "--duration", "1e400", "--out", "unused"},
                "--duration: 1e400 is not a number in [0, 3600] s"},
        Refusal{{"simulate", "--accuracy", "1e300", "--out", "unused"},
                "--accuracy: 1e300 is outside [1e-12, 0.1]"},
        Refusal{{"simulate", "--step-time", "-inf", "--out", "unused"},
                "--step-time: -inf is not a number in [0, 3600] s"},
        Refusal{{"simulate", "--speed", "4", "--out", "unused"},
                "--speed: 4 is outside [-3, 3] m/s"},
        Refusal{{"poincare", "--speed", "4", "--out", "unused"},
                "--speed: 4 is outside [-3, 3] m/s"},
        Refusal{{"sweep", "--speeds", "0.5", "nan", "--out", "unused"},
                "--speeds: nan is not a number in [-3, 3] m/s"},
        Refusal{{"poincare", "--settle", "2.5", "--out", "unused"},
                "--settle: 2.5 is not a whole number in [1, 200]"},
        Refusal{{"actuator", "--load-force", "nan", "--out", "unused"},
                "--load-force: nan is not a number in [-100000, 100000] N"},
        // No flag is silently ignored (issue 21 item 2).
        Refusal{{"simulate", "--controller", "open", "--params", "studies/fsm_baseline.yaml"},
                "--params: applies to --controller fsm only, not to --controller open"},
        Refusal{{"simulate", "--controller", "fsm", "--i1", "0.01"},
                "--i1: sets open-loop currents, which --controller fsm replaces"},
        Refusal{{"simulate", "--input", "constant", "--frequency", "3"},
                "--frequency: needs --input sine"},
        Refusal{{"simulate", "--initial", "standing", "--drop-height", "0.2"},
                "--drop-height: needs --initial drop"},
        Refusal{{"simulate", "--scenario", "any.yaml", "--duration", "2"},
                "--duration: is set by the --scenario file"},
        Refusal{{"simulate", "--controller-timeout-ms", "50"},
                "--controller-timeout-ms: applies to --controller udp://HOST:PORT only"},
        Refusal{{"simulat"}, "hoptune: unknown command 'simulat'; did you mean 'simulate'?"},
        Refusal{{"simulate", "--durration", "1"},
                "hoptune simulate: unknown option '--durration'; did you mean '--duration'?"}),
    [](const ::testing::TestParamInfo<Refusal>& info) {
      std::string name = info.param.args[0] + "_" + std::to_string(info.index);
      return name;
    });

// The README's first closed-loop example: --params and --speed without
// --controller used to run the default open loop (the robot fell at 0.8 s
// with zero currents, exit 0); they now select the FSM controller.
TEST(CliTest, ParamsWithoutAControllerRunTheFsm) {
  const std::string out = tempPath("params_select_fsm");
  const ProcessResult result =
      runProcess({HOPTUNE_BINARY, "simulate", "--params", inTree("studies/fsm_baseline.yaml"),
                  "--speed", "1.0", "--duration", "0.2", "--out", out, "--quiet"},
                 120.0);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("--params given: running the FSM controller"), std::string::npos)
      << result.err;
  const std::string summary = readFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"input\": \"fsm\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"desired_speed\": 1.0"), std::string::npos) << summary;
}

TEST(CliTest, HelpExitsZero) {
  const ProcessResult result = runProcess({HOPTUNE_BINARY, "simulate", "--help"}, 20.0);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("[0, 3600] s"), std::string::npos) << result.out;
}

}  // namespace
}  // namespace hoptune::apps::test
