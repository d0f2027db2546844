// The apex-to-apex stride map (src/sim/stride_map.h): its section point
// holds every state the next stride depends on, and the map is a pure
// function of that point.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "controller/fsm_params.h"

#include "sim/stride_map.h"

namespace hoptune::sim {
namespace {

// The committed baseline hopping in place: it reaches flight apexes after the
// drop, which is all these tests need.
KenkenStrideMap makeMap() {
  const char* root = std::getenv("HOPTUNE_SOURCE_DIR");
  const std::string dir = root ? std::string(root) + "/" : std::string();
  controller::FsmParams p = controller::readFsmParams(dir + "studies/fsm_baseline.yaml");
  p.xdot_d = 0.0;
  return KenkenStrideMap(loadModelParams(dir + "studies/models/kenken.yaml"), p, 1e-7);
}

TEST(StrideMapTest, FirstApexIsAFlightApex) {
  const KenkenStrideMap map = makeMap();
  const StrideResult r = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(static_cast<int>(r.next.x.size()), map.dimension());
  // ż = 0 at the section, to the 1e-8 s localization window times g.
  EXPECT_NEAR(r.next.x[7], 0.0, 1e-6);
  // The clock phase is a time since the last 0.5 ms sample.
  EXPECT_GE(r.next.clock_phase, 0.0);
  EXPECT_LT(r.next.clock_phase, 0.0005 + 1e-12);
  // The controller is in flight: time since lift-off is positive.
  EXPECT_GT(r.next.x[21], 0.0);
}

TEST(StrideMapTest, PackOfUnpackIsTheIdentity) {
  const KenkenStrideMap map = makeMap();
  const StrideResult r = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(r.ok) << r.reason;
  KenkenModel model(map.model());
  SimTK::State s;
  controller::FsmState fsm;
  map.unpack(model, r.next, s, fsm);
  const SectionPoint again = map.pack(model, s, fsm, 0.0);
  ASSERT_EQ(again.x.size(), r.next.x.size());
  for (size_t i = 0; i < again.x.size(); ++i)
    // Offsets are rebuilt by one subtraction and one addition: rounding only.
    EXPECT_NEAR(again.x[i], r.next.x[i], 1e-12 * (1 + std::abs(r.next.x[i])))
        << KenkenStrideMap::names()[i];
  EXPECT_NEAR(again.clock_phase, r.next.clock_phase, 1e-15);
}

TEST(StrideMapTest, ApplyIsDeterministic) {
  const KenkenStrideMap map = makeMap();
  const StrideResult start = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(start.ok) << start.reason;
  const StrideResult a = map.apply(start.next);
  const StrideResult b = map.apply(start.next);
  ASSERT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.reason, b.reason);
  if (a.ok) {
    EXPECT_EQ(a.next.x, b.next.x);  // bitwise: a fresh system per call
    EXPECT_EQ(a.period, b.period);
    EXPECT_GT(a.period, 0.1);  // a stride is a stance and a flight, not a zero-length stop
  }
}

}  // namespace
}  // namespace hoptune::sim
