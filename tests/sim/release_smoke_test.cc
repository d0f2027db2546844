// Guards the NDEBUG rule of Simbody 3.7 (simbody#701): the layout of
// SimTK::CacheEntryInfo changes with NDEBUG, so code that includes Simbody
// must be compiled with NDEBUG exactly when the library was. Debian's
// libsimbody is built without it, the Release build of .ci/simbody.sh with
// it; cmake/HoptuneFlags.cmake sets NDEBUG (and HOPTUNE_SIMBODY_NDEBUG) from
// the library found. This test fails if the two ever disagree, and runs one
// real simulation through the code paths that crashed.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/build_info.h"
#include "sim/hop_detector.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

TEST(ReleaseSmokeTest, NdebugAgreesWithTheSimbodyLibrary) {
#ifndef HOPTUNE_SIMBODY_NDEBUG
  FAIL() << "HOPTUNE_SIMBODY_NDEBUG is not defined: cmake/HoptuneFlags.cmake did not run "
            "hoptune_simbody_flags() after find_package(Simbody).";
#else
#ifdef NDEBUG
  constexpr bool kHere = true;
#else
  constexpr bool kHere = false;
#endif
  EXPECT_EQ(kHere, HOPTUNE_SIMBODY_NDEBUG == 1)
      << "This translation unit's NDEBUG differs from the Simbody library's build "
         "(HOPTUNE_SIMBODY_NDEBUG): SimTK::CacheEntryInfo then has two layouts "
         "(simbody#701) and realizeTopology() segfaults.";
  // The library compiled into hoptune_sim follows the same rule.
  EXPECT_EQ(compiledWithNdebug(), kHere);
#endif
}

TEST(ReleaseSmokeTest, NamesTheLibraryItRuns) {
  // `hoptune --version` and `bench` print these; a timing without them is
  // not comparable (Debian's library is 2-2.7x slower).
  EXPECT_NE(simbodyBuildDescription().find("NDEBUG"), std::string::npos)
      << simbodyBuildDescription();
  EXPECT_NE(simbodyLoadedLibrary().find("SimTKsimbody"), std::string::npos)
      << simbodyLoadedLibrary();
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
