// The gait viewer (sim/animation_frames.h, sim/animation_page.h,
// sim/animation_gif.h): decimation, the drawing points against the model's
// link lengths and the sampled state, and a page that is self-contained and
// embeds every frame, on a closed-loop forward hop of the committed baseline.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/process.h"
#include "controller/fsm_params.h"
#include "sim/animation_frames.h"
#include "sim/animation_gif.h"
#include "sim/animation_page.h"
#include "sim/fsm_source.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

std::string sourcePath(const std::string& relative) {
  const char* root = std::getenv("HOPTUNE_SOURCE_DIR");
  return (root ? std::string(root) + "/" : std::string()) + relative;
}

constexpr double kDuration = 1.5;  // [s] the drop and two hops
constexpr double kSpeed = 0.75;    // [m/s] the baseline hops 10 s at this speed (closed_loop_test)

/// One closed-loop forward hop of the baseline from the paper's 0.1 m drop,
/// shared by the tests (deterministic, so computing it once changes nothing).
struct HopRun {
  ModelParams params = loadModelParams(sourcePath("studies/models/kenken.yaml"));
  KenkenModel model{params};
  RunResult result;
  std::vector<AnimationFrame> frames;
  HopRun() {
    controller::FsmParams p = controller::readFsmParams(sourcePath("studies/fsm_baseline.yaml"));
    p.xdot_d = kSpeed;
    FsmSource source(p);
    RunOptions opt;
    opt.duration = kDuration;
    result = runSimulation(model, &source, opt);
    frames = animationFrames(model, result.samples);
  }
};

const HopRun& hopRun() {
  static const HopRun run;
  return run;
}

