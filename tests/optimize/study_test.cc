// Tests of study.h: the strict study reader refuses every kind of bad study
// text with a StudyError that names the origin, the key path and the
// offending value or the valid values (table-driven), and toYaml writes the
// resolved study so that parseStudy(toYaml(s)) reproduces it exactly, with
// every default filled in. Nothing here simulates.
#include "optimize/study.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/fsm_params.h"
#include "optimize/study_runner.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

using testing::resolveInSource;
using testing::sourceResolver;

const char kOrigin[] = "tests/optimize/bad_study.yaml";

// A valid study: a name and two tuned keys; everything else defaults.
const char kName[] = "name: probe\n";
const char kParameters[] =
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "  theta_b: {lower: 0.1, upper: 0.3}\n";

std::string valid(const std::string& extra = "") {
  return std::string(kName) + kParameters + extra;
}
std::string withParameters(const std::string& params, const std::string& extra = "") {
  return std::string(kName) + "parameters:\n" + params + extra;
}

TEST(StudyTest, TheBaseOfTheErrorTableIsValid) {
  // Each row below changes one thing of this text; if the base itself were
  // refused, the rows would pass for the wrong reason.
  const Study s = parseStudy(valid(), kOrigin, sourceResolver());
  EXPECT_EQ(s.name, "probe");
  EXPECT_EQ(s.file, kOrigin);
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[0].key, "k_f");
  EXPECT_EQ(s.parameters[1].key, "theta_b");
}

struct BadStudy {
  const char* what;
  std::string text;
  /// Substrings the message must hold, besides the origin.
  std::vector<std::string> expected;
};

