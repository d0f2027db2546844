// Tests of candidate_evaluator.h: the ensemble draws of makeScenarios
// (deterministic from the seed, nominal member 0, within the half-widths,
// member k independent of the ensemble size), speedRms on a hand-made run,
// and CandidateEvaluator: a candidate with invalid parameters or one that
// falls is scored as failed with its reason and the fall penalty
// fall_penalty·(2 − t/T) instead of escaping, and a batch scores bitwise the
// same on one and on two OpenMP threads.
//
// Simulated time: about 10 s of Kenken in all (scenarios of 1.2 s; the two
// falling candidates end after about 0.3 s and 0.5 s).
#include "optimize/candidate_evaluator.h"

#include <omp.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "sim/model_params.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

using testing::resolveInSource;
using testing::sourceResolver;

// ---------------------------------------------------------------------------
// Ensemble draws (no simulation).

const char kEnsembleStudy[] =
    "name: ensemble-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "algorithm: {name: bobyqa}\n"  // one parameter: cmaes needs two
    "ensemble:\n"
    "  members: 16\n"
    "  seed: 7\n"
    "  drop_height: 0.02\n"
    "  forward_speed: 0.1\n"
    "  relative: {body.mass: 0.1, leg.spring_stiffness: 0.2, hydraulics.bulk_modulus: 0.3}\n";

Study ensembleStudy() { return parseStudy(kEnsembleStudy, "ensemble.yaml", sourceResolver()); }

sim::ModelParams nominalModel(const Study& s) {
  return sim::loadModelParams(resolveInSource(s.model_file));
}

std::map<std::string, double> fieldValues(sim::ModelParams m) {
  std::map<std::string, double> v;
  for (const std::string& name : sim::modelFieldNames()) v[name] = *sim::findModelField(m, name);
  return v;
}

/// Everything a scenario is, as text with exact (hex) doubles.
std::string describe(const Scenario& sc) {
  std::ostringstream os;
  os << std::hexfloat << sc.label << " speed " << sc.speed << " member " << sc.member << " drop "
     << sc.initial.drop_height << " leg " << sc.initial.leg_length << " xdot "
     << sc.initial.forward_speed;
  for (const auto& [k, v] : fieldValues(sc.model)) os << " " << k << "=" << v;
  return os.str();
}

TEST(StudyEnsembleTest, MembersAreDeterministicFromTheSeed) {
  const Study s = ensembleStudy();
  const sim::ModelParams nominal = nominalModel(s);
  const std::vector<Scenario> a = makeScenarios(nominal, s, 1.0, s.ensemble);
  const std::vector<Scenario> b = makeScenarios(nominal, s, 1.0, s.ensemble);
  ASSERT_EQ(a.size(), 16u);
  ASSERT_EQ(b.size(), 16u);
  for (size_t m = 0; m < a.size(); ++m) {
    EXPECT_EQ(describe(a[m]), describe(b[m])) << "member " << m;
    EXPECT_EQ(a[m].member, static_cast<int>(m));
    EXPECT_EQ(a[m].speed, 1.0);
    EXPECT_EQ(a[m].label, "v=1.00 m" + std::to_string(m));
  }
  // Another seed draws other members (all of them: the streams are hashed).
  EnsembleSpec other = s.ensemble;
  other.seed = 8;
  const std::vector<Scenario> c = makeScenarios(nominal, s, 1.0, other);
  for (size_t m = 1; m < a.size(); ++m) EXPECT_NE(describe(a[m]), describe(c[m])) << "member " << m;
}

TEST(StudyEnsembleTest, MemberZeroIsTheNominalModelWhenIncluded) {
  const Study s = ensembleStudy();
  ASSERT_TRUE(s.ensemble.include_nominal);  // the default
  const sim::ModelParams nominal = nominalModel(s);
  const std::vector<Scenario> sc = makeScenarios(nominal, s, 1.0, s.ensemble);
  EXPECT_EQ(fieldValues(sc[0].model), fieldValues(nominal));
  EXPECT_EQ(sim::modelHash(sc[0].model), sim::modelHash(nominal));
  EXPECT_EQ(sc[0].initial.drop_height, s.initial.drop_height);
  EXPECT_EQ(sc[0].initial.forward_speed, s.initial.forward_speed);
  // Every other member is perturbed.
  for (size_t m = 1; m < sc.size(); ++m)
    EXPECT_NE(sim::modelHash(sc[m].model), sim::modelHash(nominal)) << "member " << m;

  EnsembleSpec without = s.ensemble;
  without.include_nominal = false;
  const std::vector<Scenario> w = makeScenarios(nominal, s, 1.0, without);
  EXPECT_NE(sim::modelHash(w[0].model), sim::modelHash(nominal));
  // Member k ≥ 1 does not depend on whether member 0 is the nominal one.
  for (size_t m = 1; m < sc.size(); ++m) EXPECT_EQ(describe(w[m]), describe(sc[m]));

  // No ensemble: one nominal scenario.
  EnsembleSpec none;
  const std::vector<Scenario> one = makeScenarios(nominal, s, 0.5, none);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].label, "v=0.50");
  EXPECT_EQ(one[0].speed, 0.5);
  EXPECT_EQ(sim::modelHash(one[0].model), sim::modelHash(nominal));
}

