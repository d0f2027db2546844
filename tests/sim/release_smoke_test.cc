// Guards the NDEBUG pitfall of Debian's Simbody 3.7 (shared/DEPENDENCIES.md,
// simbody#701): code that includes Simbody and is compiled with -DNDEBUG
// disagrees with the library about the layout of SimTK::CacheEntryInfo and
// crashes in realizeTopology(). cmake/HoptuneFlags.cmake strips NDEBUG from
// every configuration; this test fails if that ever stops working, and runs
// one real simulation through the code paths that crashed.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/hop_detector.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

TEST(ReleaseSmokeTest, CompiledWithoutNdebug) {
#ifdef NDEBUG
  FAIL() << "This translation unit was compiled with NDEBUG. Debian's Simbody 3.7 was "
            "built without it, and SimTK::CacheEntryInfo changes layout with NDEBUG "
            "(simbody#701): Simbody code built this way segfaults in realizeTopology(). "
            "cmake/HoptuneFlags.cmake must strip -DNDEBUG from CMAKE_CXX_FLAGS_<CONFIG>.";
#else
  SUCCEED();
#endif
}

TEST(ReleaseSmokeTest, OneSecondPassiveDropRuns) {
  // The default drop from 0.1 m with closed valves: the toe lands at about
  // 0.14 s. The unactuated robot later topples; the fall check is off so
  // that the full second is integrated.
  RunResult r;
  ASSERT_NO_THROW({
    KenkenModel model{ModelParams{}};
    RunOptions opt;
    opt.duration = 1.0;
    opt.stop_on_fall = false;
    r = runSimulation(model, nullptr, opt);
  });
  EXPECT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  EXPECT_NEAR(r.summary.duration_simulated, 1.0, 1e-9);
  EXPECT_GT(r.summary.steps, 0);
  ASSERT_FALSE(r.samples.empty());
  HopDetector hops;
  for (const Sample& s : r.samples) {
    ASSERT_TRUE(std::isfinite(s.q.z) && std::isfinite(s.hip.P1)) << "t = " << s.t;
    hops.add(s);
  }
  EXPECT_GE(hops.touchdowns(), 1);
}

}  // namespace
}  // namespace hoptune::sim