/// The JSON embedded in the page's <script id="animation-data">.
nlohmann::json embeddedData(const std::string& html) {
  const std::string open = R"(<script id="animation-data" type="application/json">)";
  const size_t begin = html.find(open);
  if (begin == std::string::npos) return nullptr;
  const size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

double distance(const nlohmann::json& p, int a, int b) {
  return std::hypot(p[2 * a].get<double>() - p[2 * b].get<double>(),
                    p[2 * a + 1].get<double>() - p[2 * b + 1].get<double>());
}

std::vector<Sample> samplesEvery(double dt, int n) {
  std::vector<Sample> s(n);
  for (int i = 0; i < n; ++i) s[i].t = i * dt;
  return s;
}

TEST(animation, DecimationKeepsOneSampleASlotAndTheLast) {
  const KenkenModel model{ModelParams{}};
  // 1 ms samples over 0–55 ms at 100 frames/s: 0, 10, …, 50 ms and the last, 55 ms.
  const std::vector<AnimationFrame> f = animationFrames(model, samplesEvery(0.001, 56), 100.0);
  ASSERT_EQ(f.size(), 7u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(f[k].t, 0.01 * k, 1e-12) << k;
  EXPECT_NEAR(f.back().t, 0.055, 1e-12);
  // Samples sparser than the frame rate are all kept.
  EXPECT_EQ(animationFrames(model, samplesEvery(0.02, 10), 100.0).size(), 10u);
  EXPECT_THROW(animationFrames(model, samplesEvery(0.001, 3), 0.0), std::invalid_argument);
}

TEST(animation, ThinningKeepsFirstAndLastWithinTheLimit) {
  std::vector<AnimationFrame> frames(301);
  for (size_t i = 0; i < frames.size(); ++i) frames[i].t = 0.01 * i;
  for (int max : {2, 3, 100, 150, 300}) {
    const std::vector<AnimationFrame> thin = thinFrames(frames, max);
    EXPECT_LE(static_cast<int>(thin.size()), max) << max;
    EXPECT_GE(static_cast<int>(thin.size()), max / 2) << max;
    EXPECT_EQ(thin.front().t, frames.front().t);
    EXPECT_EQ(thin.back().t, frames.back().t);
  }
  EXPECT_EQ(thinFrames(frames, 400).size(), frames.size());
}

TEST(animation, PointsAreTheSampledStateInTheWorldFrame) {
  const HopRun& run = hopRun();
  ASSERT_EQ(run.result.summary.end, EndReason::kCompleted) << run.result.summary.detail;
  size_t j = 0;
  for (const AnimationFrame& f : run.frames) {
    while (run.result.samples[j].t < f.t) ++j;
    const Sample& s = run.result.samples[j];
    // The same state through two paths (Simbody's frames here, the recorded
    // configuration and contact there): equal to rounding.
    EXPECT_NEAR(f.points.p_WH[0], s.q.x, 1e-12);
    EXPECT_NEAR(f.points.p_WH[1], s.q.z, 1e-12);
    EXPECT_NEAR(f.points.p_WT[0], s.toe_x, 1e-12);
    EXPECT_NEAR(f.points.p_WT[1], s.toe_z, 1e-12);
    EXPECT_EQ(f.contact, s.foot_switch);
    EXPECT_EQ(f.phase, s.phase);
  }
}

TEST(animation, PageIsSelfContainedAndEmbedsEveryFrameWithTheModelsLinkLengths) {
  const HopRun& run = hopRun();
  AnimationInfo info;
  info.title = "forward hop";
  info.desired_speed = kSpeed;
  const std::string html = animationHtml(run.frames, info);
  for (const char* outside : {"http://", "https://", "src=", "<link", "@import", "url("})
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  EXPECT_NE(html.find(R"(<pre id="frame-state">)"), std::string::npos);

  const nlohmann::json d = embeddedData(html);
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["format"], "hoptune-animation-1");
  // 1 ms samples over 1.5 s at 100 frames/s: t = 0, 0.01, …, 1.5.
  const size_t expected = static_cast<size_t>(std::floor(kDuration * kAnimationFrameRate + 1e-6)) + 1;
  ASSERT_EQ(d["t"].size(), expected);
  for (const char* column : {"p", "contact", "grf", "phase", "xd", "phi", "i1", "i2"})
    EXPECT_EQ(d[column].size(), expected) << column;
  EXPECT_EQ(d["desired_speed"], kSpeed);

  // Point order of the page: tail, nose, hip, knee, ankle, toe, heel, spring anchor.
  enum { kTail, kNose, kHip, kKnee, kAnkle, kToe, kHeel, kAnchor };
  const auto& leg = run.params.leg;
  // Each coordinate is rounded to 0.1 mm, so a length is off by at most
  // √2 · 0.1 mm = 0.14 mm; 0.2 mm leaves margin and still catches a point
  // from the wrong body or the wrong station (centimetres).
  constexpr double kTol = 0.2e-3;
  for (size_t k = 0; k < expected; ++k) {
    const nlohmann::json& p = d["p"][k];
    ASSERT_EQ(p.size(), 16u);
    EXPECT_NEAR(distance(p, kHip, kKnee), leg.thigh.length, kTol) << "thigh, frame " << k;
    EXPECT_NEAR(distance(p, kKnee, kAnkle), leg.shank.length, kTol) << "shank, frame " << k;
    EXPECT_NEAR(distance(p, kAnkle, kToe), leg.foot.length, kTol) << "foot, frame " << k;
    EXPECT_NEAR(distance(p, kAnkle, kHeel), leg.spring_lever, kTol) << "heel, frame " << k;
    EXPECT_NEAR(distance(p, kKnee, kAnchor), leg.spring_lever, kTol) << "anchor, frame " << k;
    EXPECT_NEAR(distance(p, kTail, kNose), run.params.body.length, kTol) << "body, frame " << k;
  }
  // A forward hop: the hip ends well ahead of where it started (0.75 m/s
  // for 1.5 s less the drop and the speed-up: about 0.9 m).
  const double x0 = d["p"].front()[2 * kHip], x1 = d["p"].back()[2 * kHip];
  EXPECT_GT(x1 - x0, 0.5);
}

TEST(animation, TitleCannotEndTheDataScript) {
  std::vector<AnimationFrame> frames(2);
  frames[1].t = 0.01;
  AnimationInfo info;
  info.title = "a</script><script>alert(1)</script> & <b>";
  const std::string html = animationHtml(frames, info);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("<title>a&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt; &amp; "
                      "&lt;b&gt;</title>"),
            std::string::npos);
  const nlohmann::json d = embeddedData(html);
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["title"], info.title);
  EXPECT_TRUE(d["desired_speed"].is_null());
}

TEST(animation, GifIsAnAnimatedGifOfAtMostTheFrameLimit) {
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const HopRun& run = hopRun();
  const std::string path =
      ::testing::TempDir() + "hoptune_animation_" + std::to_string(::getpid()) + ".gif";
  AnimationInfo info;
  info.title = "it's a hop";  // a quote in the title is data to gnuplot
  std::string error;
  ASSERT_TRUE(writeAnimationGif(path, run.frames, info, &error, 40)) << error;
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string gif = bytes.str();
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  // Frames: one image descriptor each, after a graphic control extension
  // (21 F9 04); gnuplot writes one per plot command.
  size_t images = 0;
  for (size_t at = gif.find("\x21\xf9\x04"); at != std::string::npos; at = gif.find("\x21\xf9\x04", at + 1))
    ++images;
  EXPECT_GE(images, 20u);
  EXPECT_LE(images, 40u);
  std::remove(path.c_str());
  for (const char* left : {".dat", ".part", ".gp"})
    EXPECT_NE(::access((path + left).c_str(), F_OK), 0) << left;
}

}  // namespace
}  // namespace hoptune::sim