TEST(StudyEnsembleTest, PerturbationsStayWithinTheHalfWidths) {
  const Study s = ensembleStudy();
  const sim::ModelParams nominal = nominalModel(s);
  const std::map<std::string, double> v0 = fieldValues(nominal);
  const std::vector<Scenario> sc = makeScenarios(nominal, s, 1.0, s.ensemble);
  std::map<std::string, double> largest, smallest;
  for (size_t m = 1; m < sc.size(); ++m) {
    SCOPED_TRACE("member " + std::to_string(m));
    for (const auto& [field, value] : fieldValues(sc[m].model)) {
      const auto hw = s.ensemble.relative.find(field);
      if (hw == s.ensemble.relative.end()) {
        EXPECT_EQ(value, v0.at(field)) << field << " is not in the ensemble but changed";
        continue;
      }
      // v = v0 (1 + h r), r ∈ [−1, 1): |v/v0 − 1| ≤ h up to the rounding of
      // one product and one quotient (a few 1e-16, allowed as 1e-12).
      const double rel = value / v0.at(field) - 1.0;
      EXPECT_LE(std::abs(rel), hw->second + 1e-12) << field;
      largest[field] = std::max(largest[field], rel / hw->second);  // map default 0
      smallest[field] = std::min(smallest[field], rel / hw->second);
    }
    EXPECT_GE(sc[m].initial.drop_height, std::max(0.0, s.initial.drop_height - 0.02));
    EXPECT_LE(sc[m].initial.drop_height, s.initial.drop_height + 0.02);
    EXPECT_LE(std::abs(sc[m].initial.forward_speed - s.initial.forward_speed), 0.1 + 1e-15);
    EXPECT_EQ(sc[m].initial.leg_length, s.initial.leg_length);  // not perturbed
  }
  // The draws use the width: with 15 uniform draws per field, both signs
  // and a deviation beyond half the width occur (checked for this seed; the
  // draws are deterministic, so this cannot flicker).
  for (const auto& [field, hw] : s.ensemble.relative) {
    EXPECT_GT(largest[field], 0.5) << field;
    EXPECT_LT(smallest[field], -0.5) << field;
  }
}

TEST(StudyEnsembleTest, MemberKDoesNotDependOnTheNumberOfMembers) {
  const Study s = ensembleStudy();
  const sim::ModelParams nominal = nominalModel(s);
  EnsembleSpec few = s.ensemble, many = s.ensemble;
  few.members = 3;
  many.members = 40;
  const std::vector<Scenario> a = makeScenarios(nominal, s, 1.0, few);
  const std::vector<Scenario> b = makeScenarios(nominal, s, 1.0, many);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 40u);
  for (size_t m = 0; m < a.size(); ++m) EXPECT_EQ(describe(a[m]), describe(b[m])) << "member " << m;
}

// ---------------------------------------------------------------------------
// speedRms on a hand-made run.

TEST(StudyEvaluatorTest, SpeedRmsUsesTheLastWindowHops) {
  sim::RunSummary run;
  for (double v : {5.0, 1.0, 2.0, 4.0}) {
    sim::HopRecord h;
    h.forward_speed = v;
    run.hops.push_back(h);
  }
  // Last three hops against 2 m/s: errors −1, 0, 2 → √(5/3).
  EXPECT_DOUBLE_EQ(speedRms(run, 2.0, 3), std::sqrt(5.0 / 3.0));
  // A window longer than the run uses every hop: errors 3, −1, 0, 2 → √(14/4).
  EXPECT_DOUBLE_EQ(speedRms(run, 2.0, 10), std::sqrt(14.0 / 4.0));
  EXPECT_TRUE(std::isnan(speedRms(sim::RunSummary{}, 1.0, 4)));
}