// Where a range's upper bound is 100 or more, the rows check only its lower
// bound: study.cc prints 120 as "1.2e+02" today (reported; see
// NumbersInMessagesAndResolvedStudiesAreWrittenPlainly).
std::vector<BadStudy> badStudies() {
  return {
      // Unknown keys, at every level; the message lists the valid keys.
      {"unknown top-level key", valid("colour: red\n"),
       {"'colour'", "is unknown", "valid keys:", "parameters", "algorithm"}},
      {"unknown nested key", valid("algorithm:\n  name: cmaes\n  max_evals: 5\n"),
       {"'algorithm.max_evals'", "is unknown", "max_evaluations"}},
      {"unknown key two levels down", valid("scenario:\n  initial: {drop: 0.1}\n"),
       {"'scenario.initial.drop'", "is unknown", "drop_height"}},
      {"unknown key of a tuned parameter",
       withParameters("  k_f: {lower: 0.03, upper: 0.12, step: 0.1}\n"),
       {"'parameters.k_f.step'", "is unknown", "scale"}},
      {"unknown ensemble key", valid("ensemble: {members: 2, sigma: 0.1}\n"),
       {"'ensemble.sigma'", "is unknown", "members"}},
      // Missing required keys.
      {"missing name", kParameters, {"'name'", "is missing"}},
      {"missing parameters", kName, {"'parameters'", "non-empty map", "k_p"}},
      {"empty parameters", std::string(kName) + "parameters: {}\n",
       {"'parameters'", "non-empty map"}},
      {"missing bound", withParameters("  k_f: {lower: 0.03}\n"),
       {"'parameters.k_f.upper'", "is missing", "[0, 1]"}},
      // Tuned keys that are not tunable FSM parameters.
      {"not an FSM key", withParameters("  k_z: {lower: 0, upper: 1}\n"),
       {"'parameters.k_z'", "is not a tunable FSM parameter", "k_p", "theta_b", "phidot_ext"}},
      {"a 0/1 switch", withParameters("  pitch_two_sided: {lower: 0, upper: 1}\n"),
       {"'parameters.pitch_two_sided'", "is not a tunable FSM parameter"}},
      {"xdot_d (set by scenario.speeds)", withParameters("  xdot_d: {lower: 0, upper: 1}\n"),
       {"'parameters.xdot_d'", "is not a tunable FSM parameter"}},
      // Bounds.
      {"lower == upper", withParameters("  k_f: {lower: 0.1, upper: 0.1}\n"),
       {"'parameters.k_f.upper'", "= 0.1", "must exceed lower = 0.1"}},
      {"lower > upper", withParameters("  k_f: {lower: 0.2, upper: 0.1}\n"),
       {"'parameters.k_f.upper'", "= 0.1", "lower = 0.2"}},
      {"bound outside the key's range", withParameters("  k_f: {lower: -0.5, upper: 0.1}\n"),
       {"'parameters.k_f.lower'", "= -0.5", "outside the valid range [0, 1]"}},
      {"initial outside the bounds",
       withParameters("  k_f: {lower: 0.03, upper: 0.12, initial: 0.5}\n"),
       {"'parameters.k_f.initial'", "= 0.5", "[0.03, 0.12]"}},
      {"log scale with lower = 0", withParameters("  k_f: {lower: 0, upper: 0.12, scale: log}\n"),
       {"'parameters.k_f.lower'", "= 0", "must be > 0 for scale: log"}},
      {"unknown scale", withParameters("  k_f: {lower: 0.03, upper: 0.12, scale: logarithmic}\n"),
       {"'parameters.k_f.scale'", "'logarithmic'", "linear, log"}},
      // Out-of-range and malformed values.
      {"duration out of range", valid("scenario: {duration: 500}\n"),
       {"'scenario.duration'", "= 500", "outside the valid range [1, "}},
      {"duration not a number", valid("scenario: {duration: long}\n"),
       {"'scenario.duration'", "'long'", "is not a number (valid range [1, "}},
      {"window not an integer", valid("scenario: {window: 2.5}\n"),
       {"'scenario.window'", "2.5", "must be an integer"}},
      {"flag neither true nor false", valid("scenario: {warm_start: maybe}\n"),
       {"'scenario.warm_start'", "'maybe'", "true or false"}},
      {"constraint out of range", valid("constraints: {pitch_max: -2}\n"),
       {"'constraints.pitch_max'", "= -2", "[-1.5, inf]"}},
      {"acceptance duration out of range", valid("acceptance: {duration: 0.5}\n"),
       {"'acceptance.duration'", "= 0.5", "outside the valid range [1, "}},
      {"unknown stability method", valid("stability: {method: bisection}\n"),
       {"'stability.method'", "'bisection'", "newton, regression"}},
      {"regression state that is not a section state", valid("stability: {states: [z, speed]}\n"),
       {"'stability.states[1]'", "'speed'", "not a section state", "phid"}},
      {"regression state given twice", valid("stability: {states: [z, xd, z]}\n"),
       {"'stability.states[2]'", "'z'", "given twice"}},
      {"regression amplitude out of range", valid("stability: {amplitude: 20}\n"),
       {"'stability.amplitude'", "= 20", "[1e-06, 10]"}},
      {"regression horizon out of range", valid("stability: {horizon: 0}\n"),
       {"'stability.horizon'", "= 0", "[1, 20]"}},
      {"amplitude ladder that does not ascend", valid("stability: {amplitude: [0.1, 0.05]}\n"),
       {"'stability.amplitude[1]'", "= 0.05", "ascending list", "[1e-06, 10]"}},
      {"amplitude ladder with a word", valid("stability: {amplitude: [0.05, big]}\n"),
       {"'stability.amplitude[1]'", "'big'", "not a number"}},
      {"empty amplitude ladder", valid("stability: {amplitude: []}\n"),
       {"'stability.amplitude'", "must be a number or an ascending list"}},
      {"second cloud not larger", valid("stability: {method: regression, pairs: 12, pairs_undecided: 12}\n"),
       {"'stability.pairs_undecided'", "= 12", "above stability.pairs = 12", "0: off"}},
      {"second cloud negative", valid("stability: {method: regression, pairs_undecided: -3}\n"),
       {"'stability.pairs_undecided'", "-3"}},
      {"section that is not a map", valid("objective: 3\n"), {"'objective'", "must be a map"}},
      {"name with capitals and a blank", std::string("name: My Study\n") + kParameters,
       {"'name'", "'My Study'", "a-z, 0-9"}},
      // Algorithm.
      {"unknown algorithm", valid("algorithm: {name: simplex}\n"),
       {"'algorithm.name'", "'simplex'", "is not one of", "cmaes", "neldermead", "bobyqa",
        "ipopt"}},
      // Speeds.
      {"speeds not a list", valid("scenario: {speeds: 1.0}\n"),
       {"'scenario.speeds'", "non-empty list", "[-3, 3]"}},
      {"speeds empty", valid("scenario: {speeds: []}\n"),
       {"'scenario.speeds'", "non-empty list"}},
      {"speed out of range", valid("scenario: {speeds: [1.0, 5]}\n"),
       {"'scenario.speeds[1]'", "= 5", "[-3, 3]"}},
      {"speed not a number", valid("scenario: {speeds: [0.5, fast]}\n"),
       {"'scenario.speeds[1]'", "is not a number"}},
      // Duplicates.
      {"duplicate top-level key", valid("name: again\n"), {"'name'", "is given twice"}},
      {"duplicate tuned key",
       withParameters("  k_f: {lower: 0.03, upper: 0.12}\n  k_f: {lower: 0.04, upper: 0.1}\n"),
       {"'parameters.k_f'", "is given twice"}},
      {"duplicate nested key", valid("algorithm:\n  seed: 1\n  seed: 2\n"),
       {"'algorithm.seed'", "is given twice"}},
      // Ensemble model fields.
      {"unknown ensemble model field",
       valid("ensemble:\n  members: 2\n  relative: {body.weight: 0.1}\n"),
       {"'ensemble.relative.body.weight'", "is not a model field", "body.mass"}},
      {"unknown held-out model field", valid("held_out:\n  relative: {leg.springiness: 0.1}\n"),
       {"'held_out.relative.leg.springiness'", "is not a model field"}},
      {"ensemble half-width out of range", valid("ensemble:\n  relative: {body.mass: 0.9}\n"),
       {"'ensemble.relative.body.mass'", "= 0.9", "[0, 0.5]"}},
      {"unknown ensemble reduction", valid("ensemble: {reduce: median}\n"),
       {"'ensemble.reduce'", "'median'", "mean, worst"}},
      {"ensemble too large", valid("ensemble: {members: 65}\n"),
       {"'ensemble.members'", "= 65", "[0, 64]"}},
      // Data files.
      {"start set that cannot be read", valid("start: studies/no_such_start.yaml\n"),
       {"'start'", "studies/no_such_start.yaml", "cannot be used"}},
      {"model that cannot be read", valid("model: studies/models/no_such_model.yaml\n"),
       {"'model'", "studies/models/no_such_model.yaml", "cannot be used"}},
      // Not a study at all.
      {"a list, not a map", "- a\n- b\n", {"must be a YAML map"}},
      {"not YAML", "name: [unclosed\n", {"not valid YAML"}},
  };
}

