// Tests of return_map.h and map_pool.h: the contract enforcement on map
// results, the per-thread maps and the parallel loop.
#include "poincare/map_pool.h"

#include <omp.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

// Doubles its input; misbehaves on purpose for x[0] in {−1, −2, −3, −4}.
MapResult misbehaving(const ::Eigen::VectorXd& x) {
  if (x[0] == -1) throw std::runtime_error("boom");
  if (x[0] == -2) return MapResult::success(::Eigen::VectorXd::Constant(1, NAN), 1.0);
  if (x[0] == -3) return MapResult::success(::Eigen::VectorXd::Zero(2), 1.0);
  if (x[0] == -4) return MapResult::failed("fell");
  return MapResult::success(2 * x, 0.5);
}

MapFactory misbehavingFactory() {
  return functionFactory({"q"}, ::Eigen::VectorXd::Constant(1, 1.0), misbehaving);
}

TEST(MapPoolTest, GuardedApplyTurnsContractViolationsIntoFailures) {
  MapPool pool(misbehavingFactory());
  const auto at = [](double v) { return ::Eigen::VectorXd::Constant(1, v); };
  const MapResult good = pool.apply(at(3));
  ASSERT_TRUE(good.ok);
  EXPECT_EQ(good.next[0], 6);
  EXPECT_EQ(good.period, 0.5);

  const MapResult thrown = pool.apply(at(-1));
  EXPECT_FALSE(thrown.ok);
  EXPECT_NE(thrown.failure.find("boom"), std::string::npos);
  EXPECT_NE(pool.apply(at(-2)).failure.find("non-finite"), std::string::npos);
  EXPECT_NE(pool.apply(at(-3)).failure.find("coordinates"), std::string::npos);
  EXPECT_EQ(pool.apply(at(-4)).failure, "fell");
  EXPECT_NE(pool.apply(at(NAN)).failure.find("non-finite input"), std::string::npos);
  EXPECT_FALSE(pool.apply(::Eigen::VectorXd::Zero(2)).ok);
}

TEST(MapPoolTest, RejectsBadMetadata) {
  const auto fn = [](const ::Eigen::VectorXd& x) { return MapResult::success(x, 1); };
  EXPECT_THROW(MapPool(functionFactory({"a"}, ::Eigen::VectorXd::Constant(1, 0.0), fn)),
               std::invalid_argument);
  EXPECT_THROW(MapPool(functionFactory({"a", "a"}, ::Eigen::VectorXd::Ones(2), fn)),
               std::invalid_argument);
  EXPECT_THROW(MapPool(functionFactory({"a"}, ::Eigen::VectorXd::Ones(2), fn)),
               std::invalid_argument);
  EXPECT_THROW(MapPool([] { return std::unique_ptr<ReturnMap>(); }), std::invalid_argument);
  MapPool pool(functionFactory({"a", "b"}, ::Eigen::VectorXd::Ones(2), fn));
  EXPECT_EQ(pool.indexOf("b"), 1);
  try {
    pool.indexOf("c");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a b"), std::string::npos) << e.what();
  }
}

TEST(MapPoolTest, ApplyAllIsInIndexOrderWithOneMapPerThread) {
  std::atomic<int> made{0};
  MapPool pool([&made] {
    ++made;
    return std::make_unique<FunctionMap>(
        std::vector<std::string>{"q"}, ::Eigen::VectorXd::Constant(1, 1.0), misbehaving);
  });
  std::vector<::Eigen::VectorXd> points;
  for (int i = 0; i < 40; ++i) points.push_back(::Eigen::VectorXd::Constant(1, i % 10 == 3 ? -1 : i));
  omp_set_num_threads(2);
  const std::vector<MapResult> results = pool.applyAll(points);
  EXPECT_EQ(pool.lastThreadCount(), 2);
  EXPECT_EQ(pool.mapCount(), 2);
  EXPECT_EQ(made.load(), 2);
  ASSERT_EQ(results.size(), points.size());
  for (int i = 0; i < 40; ++i) {
    if (i % 10 == 3) {
      // An exception inside the parallel region is a failed result, not an abort.
      EXPECT_FALSE(results[static_cast<std::size_t>(i)].ok);
    } else {
      ASSERT_TRUE(results[static_cast<std::size_t>(i)].ok);
      EXPECT_EQ(results[static_cast<std::size_t>(i)].next[0], 2.0 * i);
    }
  }
  // A second call does not make more maps.
  pool.applyAll(points);
  EXPECT_EQ(made.load(), 2);
}

