// Disturbances in studies (issue 17, item 2): the study file's
// `disturbances` list and acceptance.push_recovery (read strictly, written
// back by toYaml), the scenarios they add next to the ensemble members and
// how those are scored, and the push-recovery criterion of `hoptune check`:
// judged on made-up runs, then on a committed library gait that survives a
// small push and not a large one.
//
// Simulated time per test process: two 2 s candidate runs and three 9 s
// push-recovery runs.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/fsm_params.h"
#include "optimize/candidate_evaluator.h"
#include "optimize/study.h"
#include "optimize/study_acceptance.h"
#include "sim/disturbance.h"
#include "sim/model_params.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

using testing::errorOf;
using testing::resolveInSource;
using testing::sourceResolver;

const std::string kHead =
    "name: disturbed\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "  theta_b: {lower: 0.1, upper: 0.3}\n"
    "scenario: {speeds: [0.5, 1.0], duration: 2, window: 2}\n"
    "algorithm: {max_evaluations: 16, population: 8}\n";

const std::string kDisturbed =
    kHead +
    "disturbances:\n"
    "  - push: {t: 1.0, jx: 3}\n"
    "  - push: {phase: touchdown, n: 2, after: 0.5, jz: -1, duration: 0.02}\n"
    "  - ground_step: {x: 0.4, dz: 0.01}\n"
    "acceptance:\n"
    "  push_recovery:\n"
    "    - {}\n"
    "    - {jx: -2.5, recovery_hops: 10, speed_tolerance: 0.15, judged_hops: 6}\n"
    "    - {t: 5, jz: 1}\n";