TEST(StudyTest, BadStudyTextsAreRefusedWithTheOriginKeyAndValue) {
  for (const BadStudy& c : badStudies()) {
    SCOPED_TRACE(std::string(c.what) + ":\n" + c.text);
    try {
      parseStudy(c.text, kOrigin, sourceResolver());
      ADD_FAILURE() << "accepted: " << c.what;
    } catch (const StudyError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(kOrigin, 0), 0u) << "message does not start with the origin: " << msg;
      for (const std::string& s : c.expected)
        EXPECT_NE(msg.find(s), std::string::npos) << "missing \"" << s << "\" in: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw something other than StudyError: " << e.what();
    }
  }
}

TEST(StudyTest, LoadStudyNamesTheFileInItsMessages) {
  testing::ScratchDir dir("study-load");
  const std::string path = dir / "bad.yaml";
  testing::writeFile(path, valid("scenario: {window: 1}\n"));
  try {
    loadStudy(path, sourceResolver());
    FAIL() << "window 1 accepted";
  } catch (const StudyError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("'scenario.window' = 1 is outside the valid range [2, "),
              std::string::npos)
        << msg;
  }
  try {
    loadStudy(dir / "missing.yaml", sourceResolver());
    FAIL() << "a missing file loaded";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "missing.yaml"), std::string::npos) << e.what();
  }
  testing::writeFile(path, valid());
  EXPECT_EQ(loadStudy(path, sourceResolver()).file, path);
}

