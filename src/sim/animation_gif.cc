#include "sim/animation_gif.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/text.h"
#include "controller/fsm_controller.h"

namespace hoptune::sim {
namespace {

// The view of every frame: z from kZMin to kZMax, kViewWidth of x.
constexpr double kZMin = -0.08, kZMax = 0.92, kViewWidth = 1.6;  // [m], chosen
constexpr double kGrfScale = 1.0 / 4000;  // [m/N]: 1 mm per 4 N, as in stick_figures.png
const char* const kPhaseColours[] = {"#7f7f7f", "#9467bd", "#d62728",
                                     "#ff7f0e", "#1f77b4", "#000000"};

void put(std::ostream& os, const SimTK::Vec2& p) { os << p[0] << " " << p[1] << "\n"; }

/// A zig-zag from a to b (6 turns, 8 mm wide): the leg spring.
void zigzag(std::ostream& os, const SimTK::Vec2& a, const SimTK::Vec2& b) {
  const SimTK::Vec2 d = b - a;
  const double len = std::hypot(d[0], d[1]);
  put(os, a);
  if (len > 1e-9) {
    const SimTK::Vec2 n(-d[1] / len, d[0] / len);
    constexpr int kTurns = 6;
    constexpr double kEnd = 0.12, kAmplitude = 0.008;
    put(os, a + kEnd * d);
    for (int i = 0; i < 2 * kTurns; ++i) {
      const double f = kEnd + (1 - 2 * kEnd) * (i + 0.5) / (2 * kTurns);
      put(os, a + f * d + (i % 2 ? -kAmplitude : kAmplitude) * n);
    }
    put(os, a + (1 - kEnd) * d);
  }
  put(os, b);
}

/// One index block of the data file: body, leg, heel, spring, GRF arrow.
void frameData(std::ostream& os, const AnimationFrame& f) {
  const LinkPoints& p = f.points;
  put(os, p.p_WTail), put(os, p.p_WNose), os << "\n";
  put(os, p.p_WH), put(os, p.p_WK), put(os, p.p_WA), put(os, p.p_WT), os << "\n";
  put(os, p.p_WA), put(os, p.p_WHeel), os << "\n";
  zigzag(os, p.p_WS, p.p_WHeel), os << "\n";
  put(os, p.p_WT), put(os, p.p_WT + kGrfScale * SimTK::Vec2(f.grf_x, f.grf_z)), os << "\n\n";
}

/// The left edge of the view: fixed when the whole run fits, otherwise the
/// hip at 40 % of the width, clamped to the run's extent (as the page does).
double cameraLeft(const AnimationFrame& f, double x_min, double x_max) {
  constexpr double kMargin = 0.1;  // [m]
  if (x_max - x_min + 2 * kMargin <= kViewWidth) return (x_min + x_max - kViewWidth) / 2;
  const double left = f.points.p_WH[0] - 0.4 * kViewWidth;
  return std::clamp(left, x_min - kMargin, x_max + kMargin - kViewWidth);
}

std::string phaseText(int phase) {
  return phase < 0 ? "open loop" : controller::toString(static_cast<controller::Phase>(phase));
}

std::string phaseColour(int phase) {
  return phase < 0 ? "#999999" : kPhaseColours[phase % 6];
}

}  // namespace

bool writeAnimationGif(const std::string& gif_path, const std::vector<AnimationFrame>& all,
                       const AnimationInfo& info, std::string* error, int max_frames) {
  const std::vector<AnimationFrame> frames = thinFrames(all, max_frames);
  if (frames.empty()) {
    if (error) *error = "no frames";
    return false;
  }
  double x_min = frames.front().points.p_WH[0], x_max = x_min;
  for (const AnimationFrame& f : frames)
    for (double x : {f.points.p_WTail[0], f.points.p_WNose[0], f.points.p_WT[0]}) {
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
  const double span = frames.back().t - frames.front().t;
  const int delay = frames.size() > 1
                        ? std::max(2, static_cast<int>(std::lround(100 * span / (frames.size() - 1))))
                        : 100;  // [1/100 s]
  std::ostringstream data, plots;
  data.precision(6);
  for (size_t i = 0; i < frames.size(); ++i) {
    const AnimationFrame& f = frames[i];
    frameData(data, f);
    const double left = cameraLeft(f, x_min, x_max);
    char clock[48];
    std::snprintf(clock, sizeof clock, "t = %.2f s", f.t);
    plots << "set xrange [" << left << ":" << left + kViewWidth << "]\n"
          << "set label 1 " << common::gnuplotQuoted(clock) << " at graph 0.02, graph 0.94\n"
          << "set label 2 " << common::gnuplotQuoted(phaseText(f.phase))
          << " at graph 0.22, graph 0.94 tc rgb " << common::gnuplotQuoted(phaseColour(f.phase))
          << "\n"
          << "plot f index " << i << " every :::0::0 w l lw 6 lc rgb '#444444', "
          << "f index " << i << " every :::1::1 w lp lw 4 pt 7 ps 0.7 lc rgb '#1f77b4', "
          << "f index " << i << " every :::2::2 w l lw 3 lc rgb '#17becf', "
          << "f index " << i << " every :::3::3 w l lw 1 lc rgb '#d62728'";
    if (f.contact)
      plots << ", f index " << i << " every :::4::4 w l lw 2 lc rgb '#2ca02c', "
            << "f index " << i << " every ::0:4:0:4 w p pt 7 ps 1.2 lc rgb '#2ca02c'";
    plots << ", 0 w l lw 1 lc rgb 'black'\n";
  }
  const std::string data_path = gif_path + ".dat";
  const std::string part_path = gif_path + ".part";  // renamed over gif_path when complete
  try {
    common::writeFileAtomic(data_path, data.str());
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  std::ostringstream gp;
  gp << "set terminal gif animate delay " << delay << " loop 0 optimize size 640,400 noenhanced\n"
     << "set output " << common::gnuplotQuoted(part_path) << "\n"
     << "unset key\n"
     << "set title " << common::gnuplotQuoted(info.title) << "\n"
     << "set size ratio -1\n"
     << "set yrange [" << kZMin << ":" << kZMax << "]\n"
     << "set xtics 0.5; set mxtics 5; set ytics 0.2; set grid xtics\n"
     << "set object 1 rectangle from graph 0, first " << kZMin
     << " to graph 1, first 0 fc rgb '#eeeae2' fs solid noborder behind\n"
     << "f = " << common::gnuplotQuoted(data_path) << "\n"
     << plots.str() << "set output\n";
  bool ok = common::runGnuplotScript(gp.str(), gif_path + ".gp", error);
  std::remove(data_path.c_str());
  if (ok && std::rename(part_path.c_str(), gif_path.c_str()) != 0) {
    if (error) *error = "cannot rename " + part_path + " to " + gif_path;
    ok = false;
  }
  if (!ok) std::remove(part_path.c_str());
  return ok;
}

}  // namespace hoptune::sim