TEST(DisturbanceStudyTest, ReadsTheListsAndWritesThemBack) {
  const Study s = parseStudy(kDisturbed, "disturbed.yaml", sourceResolver());
  ASSERT_EQ(s.disturbances.size(), 3u);
  EXPECT_EQ(sim::disturbanceText(s.disturbances[0]), "push:t=1,jx=3,jz=0,duration=0.01");
  EXPECT_EQ(sim::disturbanceText(s.disturbances[1]),
            "push:phase=touchdown,n=2,after=0.5,jx=0,jz=-1,duration=0.02");
  EXPECT_EQ(sim::disturbanceText(s.disturbances[2]), "ground_step:x=0.4,dz=0.01");
  const auto& pr = s.acceptance.push_recovery;
  ASSERT_EQ(pr.size(), 3u);
  // {} is the standard push with the default recovery.
  sim::Disturbance standard;
  standard.push = sim::standardPush();
  auto text = [](const sim::Push& p) {
    sim::Disturbance d;
    d.push = p;
    return sim::disturbanceText(d);
  };
  EXPECT_EQ(text(pr[0].push), sim::disturbanceText(standard));
  EXPECT_EQ(pr[0].recovery_hops, PushRecoverySpec{}.recovery_hops);
  EXPECT_EQ(text(pr[1].push), "push:phase=mid_flight,n=1,after=8,jx=-2.5,jz=0,duration=0.01");
  EXPECT_EQ(pr[1].recovery_hops, 10);
  EXPECT_EQ(pr[1].speed_tolerance, 0.15);
  EXPECT_EQ(pr[1].judged_hops, 6);
  EXPECT_EQ(pr[2].push.trigger, sim::PushTrigger::kTime);  // t switches the standard to a time push
  // The resolved study reads back to the same lists.
  const Study back = parseStudy(toYaml(s), "resolved.yaml", sourceResolver());
  ASSERT_EQ(back.disturbances.size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(sim::disturbanceText(back.disturbances[k]), sim::disturbanceText(s.disturbances[k]));
  ASSERT_EQ(back.acceptance.push_recovery.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(text(back.acceptance.push_recovery[k].push), text(pr[k].push));
    EXPECT_EQ(back.acceptance.push_recovery[k].judged_hops, pr[k].judged_hops);
  }
  EXPECT_EQ(toYaml(back), toYaml(s));
  // A study without them writes neither key, so its hash is what it was.
  const std::string plain = toYaml(parseStudy(kHead, "plain.yaml", sourceResolver()));
  EXPECT_EQ(plain.find("disturbances"), std::string::npos);
  EXPECT_EQ(plain.find("push_recovery"), std::string::npos);
}

TEST(DisturbanceStudyTest, MalformedEntriesAreRefusedWithTheirKeyPath) {
  auto refused = [](const std::string& tail) {
    return errorOf<StudyError>([&] { parseStudy(kHead + tail, "bad.yaml", sourceResolver()); });
  };
  EXPECT_NE(refused("disturbances:\n  - push: {t: 1, jx: 30}\n")
                .find("bad.yaml: key 'disturbances[0].push.jx' = 30 is outside the valid range [-20, 20]"),
            std::string::npos);
  EXPECT_NE(refused("disturbances:\n  - push: {phase: landing, jx: 1}\n").find("disturbances[0].push.phase"),
            std::string::npos);
  EXPECT_NE(refused("disturbances:\n  - ground_step: {x: 1}\n").find("disturbances[0].ground_step.dz' is missing"),
            std::string::npos);
  EXPECT_NE(refused("disturbances:\n  - push: {t: 1, after: 2, jx: 1}\n").find("after and n apply to a phase trigger"),
            std::string::npos);
  EXPECT_NE(refused("acceptance:\n  push_recovery:\n    - {judged_hops: 0}\n")
                .find("acceptance.push_recovery[0].judged_hops"),
            std::string::npos);
}

TEST(DisturbanceStudyTest, EachDisturbanceAddsOneLabelledScenarioPerSpeed) {
  Study s = parseStudy(kDisturbed, "disturbed.yaml", sourceResolver());
  s.ensemble.members = 3;
  const sim::ModelParams nominal = sim::loadModelParams(resolveInSource(s.model_file));
  const std::vector<Scenario> sc = makeScenarios(nominal, s, 1.0, s.ensemble);
  ASSERT_EQ(sc.size(), 3u + 3u);
  for (int k = 0; k < 3; ++k) {
    const Scenario& d = sc[3 + k];
    EXPECT_EQ(d.member, -1 - k);
    EXPECT_EQ(d.speed, 1.0);
    ASSERT_EQ(d.disturbances.size(), 1u);
    EXPECT_EQ(d.label, "v=1.00 " + sim::disturbanceText(s.disturbances[k]));
    EXPECT_EQ(sim::modelHash(d.model), sim::modelHash(nominal));  // the nominal model
    EXPECT_EQ(d.initial.drop_height, s.initial.drop_height);
  }
  for (int m = 0; m < 3; ++m) EXPECT_TRUE(sc[m].disturbances.empty());
  // Without an ensemble: the nominal scenario, then the disturbed ones.
  s.ensemble.members = 0;
  EXPECT_EQ(makeScenarios(nominal, s, 0.5, s.ensemble).size(), 4u);
}

TEST(DisturbanceStudyTest, ADisturbedScenarioIsScoredOnItsDisturbedRun) {
  // The committed 0.5 m/s library gait (the baseline falls within 2 s).
  const std::string gait = "results/gait_library_period_one/v_0.50/best_params.yaml";
  const Study s = parseStudy(kDisturbed + "start: " + gait + "\n", "disturbed.yaml", sourceResolver());
  const sim::ModelParams nominal = sim::loadModelParams(resolveInSource(s.model_file));
  const controller::FsmParams start = controller::readFsmParams(resolveInSource(s.start_file));
  std::vector<Scenario> sc = makeScenarios(nominal, s, 0.5, s.ensemble);
  sc.resize(2);  // the nominal run and the 3 N·s push at 1 s
  const CandidateEvaluator ev(s, start, sc);
  const std::vector<CandidateScore> scores = ev.evaluate({start});
  ASSERT_EQ(scores.size(), 1u);
  ASSERT_EQ(scores[0].scenarios.size(), 2u);
  const ScenarioScore& plain = scores[0].scenarios[0];
  const ScenarioScore& pushed = scores[0].scenarios[1];
  EXPECT_EQ(pushed.label, sc[1].label);
  EXPECT_FALSE(plain.failed) << plain.reason;
  // A 3 N·s forward push is 0.23 m/s on 13.26 kg: the gait survives it,
  // and the scored hops after it are faster than the undisturbed run's.
  EXPECT_FALSE(pushed.failed) << pushed.reason;
  EXPECT_GT(pushed.metrics.mean_speed, plain.metrics.mean_speed + 0.02)
      << pushed.metrics.mean_speed << " vs " << plain.metrics.mean_speed;
  EXPECT_NE(pushed.cost, plain.cost);
  // Reduced with the ensemble's rule (mean).
  EXPECT_DOUBLE_EQ(scores[0].cost, 0.5 * (plain.cost + pushed.cost));
}

/// A made-up run at 1 m/s: hops of 0.4 s from t = 0.2 s with the given speeds,
/// and one push applied over [push_start, push_start + 0.01].
sim::RunSummary madeUpRun(const std::vector<double>& speeds, double push_start) {
  sim::RunSummary r;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    sim::HopRecord h;
    h.touchdown = 0.2 + 0.4 * k;
    h.next_touchdown = h.touchdown + 0.4;
    h.forward_speed = speeds[k];
    r.hops.push_back(h);
  }
  sim::AppliedDisturbance a;
  a.disturbance.push = sim::standardPush();
  a.applied = std::isfinite(push_start);
  a.start = push_start;
  a.end = push_start + 0.01;
  r.disturbances.push_back(a);
  return r;
}

