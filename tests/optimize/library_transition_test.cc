// The speed-transition acceptance of a gait library (library_transition.h):
// acceptance.transition is read strictly and written back, and `hoptune
// check` gives it one row that passes when the scheduled run hops through
// and fails when it falls: here a copy of the committed library whose
// 0.5 m/s set has no knee thrust (i_c = 0), so that a run at 0.5 m/s
// cannot hop.
//
// Simulated time: a 1 s acceptance run of one best set and a 3 s transition
// per check.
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
  ScratchDir good("transition_good");
  copyLibrary(good.path(), "{profile: \"0:0.5,3:1.0\", duration: 3}");
  const CheckRow ok = transitionRow(good.path());
  EXPECT_TRUE(ok.pass) << ok.now;
  EXPECT_EQ(ok.criterion, "transition 0:0.5,3:1 (ramp, interpolate) in 3 s: no fall");
  EXPECT_NE(ok.now.find("no fall in 3 s"), std::string::npos) << ok.now;

  ScratchDir bad("transition_bad");
  copyLibrary(bad.path(), "{profile: \"0:0.5,3:1.0\", duration: 3, blend: nearest}");
  const std::string set = bad / "v_0.50/best_params.yaml";
  std::string text = readFile(set);
  const size_t at = text.find("i_c: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "i_c: 0");
  writeFile(set, text);
  const CheckRow fell = transitionRow(bad.path());
  EXPECT_FALSE(fell.pass) << fell.now;
  EXPECT_NE(fell.now.find("FELL at t = "), std::string::npos) << fell.now;
  EXPECT_NE(fell.now.find("set v_0.50"), std::string::npos) << fell.now;
}

}  // namespace
}  // namespace hoptune::optimize