TEST(MapPoolTest, ParallelForReportsTaskExceptions) {
  MapPool pool(misbehavingFactory());
  omp_set_num_threads(2);
  std::vector<int> done(6, 0);
  const std::vector<std::string> errors = pool.parallelFor(6, [&](ReturnMap&, int i) {
    if (i == 4) throw std::runtime_error("task 4");
    done[static_cast<std::size_t>(i)] = 1;
  });
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(errors[static_cast<std::size_t>(i)].empty(), i != 4);
    EXPECT_EQ(done[static_cast<std::size_t>(i)], i != 4 ? 1 : 0);
  }
  EXPECT_EQ(errors[4], "task 4");
}

TEST(MapPoolTest, IterateMapStopsAtFailureAndOnRequest) {
  // P(x) = x − 1, fails ("fell") at x = −4 once reached.
  FunctionMap map({"q"}, ::Eigen::VectorXd::Constant(1, 1.0), [](const ::Eigen::VectorXd& x) {
    if (x[0] <= -4) return MapResult::failed("fell");
    return MapResult::success((x.array() - 1.0).matrix(), 2.0);
  });
  const Orbit orbit = iterateMap(map, ::Eigen::VectorXd::Constant(1, 0.0), 10);
  EXPECT_FALSE(orbit.ok);
  EXPECT_EQ(orbit.failed_stride, 4);
  EXPECT_EQ(orbit.strides(), 4);
  EXPECT_EQ(orbit.states.back()[0], -4);
  EXPECT_EQ(orbit.failure, "fell");

  const Orbit stopped = iterateMap(map, ::Eigen::VectorXd::Constant(1, 0.0), 10,
                                   [](int k, const ::Eigen::VectorXd&) { return k == 2; });
  EXPECT_TRUE(stopped.ok);
  EXPECT_EQ(stopped.strides(), 2);
}

TEST(MapPoolTest, MonitorIsToldOfEveryTaskWithTheLoopsPhase) {
  MapPool pool(misbehavingFactory());
  std::vector<int> dones;
  std::vector<std::string> phases;
  int total_seen = 0;
  PoolMonitor m;
  m.progress = [&](const std::string& phase, int done, int total) {
    dones.push_back(done);
    phases.push_back(phase);
    total_seen = total;
  };
  pool.setMonitor(m);
  pool.setPhase("columns");
  std::vector<::Eigen::VectorXd> points;
  for (int i = 0; i < 7; ++i) points.push_back(::Eigen::VectorXd::Constant(1, i + 1.0));
  pool.applyAll(points);
  // Serialized, counted 1..7 whatever the thread that finished each.
  ASSERT_EQ(dones.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(dones[static_cast<std::size_t>(k)], k + 1);
  EXPECT_EQ(total_seen, 7);
  for (const auto& p : phases) EXPECT_EQ(p, "columns");
  EXPECT_FALSE(pool.stopped());
}

TEST(MapPoolTest, AStopRequestSkipsTheRemainingTasksAndSaysWhere) {
  MapPool pool(misbehavingFactory());
  std::atomic<int> ran{0};
  PoolMonitor m;
  m.stop = [&] { return ran.load() >= 3; };  // stop once three tasks ran
  pool.setMonitor(m);
  pool.setPhase("decay check");
  omp_set_num_threads(1);  // serial, so exactly three run
  const std::vector<std::string> errors =
      pool.parallelFor(10, [&](ReturnMap&, int) { ++ran; });
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(ran.load(), 3);
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(errors[static_cast<std::size_t>(i)], i < 3 ? "" : kStoppedMessage) << i;
  EXPECT_TRUE(pool.stopped());
  EXPECT_EQ(pool.stoppedPhase(), "decay check");
  // A single apply after the request fails the same way.
  pool.setPhase("Newton line search");
  const MapResult r = pool.apply(::Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failure, kStoppedMessage);
  EXPECT_EQ(pool.stoppedPhase(), "decay check");  // the first stop is the one recorded
}

}  // namespace
}  // namespace hoptune::poincare::testing