TEST(StudyTest, DefaultsAreFilledInFromTheStructAndTheStartSet) {
  const Study s = parseStudy(valid(), kOrigin, sourceResolver());
  const Study d;  // the in-class defaults, the one source of truth
  const controller::FsmParams start =
      controller::readFsmParams(resolveInSource(d.start_file));
  EXPECT_EQ(s.model_file, d.model_file);
  EXPECT_EQ(s.start_file, d.start_file);
  EXPECT_EQ(s.speeds, d.speeds);
  EXPECT_EQ(s.duration, d.duration);
  EXPECT_EQ(s.window, d.window);
  EXPECT_EQ(s.ensemble.members, d.ensemble.members);
  EXPECT_EQ(s.objective.speed_error, d.objective.speed_error);
  EXPECT_EQ(s.objective.fall_penalty, d.objective.fall_penalty);
  EXPECT_EQ(s.constraints.count(), 0);
  EXPECT_EQ(s.algorithm.name, d.algorithm.name);
  EXPECT_EQ(s.algorithm.max_evaluations, d.algorithm.max_evaluations);
  EXPECT_EQ(s.acceptance.duration, d.acceptance.duration);
  // An omitted initial value is the start set's value (clamped to the bounds).
  EXPECT_EQ(s.parameters[0].initial, start.k_f);
  EXPECT_EQ(s.parameters[1].initial, start.theta_b);
  EXPECT_FALSE(s.parameters[0].log_scale);
  // The start set's k_f lies below these bounds, so the initial is the bound.
  ASSERT_LT(start.k_f, 0.08);
  const Study clamped =
      parseStudy(withParameters("  k_f: {lower: 0.08, upper: 0.12}\n"
                                "  theta_b: {lower: 0.1, upper: 0.3}\n"),
                 kOrigin, sourceResolver());  // two parameters: the default cmaes needs two
  EXPECT_EQ(clamped.parameters[0].initial, 0.08);

  // The resolved text spells out the defaults.
  const std::string y = toYaml(s);
  EXPECT_NE(y.find("max_evaluations: " + std::to_string(d.algorithm.max_evaluations) + "\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("window: " + std::to_string(d.window) + "\n"), std::string::npos) << y;
  EXPECT_NE(y.find("pitch_max: inf\n"), std::string::npos) << y;  // unconstrained
  EXPECT_NE(y.find("scale: linear"), std::string::npos) << y;
}

/// parseStudy(toYaml(s)) must give back toYaml(s) character for character,
/// and the reparsed study must hold the same values (bitwise: toYaml writes
/// the shortest form that reads back to the same double).
void expectExactRoundTrip(const Study& s) {
  const std::string y = toYaml(s);
  const Study back = parseStudy(y, "resolved.yaml", sourceResolver());
  EXPECT_EQ(toYaml(back), y);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.description, s.description);
  ASSERT_EQ(back.parameters.size(), s.parameters.size());
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    EXPECT_EQ(back.parameters[i].key, s.parameters[i].key);
    EXPECT_EQ(back.parameters[i].lower, s.parameters[i].lower);
    EXPECT_EQ(back.parameters[i].upper, s.parameters[i].upper);
    EXPECT_EQ(back.parameters[i].initial, s.parameters[i].initial);
    EXPECT_EQ(back.parameters[i].log_scale, s.parameters[i].log_scale);
  }
  EXPECT_EQ(back.speeds, s.speeds);
  EXPECT_EQ(back.ensemble.relative, s.ensemble.relative);
  EXPECT_EQ(back.ensemble.seed, s.ensemble.seed);
  EXPECT_EQ(back.held_out.relative, s.held_out.relative);
  EXPECT_EQ(back.algorithm.seed, s.algorithm.seed);
  EXPECT_EQ(back.constraints.pitch_max, s.constraints.pitch_max);
  EXPECT_EQ(back.acceptance.pitch_min, s.acceptance.pitch_min);
}

TEST(StudyTest, ToYamlRoundTripsTheRegressionSettings) {
  const Study s = parseStudy(
      valid("stability: {method: regression, amplitude: 0.05, pairs: 7, seed: 9, lead: 2, "
            "strides: 3, horizon: 4, min_explained: 0, orbit: 5, states: [xd, phi]}\n"),
      kOrigin, sourceResolver());
  const poincare::RegressionOptions& g = s.stability.regression;
  EXPECT_EQ(g.amplitude, 0.05);
  EXPECT_EQ(g.pairs, 7);
  EXPECT_EQ(g.lead, 2);
  EXPECT_EQ(g.strides, 3);
  EXPECT_EQ(g.horizon, 4);
  EXPECT_EQ(g.min_explained, 0.0);
  EXPECT_EQ(g.states, (std::vector<std::string>{"xd", "phi"}));
  expectExactRoundTrip(s);
}

