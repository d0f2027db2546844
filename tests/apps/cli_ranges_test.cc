// The command line of `hoptune`: every numeric option refuses NaN and values
// outside its range, naming the option, the value, the range and its unit;
// every usage error exits 2 (issue 18 finding 6, issue 21 item 2). The old
// binary let `--duration nan` through CLI::Range and hung, aborted on
// `--accuracy 1e300`, accepted `--speed 4` where xdot_d's range is
// [-3, 3] m/s, and exited 105/106/109.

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
        Refusal{{"simulat"}, "hoptune: unknown command 'simulat'; did you mean 'simulate'?"},
        Refusal{{"simulate", "--durration", "1"},
                "hoptune simulate: unknown option '--durration'; did you mean '--duration'?"}),
    [](const ::testing::TestParamInfo<Refusal>& info) {
      std::string name = info.param.args[0] + "_" + std::to_string(info.index);
      return name;
    });

TEST(CliTest, HelpExitsZero) {
  const ProcessResult result = runProcess({HOPTUNE_BINARY, "simulate", "--help"}, 20.0);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("[0, 3600] s"), std::string::npos) << result.out;
}

}  // namespace
}  // namespace hoptune::apps::test
