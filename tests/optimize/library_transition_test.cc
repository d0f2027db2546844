// The speed-transition acceptance of a gait library (library_transition.h):
// acceptance.transition is read strictly and written back, and `hoptune
// check` gives it one row that passes when the scheduled run hops through
// and fails when it falls: here a copy of the committed library whose
// 1.0 m/s set places the foot backwards, reached by a ramp.
//
// Simulated time: a 1 s acceptance run of one best set and a 3.5 s
// transition per check; the committed run: 20 s and 30 s.
#include "optimize/library_transition.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "optimize/study.h"
#include "optimize/study_check.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using testing::readFile;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::writeFile;

const char kLibrary[] = "results/gait_library_period_one";

/// A copy of the committed library's results (study, study info and the
/// sets) whose acceptance runs 1 s and holds `transition`.
void copyLibrary(const std::string& dir, const std::string& transition) {
  const std::string from = testing::resolveInSource(kLibrary);
  std::string study = readFile(from + "/study.yaml");
  // The committed entry gives way to the test's.
  if (const size_t t = study.find("  transition: "); t != std::string::npos)
    study.erase(t, study.find('\n', t) + 1 - t);
  const std::string key = "acceptance:\n  duration: 20\n";
  const size_t at = study.find(key);
  ASSERT_NE(at, std::string::npos);
  study.replace(at, key.size(), "acceptance:\n  duration: 1\n  transition: " + transition + "\n");
  writeFile(dir + "/study.yaml", study);
  fs::copy_file(from + "/study_info.json", dir + "/study_info.json");
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("v_", 0) != 0) continue;
    fs::create_directories(dir + "/" + name);
    fs::copy_file(e.path() / "best_params.yaml", dir + "/" + name + "/best_params.yaml");
  }
}

/// The transition row of checking `dir` at its first speed only.
CheckRow transitionRow(const std::string& dir) {
  CheckOptions o;
  o.stability = false;
  o.progress = false;
  o.resolve = sourceResolver();
  o.speeds = {1.0};  // the study's first speed: its item holds the transition
  const CheckReport r = checkStudyResults(dir, o);
  for (const CheckRow& row : r.rows)
    if (row.criterion.rfind("transition ", 0) == 0) return row;
  ADD_FAILURE() << "no transition row in\n" << r.table();
  return {};
}

TEST(library_transition, ReadsWritesAndRefusesTheStudyEntry) {
  const Study s = loadStudy(testing::resolveInSource("studies/tuning/gait_library_period_one.yaml"),
                            sourceResolver());
  const TransitionSpec& t = s.acceptance.transition;
  ASSERT_TRUE(t.enabled);
  EXPECT_EQ(t.profile.points.front().time, 0.0);
  EXPECT_EQ(t.profile.points.front().speed, 0.0);
  EXPECT_EQ(t.duration, 30.0);
  // The resolved study reads back to the same entry.
  const Study again = parseStudy(toYaml(s), "resolved", sourceResolver());
  EXPECT_EQ(controller::toString(again.acceptance.transition.profile), controller::toString(t.profile));
  EXPECT_EQ(again.acceptance.transition.blend, t.blend);
  EXPECT_EQ(again.acceptance.transition.duration, t.duration);
  // A study without one writes none.
  EXPECT_EQ(toYaml(parseStudy("name: plain\nparameters: {k_f: {lower: 0, upper: 0.2}}\n"
                              "algorithm: {name: neldermead}\n",
                              "plain", sourceResolver()))
                .find("transition"),
            std::string::npos);
  // Bad entries, each named with its key, entry and range.
  const std::string base =
      "name: lib\nparameters: {k_f: {lower: 0, upper: 0.2}}\nscenario: {speeds: [0.5, 1.0]}\n"
      "algorithm: {name: neldermead}\nacceptance:\n  transition: ";
  auto error = [&](const std::string& entry) {
    return testing::errorOf<StudyError>([&] { parseStudy(base + entry + "\n", "lib.yaml", sourceResolver()); });
  };
  EXPECT_NE(error("{profile: \"0:0.5,4:2\"}")
                .find("lib.yaml: key 'acceptance.transition.profile' is refused: entry 2 '4:2': "
                      "speed 2 m/s is outside the valid range [0.5, 1] m/s"),
            std::string::npos)
      << error("{profile: \"0:0.5,4:2\"}");
  EXPECT_NE(error("{profile: \"0:0.5,40:1\", duration: 30}")
                .find("time 40 s is outside the valid range [0, 30] s"),
            std::string::npos);
  EXPECT_NE(error("{profile: \"0:0.5\", blend: linear}").find("acceptance.transition.blend"),
            std::string::npos);
  EXPECT_NE(error("{duration: 30}").find("acceptance.transition.profile"), std::string::npos);
  EXPECT_NE(error("{profile: \"0:0.5\", speed: 1}").find("speed"), std::string::npos);
}

TEST(library_transition, CheckRowPassesWhenTheRunHopsThroughAndFailsWhenItFalls) {
  // 0.5 m/s for 1 s, then a ramp to 1.0 m/s: the nearest sets are those of
  // 0.5, 0.75 and 1.0 m/s.
  const std::string entry = "{profile: \"0:0.5,1:0.5,2.5:1.0\", duration: 3.5, blend: nearest}";
  ScratchDir good("transition_good");
  copyLibrary(good.path(), entry);
  const CheckRow ok = transitionRow(good.path());
  EXPECT_TRUE(ok.pass) << ok.now;
  EXPECT_EQ(ok.criterion, "transition 0:0.5,1:0.5,2.5:1 (ramp, nearest) in 3.5 s: no fall");
  EXPECT_NE(ok.now.find("no fall in 3.5 s"), std::string::npos) << ok.now;

  // The same, with a 1.0 m/s set whose touchdown-angle bias points the leg
  // backwards (θ_b = −0.3 rad instead of +0.22): the run falls once the
  // ramp reaches that set.
  ScratchDir bad("transition_bad");
  copyLibrary(bad.path(), entry);
  const std::string set = bad / "v_1.00/best_params.yaml";
  std::string text = readFile(set);
  const size_t at = text.find("theta_b: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "theta_b: -0.3");
  writeFile(set, text);
  const CheckRow fell = transitionRow(bad.path());
  EXPECT_FALSE(fell.pass) << fell.now;
  EXPECT_NE(fell.now.find("FELL at t = "), std::string::npos) << fell.now;
  EXPECT_NE(fell.now.find("desired speed 1.00 m/s, set v_1.00"), std::string::npos) << fell.now;
}

// The committed acceptance run passes, and re-makes the summary line of the
// committed transition.md (results/gait_library_period_one/transition/):
// the same run, so the same hops to the printed digit. Simulated time: the
// 1.0 m/s best set's 20 s acceptance run and the 30 s transition.
TEST(library_transition, TheCommittedTransitionPassesAndReproducesItsTable) {
  const CheckRow row = transitionRow(testing::resolveInSource(kLibrary));
  EXPECT_TRUE(row.pass) << row.now;
  EXPECT_EQ(row.criterion,
            "transition 0:0,2:0,12:2.5,16:2.5,28:0.5 (ramp, interpolate) in 30 s: no fall");
  const std::string md =
      readFile(testing::resolveInSource(std::string(kLibrary) + "/transition/transition.md"));
  EXPECT_NE(md.find("**" + row.now + "**"), std::string::npos) << row.now << "\n" << md;
}

}  // namespace
}  // namespace hoptune::optimize