// ---------------------------------------------------------------------------
// The evaluator on Kenken.

// r_0's bounds reach below the four-bar's reach [l, 3 l] = [0.18, 0.54] m,
// so u = 0 gives an invalid set; theta_b's bounds are its whole valid range,
// and either end makes the baseline fall within half a second (nose down at
// θ_b = −0.5 after about 0.28 s, the controller's FALLEN after about 0.48 s
// at θ_b = +0.5). 1.2 s leaves the baseline two scored hops.
const char kEvaluatorStudy[] =
    "name: evaluator-probe\n"
    "parameters:\n"
    "  r_0: {lower: 0.1, upper: 0.5}\n"
    "  theta_b: {lower: -0.5, upper: 0.5}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "constraints: {pitch_max: 0.6}\n"
    "objective: {speed_error: 3, period: 2, period_target: 0.5, apex_height: 0, pitch: 0.5,\n"
    "            cost_of_transport: 0, energy_per_hop: 0, stability: 0, fall_penalty: 100}\n";

class StudyEvaluatorKenkenTest : public ::testing::Test {
 protected:
  StudyEvaluatorKenkenTest()
      : study_(parseStudy(kEvaluatorStudy, "evaluator.yaml", sourceResolver())),
        model_(sim::loadModelParams(resolveInSource(study_.model_file))),
        start_(controller::readFsmParams(resolveInSource(study_.start_file))) {}

  /// The start set with the tuned keys at unit-box point u.
  controller::FsmParams at(const std::vector<double>& u) const {
    return applyValues(study_, start_, toPhysical(study_, u));
  }
  std::vector<double> initialUnit() const {
    return toUnit(study_, {study_.parameters[0].initial, study_.parameters[1].initial});
  }
  controller::FsmParams baseline() const { return at(initialUnit()); }
  controller::FsmParams invalidReach() const { return at({0.0, initialUnit()[1]}); }
  controller::FsmParams thetaB(double u) const { return at({initialUnit()[0], u}); }

  Study study_;
  sim::ModelParams model_;
  controller::FsmParams start_;
};

TEST_F(StudyEvaluatorKenkenTest, InvalidParametersAreAFailedCandidateNotAnException) {
  const controller::FsmParams bad = invalidReach();
  ASSERT_EQ(bad.r_0, 0.1);  // u = 0 is the lower bound
  ASSERT_THROW(controller::validate(bad), controller::ParamError);
  const CandidateEvaluator ev(study_, start_, makeScenarios(model_, study_, 1.0, study_.ensemble));
  std::vector<CandidateScore> out;
  ASSERT_NO_THROW(out = ev.evaluate({bad}));
  ASSERT_EQ(out.size(), 1u);
  const CandidateScore& c = out[0];
  EXPECT_TRUE(c.failed);
  EXPECT_NE(c.reason.find("v=1.00: invalid parameters"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("r_0"), std::string::npos) << c.reason;
  // Rejected before simulating: t = 0, the largest fall cost 2·fall_penalty.
  EXPECT_EQ(c.cost, 2 * study_.objective.fall_penalty);
  ASSERT_EQ(c.constraints.size(), 1u);
  EXPECT_GT(c.constraints[0], 0) << "a failed candidate must violate every constraint";
  ASSERT_EQ(c.scenarios.size(), 1u);
  EXPECT_TRUE(c.scenarios[0].failed);
}

TEST_F(StudyEvaluatorKenkenTest, AFallCostsFallPenaltyTimesTwoMinusTheSurvivedFraction) {
  const CandidateEvaluator ev(study_, start_, makeScenarios(model_, study_, 1.0, study_.ensemble));
  const std::vector<CandidateScore> out = ev.evaluate({thetaB(0.0), thetaB(1.0), baseline()});
  const double fp = study_.objective.fall_penalty;
  const double T = study_.duration;
  double survived[2];
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i == 0 ? "theta_b = -0.5" : "theta_b = +0.5");
    const CandidateScore& c = out[i];
    ASSERT_TRUE(c.failed);
    EXPECT_NE(c.reason.find("fell"), std::string::npos) << c.reason;
    const double t = c.scenarios[0].metrics.duration;  // simulated until the fall
    survived[i] = t;
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, T);
    // Same expression as the evaluator: equal to rounding (DOUBLE_EQ, 4 ulp).
    EXPECT_DOUBLE_EQ(c.cost, fp * (2.0 - t / T));
    EXPECT_GT(c.cost, fp);
    EXPECT_GT(c.constraints[0], 0);
  }
  // Surviving longer is better, and any fall is worse than the hopping baseline.
  ASSERT_NE(survived[0], survived[1]);
  EXPECT_EQ(survived[0] < survived[1], out[0].cost > out[1].cost);
  const CandidateScore& hop = out[2];
  ASSERT_FALSE(hop.failed) << hop.reason;
  EXPECT_TRUE(hop.reason.empty());
  EXPECT_LT(hop.cost, fp);
  EXPECT_LT(hop.cost, out[0].cost);
  EXPECT_LT(hop.cost, out[1].cost);
  EXPECT_GE(hop.scenarios[0].metrics.hops, study_.window);
  // The cost is the weighted sum of the terms with nonzero weight.
  const Terms& t = hop.scenarios[0].terms;
  EXPECT_DOUBLE_EQ(hop.cost, 3 * t.speed_rms + 2 * t.period + 0.5 * t.pitch);
  EXPECT_GT(t.speed_rms, 0);
  EXPECT_GT(t.period, 0);
  EXPECT_GT(t.pitch, 0);
  EXPECT_LT(hop.constraints[0], out[0].constraints[0]);
}