TEST(StudyTest, AnAmplitudeLadderRoundTrips) {
  const Study s = parseStudy(valid("stability: {method: regression, amplitude: [0.05, 0.1, 0.2]}\n"),
                             kOrigin, sourceResolver());
  EXPECT_EQ(s.stability.amplitudes, (std::vector<double>{0.05, 0.1, 0.2}));
  EXPECT_EQ(s.stability.regression.amplitude, 0.05);
  expectExactRoundTrip(s);
  EXPECT_EQ(gaitStabilityOptions(s, false).amplitudes, s.stability.amplitudes);
  // A one-entry list is the plain amplitude.
  const Study one = parseStudy(valid("stability: {method: regression, amplitude: [0.05]}\n"),
                               kOrigin, sourceResolver());
  EXPECT_TRUE(one.stability.amplitudes.empty());
  EXPECT_EQ(one.stability.regression.amplitude, 0.05);
}

TEST(StudyTest, ASecondCloudForUndecidedVerdictsRoundTrips) {
  const Study s = parseStudy(valid("stability: {method: regression, pairs: 12, pairs_undecided: 24}\n"),
                             kOrigin, sourceResolver());
  EXPECT_EQ(s.stability.pairs_undecided, 24);
  EXPECT_EQ(gaitStabilityOptions(s, false).pairs_undecided, 24);
  EXPECT_NE(toYaml(s).find("pairs_undecided: 24"), std::string::npos);
  expectExactRoundTrip(s);
  // Off by default, and then not written (a study's hash is what it was).
  const Study off = parseStudy(valid("stability: {method: regression, pairs: 12}\n"), kOrigin,
                               sourceResolver());
  EXPECT_EQ(off.stability.pairs_undecided, 0);
  EXPECT_EQ(toYaml(off).find("pairs_undecided"), std::string::npos);
}

// Issue 21 item 3: a study's report ends an analysis that finds no cycle,
// saying so; stability.stop_without_cycle: false keeps the whole analysis.
TEST(StudyTest, StopWithoutCycleIsOnByDefaultAndWrittenOnlyWhenOff) {
  const Study on = parseStudy(valid(), kOrigin, sourceResolver());
  EXPECT_TRUE(on.stability.stop_without_cycle);
  EXPECT_TRUE(gaitStabilityOptions(on, true).stop_without_cycle);
  EXPECT_EQ(gaitStabilityOptions(on, true).residual_max, on.stability.residual_max);
  EXPECT_EQ(toYaml(on).find("stop_without_cycle"), std::string::npos);  // hash unchanged
  const Study off = parseStudy(valid("stability: {stop_without_cycle: false, residual_max: 0.01}\n"),
                               kOrigin, sourceResolver());
  EXPECT_FALSE(off.stability.stop_without_cycle);
  EXPECT_FALSE(gaitStabilityOptions(off, true).stop_without_cycle);
  EXPECT_EQ(gaitStabilityOptions(off, true).residual_max, 0.01);
  EXPECT_NE(toYaml(off).find("stop_without_cycle: false"), std::string::npos);
  EXPECT_FALSE(parseStudy(toYaml(off), kOrigin, sourceResolver()).stability.stop_without_cycle);
  EXPECT_THROW(parseStudy(valid("stability: {stop_without_cycle: 3}\n"), kOrigin, sourceResolver()),
               StudyError);
}

TEST(StudyTest, ToYamlRoundTripsAMinimalStudy) {
  expectExactRoundTrip(parseStudy(valid(), kOrigin, sourceResolver()));
}