TEST(PushRecoveryTest, JudgesTheHopsFromTheRecoveryOn) {
  PushRecoverySpec spec;
  spec.recovery_hops = 3;
  spec.judged_hops = 4;
  spec.speed_tolerance = 0.1;
  // Hops touch down at 0.2, 0.6, 1.0, ...; the push at 0.45 s: hop 1 after
  // it is the one at 0.6 s (index 1), the judged hops start at index 4.
  std::vector<double> v = {1.0, 1.3, 1.2, 1.15, 1.05, 0.95, 1.08, 1.02};
  PushRecovery r = judgePushRecovery(madeUpRun(v, 0.45), 1.0, spec);
  EXPECT_TRUE(r.pass) << r.reason;
  EXPECT_EQ(r.first_hop, 1);
  EXPECT_EQ(r.first_judged, 4);
  EXPECT_EQ(r.judged, 4);
  EXPECT_NEAR(worstSpeedError(madeUpRun(v, 0.45), 1.0, 1), 0.3, 1e-12);  // from hop 1 on
  EXPECT_TRUE(std::isnan(worstSpeedError(madeUpRun(v, 0.45), 1.0, 8)));
  EXPECT_NEAR(r.worst_error, 0.08, 1e-12);
  // One judged hop 0.12 m/s off fails, and says by how much.
  v[6] = 0.88;
  r = judgePushRecovery(madeUpRun(v, 0.45), 1.0, spec);
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.reason.find("0.120 m/s from the desired speed"), std::string::npos) << r.reason;
  // A hop still recovering (index 3) may be off.
  v[6] = 1.08;
  v[3] = 1.5;
  EXPECT_TRUE(judgePushRecovery(madeUpRun(v, 0.45), 1.0, spec).pass);
  // Too few hops after the recovery to judge.
  spec.judged_hops = 5;
  r = judgePushRecovery(madeUpRun(v, 0.45), 1.0, spec);
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.reason.find("only 4 complete hops"), std::string::npos) << r.reason;
  // A push that never fired, and a fall.
  spec.judged_hops = 4;
  r = judgePushRecovery(madeUpRun(v, NAN), 1.0, spec);
  EXPECT_FALSE(r.pass);
  EXPECT_NE(r.reason.find("never started"), std::string::npos);
  sim::RunSummary fell = madeUpRun(v, 0.45);
  fell.end = sim::EndReason::kFell;
  fell.detail = "body pitch 1.2 rad beyond ±1";
  r = judgePushRecovery(fell, 1.0, spec);
  EXPECT_FALSE(r.pass);
  EXPECT_EQ(r.reason, "fell: body pitch 1.2 rad beyond ±1");
}

TEST(PushRecoveryTest, ALibraryGaitSurvivesASmallPushAndNotALargeOne) {
  // The committed 0.5 m/s gait of the period-one library tracks within
  // 0.005 m/s RMS and returns from ±0.1 m/s offsets (issue 17). 9 s from a
  // drop, the push in mid-flight after 3 s, 8 hops to recover, then at
  // least 4 hops (the run has about 14 after the push) within 0.1 m/s.
  const sim::ModelParams model =
      sim::loadModelParams(resolveInSource("studies/models/kenken.yaml"));
  const controller::FsmParams best = controller::readFsmParams(
      resolveInSource("results/gait_library_period_one/v_0.50/best_params.yaml"));
  sim::InitialCondition drop;
  PushRecoverySpec spec;
  spec.push = sim::parsePush("standard,after=3,jx=0.5", "test");  // 0.04 m/s
  const PushRecovery small = runPushRecovery(model, best, 0.5, 9.0, drop, spec);
  EXPECT_TRUE(small.pass) << small.reason;
  EXPECT_TRUE(small.applied);
  EXPECT_GE(small.push_start, 3.0);
  EXPECT_GE(small.judged, 4);
  EXPECT_LE(small.worst_error, 0.1);
  // 15 N·s is 1.1 m/s: three times the gait's own speed, in one flight.
  spec.push = sim::parsePush("standard,after=3,jx=15", "test");
  const PushRecovery large = runPushRecovery(model, best, 0.5, 9.0, drop, spec);
  EXPECT_FALSE(large.pass);
  EXPECT_TRUE(large.applied);
  EXPECT_FALSE(large.reason.empty());
  // The same run twice gives the same verdict and numbers.
  const PushRecovery again = runPushRecovery(model, best, 0.5, 9.0, drop, spec);
  EXPECT_EQ(again.reason, large.reason);
  EXPECT_EQ(again.push_start, large.push_start);
}

}  // namespace
}  // namespace hoptune::optimize
