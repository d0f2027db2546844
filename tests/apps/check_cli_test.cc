// `hoptune check --shard K/N`: a malformed shard is refused with exit 2 and
// the form it expects, before anything runs; `--shard` and `--speed` exclude
// each other; and a shard that holds none of the items checks nothing and
// passes (the other shards hold them), so N shards never check an item twice.
#include <gtest/gtest.h>

#include <string>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

TEST(check_cli, AMalformedShardIsRefusedBeforeAnythingRuns) {
  const std::string one = inTree("results/algorithms/alg_cmaes");  // one item
  for (const char* bad : {"3/2", "0/4", "2", "a/b", "1/2x"}) {
    SCOPED_TRACE(bad);
    const ProcessResult r = runProcess({HOPTUNE_BINARY, "check", one, "--shard", bad});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(std::string("--shard '") + bad + "': expected K/N with 1 <= K <= N"),
              std::string::npos)
        << r.err;
  }
  const ProcessResult both =
      runProcess({HOPTUNE_BINARY, "check", one, "--shard", "1/2", "--speed", "1.0"});
  EXPECT_NE(both.exit_code, 0);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

TEST(check_cli, AShardWithoutItemsChecksNothing) {
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "check", inTree("results/algorithms/alg_cmaes"), "--shard", "2/2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("shard 2/2 holds 0 of the items"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("check: 0 study folder(s), 0 recorded run(s), 0 checks, 0 failed"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hoptune::apps::test