/// Everything of a score, as text with exact (hex) doubles.
std::string describe(const CandidateScore& c) {
  std::ostringstream os;
  os << std::hexfloat << "cost " << c.cost << " failed " << c.failed << " reason '" << c.reason
     << "' g";
  for (double g : c.constraints) os << " " << g;
  for (const ScenarioScore& s : c.scenarios) {
    const sim::GaitMetrics& m = s.metrics;
    os << "\n  " << s.label << " failed " << s.failed << " '" << s.reason << "' cost " << s.cost
       << " rms " << s.terms.speed_rms << " pitch " << s.terms.pitch << " hops " << m.hops
       << " t " << m.duration << " v " << m.mean_speed << " T " << m.mean_period << " phi "
       << m.pitch_min << ".." << m.pitch_max << " E " << m.supply_energy_per_hop << " CoT "
       << m.cost_of_transport << " leg " << s.leg_angle_max << " g";
    for (double g : s.constraints) os << " " << g;
  }
  return os.str();
}

TEST_F(StudyEvaluatorKenkenTest, ABatchScoresTheSameOnOneAndTwoThreads) {
  // Two ensemble members so that the parallel loop runs over candidate ×
  // scenario pairs and the reduction sees scenarios finish out of order.
  Study s = study_;
  s.ensemble.members = 2;
  s.ensemble.relative = {{"body.mass", 0.05}};
  const CandidateEvaluator ev(s, start_, makeScenarios(model_, s, 1.0, s.ensemble));
  const std::vector<controller::FsmParams> batch = {thetaB(1.0), baseline(), invalidReach()};
  const int saved = omp_get_max_threads();
  std::vector<std::string> runs[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<int> calls(batch.size(), 0);
    std::vector<std::string> reported(batch.size());
    const std::vector<CandidateScore> out = ev.evaluate(batch, [&](int i, const CandidateScore& c) {
      ++calls.at(i);
      reported.at(i) = describe(c);
    });
    ASSERT_EQ(out.size(), batch.size());
    for (size_t i = 0; i < out.size(); ++i) {
      EXPECT_EQ(calls[i], 1) << "on_candidate must be called once per candidate";
      EXPECT_EQ(reported[i], describe(out[i])) << "callback and result differ";
      ASSERT_EQ(out[i].scenarios.size(), 2u);
      // Mean reduction (the default) over the two members.
      EXPECT_DOUBLE_EQ(out[i].cost, (out[i].scenarios[0].cost + out[i].scenarios[1].cost) / 2);
      runs[threads - 1].push_back(describe(out[i]));
    }
  }
  omp_set_num_threads(saved);
  EXPECT_NE(runs[0][1].find(" failed 0 "), std::string::npos)
      << "the baseline must hop: " << runs[0][1];
  for (size_t i = 0; i < batch.size(); ++i)
    EXPECT_EQ(runs[0][i], runs[1][i]) << "candidate " << i << " differs between 1 and 2 threads";
}

}  // namespace
}  // namespace hoptune::optimize