TEST(StudyTest, ToYamlRoundTripsAStudyWithEverySectionSet) {
  const std::string text = std::string(kName) +
      "description: \"every section, values that are not short in binary\"\n"
      "model: studies/models/kenken.yaml\n"
      "start: studies/fsm_baseline.yaml\n"
      "parameters:\n"
      "  k_p: {lower: 0.001, upper: 0.1, initial: 0.0123456789012345678, scale: log}\n"
      "  k_f: {lower: 0.03, upper: 0.12, initial: 0.1, scale: linear}\n"
      "  theta_b: {lower: -0.3333333333333333, upper: 0.3}\n"
      "scenario:\n"
      "  speeds: [0.5, 1, 1.25]\n"
      "  warm_start: false\n"
      "  duration: 7.5\n"
      "  window: 5\n"
      "  initial: {drop_height: 0.07, leg_length: 0.47, forward_speed: 0.3}\n"
      "ensemble:\n"
      "  members: 4\n"
      "  seed: 4294967295\n"
      "  include_nominal: false\n"
      "  reduce: worst\n"
      "  drop_height: 0.02\n"
      "  forward_speed: 0.1\n"
      "  relative: {body.mass: 0.1, hydraulics.bulk_modulus: 0.3}\n"
      "held_out:\n"
      "  members: 3\n"
      "  relative: {leg.spring_stiffness: 0.2}\n"
      "objective: {speed_error: 3, period: 1, period_target: 0.45, apex_height: 2,\n"
      "            apex_target: 0.6, pitch: 0.5, cost_of_transport: 0.01,\n"
      "            energy_per_hop: 0.2, stability: 4, fall_penalty: 1000}\n"
      "stability: {accuracy: 1e-10, settle: 20, epsilon: 1e-6, newton: 3,\n"
      "            no_cycle_radius: 3, residual_max: 1e-4}\n"
      "constraints: {pitch_max: 0.6, pitch_min: -inf, leg_angle_max: 0.35, current_max: 0.009}\n"
      "algorithm: {name: neldermead, max_evaluations: 200, seed: 17, initial_step: 0.25,\n"
      "            population: 6, x_tolerance: 1e-5, f_tolerance: 1e-7,\n"
      "            penalty_weight: 50, fd_step: 0.01}\n"
      "acceptance: {duration: 12, speed_error_max: 0.05, speed_rms_max: 0.1, pitch_max: 0.5,\n"
      "             pitch_min: -0.4, period_min: 0.3, period_max: 0.7,\n"
      "             spectral_radius_max: 0.9, reproduce_abs: 1e-5, reproduce_rel: 1e-4}\n";
  const Study s = parseStudy(text, kOrigin, sourceResolver());
  // The values were read, not defaulted (a few spot checks per section).
  EXPECT_EQ(s.parameters[0].initial, 0.0123456789012345678);
  EXPECT_TRUE(s.parameters[0].log_scale);
  EXPECT_EQ(s.parameters[2].lower, -0.3333333333333333);
  EXPECT_EQ(s.speeds, (std::vector<double>{0.5, 1, 1.25}));
  EXPECT_EQ(s.ensemble.seed, 4294967295u);
  EXPECT_EQ(s.ensemble.reduce, EnsembleSpec::Reduce::kWorst);
  EXPECT_EQ(s.ensemble.relative.at("hydraulics.bulk_modulus"), 0.3);
  EXPECT_EQ(s.held_out.members, 3);
  EXPECT_EQ(s.constraints.count(), 3);  // pitch_min: -inf is unconstrained
  EXPECT_EQ(s.algorithm.name, "neldermead");
  EXPECT_EQ(s.acceptance.spectral_radius_max, 0.9);
  expectExactRoundTrip(s);
}

TEST(StudyTest, ToYamlRoundTripsAHandBuiltStudy) {
  // Values that no YAML text gave: the writer alone must make them exact.
  Study s = parseStudy(valid(), kOrigin, sourceResolver());
  s.parameters[0].lower = 0.1 / 3;  // 0.033333333333333333 (17 digits needed)
  s.parameters[0].initial = 0.0700000000000000067;
  s.duration = 1.0 + 1e-15;
  s.acceptance.reproduce_rel = 2.5e-7;
  s.ensemble.relative["contact.friction"] = 0.125;
  expectExactRoundTrip(s);
}

// Regression test (fixed in src/optimize/study.cc toYaml): the description is written
// between double quotes without escaping, so a description holding '"' or
// '\' produces a study.yaml that parseStudy refuses (and that hoptune check
// then cannot read).
TEST(StudyTest, ToYamlRoundTripsADescriptionWithQuotesAndBackslashes) {
  Study s = parseStudy(valid(), kOrigin, sourceResolver());
  s.description = "the \"fast\" set, C:\\runs\\a";
  expectExactRoundTrip(s);
}

// BUG (reported, src/optimize/study.cc num()): the "shortest form that reads
// back" loop takes the first precision p at which ostream's %g form reads
// back, and %g switches to an exponent once the exponent reaches p: 120 is
// written "1.2e+02", 100 "1e+02", 10 "1e+01". Messages then read "valid
// range [1, 1.2e+02]" and study.yaml records "speed_error: 1e+01". Enable
// once num() writes integral values plainly.
TEST(StudyTest, NumbersInMessagesAndResolvedStudiesAreWrittenPlainly) {
  try {
    parseStudy(valid("scenario: {duration: 500}\n"), kOrigin, sourceResolver());
    ADD_FAILURE() << "duration 500 accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("[1, 120]"), std::string::npos) << e.what();
  }
  Study s = parseStudy(valid(), kOrigin, sourceResolver());
  s.objective.speed_error = 10;
  s.objective.fall_penalty = 100;
  const std::string y = toYaml(s);
  EXPECT_NE(y.find("  speed_error: 10\n"), std::string::npos) << y;
  EXPECT_NE(y.find("  fall_penalty: 100\n"), std::string::npos) << y;
}

// Regression test (fixed in src/optimize/study.cc, scenario.speeds): a speed that is not
// a number is refused without naming the value or the valid range, unlike
// every other key.
TEST(StudyTest, ASpeedThatIsNotANumberIsNamedWithTheValidRange) {
  try {
    parseStudy(valid("scenario: {speeds: [0.5, fast]}\n"), kOrigin, sourceResolver());
    ADD_FAILURE() << "speed 'fast' accepted";
  } catch (const StudyError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'scenario.speeds[1]' = 'fast'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[-3, 3]"), std::string::npos) << msg;
  }
}

// Regression test (fixed in src/optimize/study.cc): these studies load, then
// `hoptune study` fails in runSearch with std::invalid_argument after
// writing study.yaml: fd_step = 0.5 (study.h documents (0, 0.5], the search
// wants (0, 0.5)), CMA-ES on one parameter (SimTK's CMAES needs n >= 2), a
// CMA-ES population of 1, and a budget below the population.
TEST(StudyTest, StudiesTheSearchWouldRefuseAreRefusedWhenRead) {
  const std::vector<BadStudy> cases = {
      {"fd_step 0.5", valid("algorithm: {name: ipopt, fd_step: 0.5}\n"), {"'algorithm.fd_step'"}},
      {"cmaes on one parameter",
       withParameters("  k_f: {lower: 0.03, upper: 0.12}\n", "algorithm: {name: cmaes}\n"),
       {"'algorithm.name'", "cmaes"}},
      {"cmaes population 1", valid("algorithm: {name: cmaes, population: 1}\n"),
       {"'algorithm.population'"}},
      {"budget below the population",
       valid("algorithm: {name: cmaes, population: 8, max_evaluations: 4}\n"),
       {"'algorithm.max_evaluations'"}},
  };
  for (const BadStudy& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parseStudy(c.text, kOrigin, sourceResolver());
      ADD_FAILURE() << "accepted: " << c.what;
    } catch (const StudyError& e) {
      for (const std::string& x : c.expected)
        EXPECT_NE(std::string(e.what()).find(x), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace hoptune::optimize

namespace hoptune::optimize {
namespace {

TEST(StudyTest, SpectralRadiusExceptNamesStudySpeedsAndRoundTrips) {
  const Study s = parseStudy(
      valid("scenario: {speeds: [0.5, 1.0, 1.5]}\n"
            "acceptance: {spectral_radius_max: 1.0, spectral_radius_except: [1.5]}\n"),
      kOrigin, sourceResolver());
  EXPECT_EQ(s.acceptance.spectral_radius_except, (std::vector<double>{1.5}));
  EXPECT_TRUE(s.acceptance.radiusRequiredAt(0.5));
  EXPECT_TRUE(s.acceptance.radiusRequiredAt(1.0));
  EXPECT_FALSE(s.acceptance.radiusRequiredAt(1.5));
  expectExactRoundTrip(s);
  // A speed the study does not tune is refused, naming the field and the
  // study's speeds.
  try {
    parseStudy(valid("scenario: {speeds: [0.5, 1.0]}\n"
                     "acceptance: {spectral_radius_except: [1.25]}\n"),
               kOrigin, sourceResolver());
    ADD_FAILURE() << "an exception at a speed outside the study was accepted";
  } catch (const StudyError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("acceptance.spectral_radius_except[0]"), std::string::npos) << m;
    EXPECT_NE(m.find("1.25"), std::string::npos) << m;
    EXPECT_NE(m.find("0.5, 1"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace hoptune::optimize
