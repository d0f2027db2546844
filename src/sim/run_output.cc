#include "sim/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/json_number.h"
#include "common/text.h"
#include "sim/animation_gif.h"

namespace hoptune::sim {
namespace {

/// Columns of the time series: name and accessor, one table for header and rows.
struct Column {
  const char* name;
  double (*get)(const Sample&);
};

const Column kColumns[] = {
    {"t", [](const Sample& s) { return s.t; }},
    {"x", [](const Sample& s) { return s.q.x; }},
    {"z", [](const Sample& s) { return s.q.z; }},
    {"xd", [](const Sample& s) { return s.u.xd; }},
    {"zd", [](const Sample& s) { return s.u.zd; }},
    {"phi", [](const Sample& s) { return s.q.phi; }},
    {"phid", [](const Sample& s) { return s.u.phid; }},
    {"q1", [](const Sample& s) { return s.q.q1; }},
    {"q2", [](const Sample& s) { return s.q.q2; }},
    {"q3", [](const Sample& s) { return s.q.q3; }},
    {"q1d", [](const Sample& s) { return s.u.q1d; }},
    {"q2d", [](const Sample& s) { return s.u.q2d; }},
    {"q3d", [](const Sample& s) { return s.u.q3d; }},
    {"r", [](const Sample& s) { return s.r; }},
    {"theta", [](const Sample& s) { return s.theta; }},
    {"r_ideal", [](const Sample& s) { return s.r_ideal; }},
    {"theta_ideal", [](const Sample& s) { return s.theta_ideal; }},
    {"cm_x", [](const Sample& s) { return s.cm_x; }},
    {"cm_z", [](const Sample& s) { return s.cm_z; }},
    {"toe_x", [](const Sample& s) { return s.toe_x; }},
    {"toe_z", [](const Sample& s) { return s.toe_z; }},
    {"foot_switch", [](const Sample& s) { return s.foot_switch ? 1.0 : 0.0; }},
    {"grf_x", [](const Sample& s) { return s.grf_x; }},
    {"grf_z", [](const Sample& s) { return s.grf_z; }},
    {"spring_force", [](const Sample& s) { return s.spring_force; }},
    {"i1", [](const Sample& s) { return s.hip_current; }},
    {"i2", [](const Sample& s) { return s.knee_current; }},
    {"hip_spool", [](const Sample& s) { return s.hip.opening; }},
    {"knee_spool", [](const Sample& s) { return s.knee.opening; }},
    {"hip_P1", [](const Sample& s) { return s.hip.P1; }},
    {"hip_P2", [](const Sample& s) { return s.hip.P2; }},
    {"knee_P1", [](const Sample& s) { return s.knee.P1; }},
    {"knee_P2", [](const Sample& s) { return s.knee.P2; }},
    {"hip_Q1", [](const Sample& s) { return s.hip.Q1; }},
    {"hip_Q2", [](const Sample& s) { return s.hip.Q2; }},
    {"knee_Q1", [](const Sample& s) { return s.knee.Q1; }},
    {"knee_Q2", [](const Sample& s) { return s.knee.Q2; }},
    {"hip_Qs", [](const Sample& s) { return s.hip.Q_supply; }},
    {"knee_Qs", [](const Sample& s) { return s.knee.Q_supply; }},
    {"hip_force", [](const Sample& s) { return s.hip.force; }},
    {"knee_force", [](const Sample& s) { return s.knee.force; }},
    {"hip_friction", [](const Sample& s) { return s.hip.friction; }},
    {"knee_friction", [](const Sample& s) { return s.knee.friction; }},
    {"hip_supply_energy", [](const Sample& s) { return s.hip_supply_energy; }},
    {"knee_supply_energy", [](const Sample& s) { return s.knee_supply_energy; }},
    {"hip_work", [](const Sample& s) { return s.hip_work; }},
    {"knee_work", [](const Sample& s) { return s.knee_work; }},
    {"kinetic_energy", [](const Sample& s) { return s.energy.kinetic; }},
    {"potential_energy", [](const Sample& s) { return s.energy.potential; }},
    {"mechanical_energy", [](const Sample& s) { return s.energy.mechanical(); }},
    {"phase", [](const Sample& s) { return static_cast<double>(s.phase); }},
};


}  // namespace

std::string timeSeriesCsv(const std::vector<Sample>& samples) {
  std::ostringstream os;
  os.precision(10);
  bool first = true;
  for (const auto& c : kColumns) {
    os << (first ? "" : ",") << c.name;
    first = false;
  }
  os << "\n";
  for (const auto& s : samples) {
    first = true;
    for (const auto& c : kColumns) {
      os << (first ? "" : ",") << c.get(s);
      first = false;
    }
    os << "\n";
  }
  return os.str();
}

std::vector<std::pair<std::string, std::vector<double>>> timeSeriesColumns(
    const std::vector<Sample>& samples) {
  std::vector<std::pair<std::string, std::vector<double>>> columns;
  for (const auto& c : kColumns) {
    std::vector<double> values;
    values.reserve(samples.size());
    for (const auto& s : samples) values.push_back(c.get(s));
    columns.emplace_back(c.name, std::move(values));
  }
  return columns;
}

nlohmann::json summaryJson(const RunSummary& sum) {
  nlohmann::json j;
  j["duration_requested"] = sum.duration_requested;
  j["duration"] = sum.duration_simulated;
  j["end_reason"] = toString(sum.end);
  j["fell"] = sum.fell();
  j["detail"] = sum.detail;
  j["integrator_steps"] = sum.steps;
  j["integrator_attempts"] = sum.step_attempts;
  j["dynamics_evaluations"] = sum.realizations;
  j["wall_time"] = sum.wall_time;
  j["realtime_factor"] = sum.realtime_factor;
  nlohmann::json hops = nlohmann::json::array();
  for (const auto& h : sum.hops) {
    hops.push_back({{"touchdown", common::jsonNumber(h.touchdown)},
                    {"bottom", common::jsonNumber(h.bottom)},
                    {"lift_off", common::jsonNumber(h.lift_off)},
                    {"apex", common::jsonNumber(h.apex)},
                    {"next_touchdown", common::jsonNumber(h.next_touchdown)},
                    {"apex_height", common::jsonNumber(h.apex_height)},
                    {"bottom_height", common::jsonNumber(h.bottom_height)},
                    {"period", common::jsonNumber(h.period())},
                    {"stance_time", common::jsonNumber(h.stance_time())},
                    {"forward_speed", common::jsonNumber(h.forward_speed)},
                    {"pitch_min", common::jsonNumber(h.pitch_min)},
                    {"pitch_max", common::jsonNumber(h.pitch_max)},
                    {"supply_energy", common::jsonNumber(h.supply_energy)}});
  }
  j["per_hop"] = hops;
  j["apex_times"] = sum.apex_times;
  // Only for a disturbed run, so that every other summary is what it was.
  if (!sum.disturbances.empty()) j["disturbances"] = disturbancesJson(sum.disturbances);
  return j;
}

nlohmann::json disturbancesJson(const std::vector<AppliedDisturbance>& applied) {
  nlohmann::json list = nlohmann::json::array();
  for (const AppliedDisturbance& a : applied) {
    nlohmann::json j = {{"disturbance", a.text}};
    if (a.disturbance.kind == Disturbance::Kind::kGroundStep) {
      j["kind"] = "ground_step";
      j["x"] = a.disturbance.ground_step.x;
      j["dz"] = a.disturbance.ground_step.dz;
    } else {
      j["kind"] = "push";
      j["trigger"] = toString(a.disturbance.push.trigger);
      j["applied"] = a.applied;
      j["start"] = common::jsonNumber(a.start);
      j["end"] = common::jsonNumber(a.end);
      j["samples"] = a.samples;
      j["force_x"] = a.force_x;
      j["force_z"] = a.force_z;
      j["impulse_x"] = a.jx;
      j["impulse_z"] = a.jz;
    }
    list.push_back(j);
  }
  return list;
}

nlohmann::json metricsJson(const GaitMetrics& m) {
  return {{"hops", m.hops},
          {"fell", m.fell},
          {"end_reason", m.end_reason},
          {"fall_detail", m.fall_detail},
          {"duration", m.duration},
          {"mean_speed", common::jsonNumber(m.mean_speed)},
          {"speed_error", common::jsonNumber(m.speed_error)},
          {"mean_period", common::jsonNumber(m.mean_period)},
          {"mean_stance_time", common::jsonNumber(m.mean_stance_time)},
          {"mean_apex_height", common::jsonNumber(m.mean_apex_height)},
          {"pitch_min", common::jsonNumber(m.pitch_min)},
          {"pitch_max", common::jsonNumber(m.pitch_max)},
          {"supply_energy_per_hop", common::jsonNumber(m.supply_energy_per_hop)},
          {"cost_of_transport", common::jsonNumber(m.cost_of_transport)},
          {"steady", m.steady},
          {"hops_to_converge", m.hops_to_converge}};
}

nlohmann::json writeRunOutputs(const std::string& dir, const RunResult& result,
                               const nlohmann::json& extra) {
  nlohmann::json j = summaryJson(result.summary);
  j.update(extra);
  // Text that is not valid UTF-8 (a title from a file) is written with
  // U+FFFD in its place rather than losing the summary.
  const std::string summary =
      j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  try {
    common::makeDirectories(dir);
    // Both files or neither: a failure never leaves a time series without
    // its summary, or a new one beside an old one.
    common::writeFilesTogether(
        {{dir + "/timeseries.csv", timeSeriesCsv(result.samples)}, {dir + "/summary.json", summary}});
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot write the run's outputs: ") + e.what());
  }
  return j;
}

void removeRunPlots(const std::string& dir) {
  for (const std::string& stem : runFigureStems()) common::removeFigure(dir, stem);
  common::removeFigure(dir, "stick_figures");
  std::remove((dir + "/plots.gp").c_str());  // the single script of older versions
}

void removeRunAnimation(const std::string& dir) {
  for (const char* name : {"animation.html", "animation.gif"})
    std::remove((dir + "/" + name).c_str());
}

bool writeRunAnimation(const std::string& dir, const KenkenModel& model,
                       const std::vector<Sample>& samples, const AnimationInfo& info,
                       std::string* error) {
  const std::vector<AnimationFrame> frames = animationFrames(model, samples);
  try {
    common::writeFileAtomic(dir + "/animation.html", animationHtml(frames, info));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot write the animation: ") + e.what());
  }
  return writeAnimationGif(dir + "/animation.gif", frames, info, error);
}

std::vector<std::pair<double, double>> stanceIntervals(const std::vector<Sample>& samples) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const bool on = samples[k].foot_switch;
    const bool was = k > 0 && samples[k - 1].foot_switch;
    if (on && !was) out.push_back({samples[k].t, samples[k].t});
    if (on) out.back().second = samples[k].t;
  }
  return out;
}

const std::vector<std::string>& runFigureStems() {
  static const std::vector<std::string> kStems = {"states", "hydraulics", "speed_per_hop",
                                                  "phase_portrait"};
  return kStems;
}

namespace {

/// A number for a gnuplot script (shortest round trip).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// The start of a time-series panel column: CSV input, UTF-8 labels taken
/// literally, a shared time axis labelled with its unit on every panel, the
/// key outside on the right (clear of the traces), and the stance phases of
/// `stances` as grey bands behind the data.
std::string timePanelsPreamble(const std::vector<Sample>& samples,
                               const std::vector<std::pair<double, double>>& stances,
                               int rows, const std::string& title,
                               const std::vector<AppliedDisturbance>& pushes = {}) {
  std::ostringstream gp;
  gp << "set datafile separator ','\nset encoding utf8\nset termoption noenhanced\n"
     << "f = 'timeseries.csv'\n"
     << "set multiplot layout " << rows << ",1 title " << common::gnuplotQuoted(title) << "\n"
     << "set lmargin 12; set rmargin 30; set tmargin 0.8; set bmargin 3\n"
     << "set grid\nset key outside right top vertical Left reverse width -2\n"
     << "set xlabel 'time t (s)' offset 0,0.5\n";
  if (!samples.empty()) gp << "set xrange [" << num(samples.front().t) << ":" << num(samples.back().t) << "]\n";
  int id = 1;
  for (const auto& [t0, t1] : stances)
    gp << "set object " << id++ << " rect from " << num(t0) << ", graph 0 to " << num(t1)
       << ", graph 1 behind fillcolor rgb '#e6e6e6' fillstyle solid 1.0 noborder\n";
  // Each applied push as a red line at its start, on every panel.
  int arrow = 1;
  for (const AppliedDisturbance& a : pushes)
    if (a.applied && std::isfinite(a.start) && a.disturbance.kind == Disturbance::Kind::kPush)
      gp << "set arrow " << arrow++ << " from " << num(a.start) << ", graph 0 to " << num(a.start)
         << ", graph 1 nohead front lw 1.5 lc rgb '#d62728'\n";
  return gp.str();
}

/// The key entry that explains the push lines, when there are any.
std::string pushKey(const std::vector<AppliedDisturbance>& pushes) {
  for (const AppliedDisturbance& a : pushes)
    if (a.applied && a.disturbance.kind == Disturbance::Kind::kPush)
      return ", keyentry w l lw 1.5 lc rgb '#d62728' t 'push (start)'";
  return "";
}

/// The key entry that explains the stance shading.
const char* const kStanceKey = "keyentry w boxes fillcolor rgb '#e6e6e6' fillstyle solid 1.0 "
                               "noborder t 'stance (foot switch on)'";

std::string desiredSpeedLine(double desired) {
  return std::isfinite(desired) ? ", " + num(desired) +
                                      " w l lw 1.5 dt 2 lc rgb 'black' t " +
                                      common::gnuplotQuoted("desired ẋ_d = " + num(desired) + " m/s")
                                : std::string();
}

common::Figure statesFigure(const RunResult& r, const RunPlotInfo& info,
                            const std::vector<std::pair<double, double>>& stances) {
  // Layout of the paper's Fig. 21: one column of states against time.
  std::ostringstream gp;
  gp << timePanelsPreamble(r.samples, stances, 9, info.title, r.summary.disturbances)
     << "set ylabel 'x (m)'\nplot f u 't':'x' w l lw 1.5 t 'hip x', " << kStanceKey
     << pushKey(r.summary.disturbances) << "\n"
     << "set ylabel 'ẋ (m/s)'\nplot f u 't':'xd' w l lw 1.5 t 'hip ẋ'"
     << desiredSpeedLine(info.desired_speed) << "\n"
     << "set ylabel 'z (m)'\nplot f u 't':'z' w l lw 1.5 t 'hip z'\n"
     << "set ylabel 'ż (m/s)'\nplot f u 't':'zd' w l lw 1.5 t 'hip ż'\n"
     << "set ylabel 'φ (deg)'\nplot f u 't':(column('phi')*180/pi) w l lw 1.5 t 'body pitch φ'\n"
     << "set ylabel 'r (m)'\nplot f u 't':'r' w l lw 1.5 t 'leg length r', "
        "f u 't':'r_ideal' w l dt 2 t 'r if q3 = q2'\n"
     << "set ylabel 'θ (deg)'\nplot f u 't':(column('theta')*180/pi) w l lw 1.5 t 'leg angle θ', "
        "f u 't':(column('theta_ideal')*180/pi) w l dt 2 t 'θ if q3 = q2'\n"
     << "set ylabel 'foot switch'\nset yrange [-0.2:1.2]\nset ytics ('off' 0, 'on' 1)\n"
        "plot f u 't':'foot_switch' w steps lw 1.5 t 'foot switch'\n"
     << "set autoscale y\nset ytics autofreq\nset ylabel 'i (mA)'\n"
        "plot f u 't':(column('i1')*1000) w steps lw 1.5 t 'hip valve i1', "
        "f u 't':(column('i2')*1000) w steps lw 1.5 t 'knee valve i2'\n"
     << "unset multiplot\n";
  common::Figure fig;
  fig.stem = "states";
  fig.body = gp.str();
  fig.width = 1000;
  fig.height = 1700;
  fig.font_size = 9;
  return fig;
}

common::Figure hydraulicsFigure(const RunResult& r, const RunPlotInfo& info,
                                const std::vector<std::pair<double, double>>& stances) {
  std::ostringstream gp;
  gp << timePanelsPreamble(r.samples, stances, 4, info.title + ": actuators",
                           r.summary.disturbances)
     << "set ylabel 'pressure (MPa)'\n"
        "plot f u 't':(column('hip_P1')/1e6) w l t 'hip P1', "
        "f u 't':(column('hip_P2')/1e6) w l t 'hip P2', "
        "f u 't':(column('knee_P1')/1e6) w l t 'knee P1', "
        "f u 't':(column('knee_P2')/1e6) w l t 'knee P2', " << kStanceKey << "\n"
     << "set ylabel 'force (N)'\n"
        "plot f u 't':'hip_force' w l t 'hip actuator', f u 't':'knee_force' w l t 'knee actuator'\n"
     << "set ylabel 'ground force (N)'\n"
        "plot f u 't':'grf_z' w l t 'vertical', f u 't':'grf_x' w l t 'horizontal'\n"
     << "set ylabel 'energy (J)'\n"
        "plot f u 't':(column('hip_supply_energy')+column('knee_supply_energy')) w l "
        "t 'supply energy', f u 't':'mechanical_energy' w l t 'mechanical energy'\n"
     << "unset multiplot\n";
  common::Figure fig;
  fig.stem = "hydraulics";
  fig.body = gp.str();
  fig.width = 1000;
  fig.height = 1000;
  fig.font_size = 9;
  return fig;
}

common::Figure speedPerHopFigure(const RunResult& r, const RunPlotInfo& info) {
  std::ostringstream dat;
  dat.precision(10);
  dat << "# hop touchdown_s forward_speed_m/s period_s apex_height_m\n";
  int n = 0;
  for (const HopRecord& h : r.summary.hops)
    if (std::isfinite(h.forward_speed))
      dat << ++n << " " << h.touchdown << " " << h.forward_speed << " " << h.period() << " "
          << h.apex_height << "\n";
  common::Figure fig;
  fig.stem = "speed_per_hop";
  if (n == 0) return fig;  // no complete hop: no figure (empty body)
  fig.data = dat.str();
  fig.body = "set encoding utf8\nset termoption noenhanced\nset title " +
             common::gnuplotQuoted(info.title + ": forward speed per hop") +
             "\nset grid\nset key outside right top vertical Left reverse\n"
             "set xlabel 'hop'\nset ylabel 'forward speed (m/s)'\n"
             "set xrange [0.5:" + num(n + 0.5) + "]\n" + (n <= 20 ? "set xtics 1\n" : "") +
             "plot 'speed_per_hop.dat' u 1:3 w lp pt 7 ps 0.8 lw 1.5 lc rgb '#1f77b4' "
             "t 'hop travel / hop period'" + desiredSpeedLine(info.desired_speed) + "\n";
  fig.width = 800;
  fig.height = 420;
  return fig;
}

common::Figure phasePortraitFigure(const RunResult& r, const RunPlotInfo& info) {
  common::Figure fig;
  fig.stem = "phase_portrait";
  // The start and end points as the figure's own data (deg, deg/s); the
  // trajectory itself is read from timeseries.csv.
  std::ostringstream ends;
  ends.precision(10);
  ends << "# phi_deg,phid_deg/s: start, end (comma-separated like timeseries.csv)\n";
  for (const Sample* s : {&r.samples.front(), &r.samples.back()})
    ends << s->q.phi * 180 / M_PI << "," << s->u.phid * 180 / M_PI << "\n";
  fig.data = ends.str();
  fig.body =
      "set datafile separator ','\nset encoding utf8\nset termoption noenhanced\n"
      "f = 'timeseries.csv'\nset title " +
      common::gnuplotQuoted(info.title + ": body pitch phase portrait") +
      "\nset grid\nset key outside right top vertical Left reverse\n"
      "set xlabel 'body pitch φ (deg)'\nset ylabel 'pitch rate φ̇ (deg/s)'\n"
      "d(c) = column(c)*180/pi\n"
      "plot f u (d('phi')):(column('foot_switch') > 0.5 ? 1/0 : d('phid')) w l lw 1.2 "
      "lc rgb '#1f77b4' t 'flight', "
      "f u (d('phi')):(column('foot_switch') > 0.5 ? d('phid') : 1/0) w l lw 1.2 "
      "lc rgb '#d62728' t 'stance', "
      "'phase_portrait.dat' every ::0::0 u 1:2 w p pt 7 ps 1.5 "
      "lc rgb 'black' t 'start', "
      "'phase_portrait.dat' every ::1::1 u 1:2 w p pt 6 ps 1.5 lw 2 "
      "lc rgb 'black' t 'end'\n";
  fig.width = 760;
  fig.height = 560;
  return fig;
}

}  // namespace

std::vector<common::Figure> runFigures(const RunResult& result, const RunPlotInfo& info) {
  const auto stances = stanceIntervals(result.samples);
  std::vector<common::Figure> out = {statesFigure(result, info, stances),
                                     hydraulicsFigure(result, info, stances)};
  common::Figure hops = speedPerHopFigure(result, info);
  if (!hops.body.empty()) out.push_back(hops);
  if (!result.samples.empty()) out.push_back(phasePortraitFigure(result, info));
  return out;
}

bool writeRunPlots(const std::string& dir, const RunResult& result, const RunPlotInfo& info,
                   std::string* error) {
  std::string why;
  for (const common::Figure& f : runFigures(result, info)) {
    const std::string e = common::writeFigure(f, dir);
    if (!e.empty()) why += (why.empty() ? "" : "; ") + f.stem + ": " + e;
  }
  if (!why.empty() && error) *error = why;
  return why.empty();
}

namespace {

/// The sample nearest to time `t` (samples in time order, not empty).
const Sample& nearestSample(const std::vector<Sample>& samples, double t) {
  std::size_t k = 0;
  while (k + 1 < samples.size() && samples[k + 1].t <= t) ++k;
  if (k + 1 < samples.size() && samples[k + 1].t - t < t - samples[k].t) ++k;
  return samples[k];
}

/// Snapshot `i` of `n`'s colour as a gnuplot integer RGB: from light to
/// dark blue, so that time reads from pale to dark.
long snapshotColour(int i, int n) {
  const double a = n > 1 ? static_cast<double>(i) / (n - 1) : 1.0;
  auto mix = [a](int from, int to) { return static_cast<long>(std::lround(from + a * (to - from))); };
  return (mix(0x9e, 0x08) << 16) | (mix(0xca, 0x30) << 8) | mix(0xe1, 0x6b);
}

}  // namespace

common::Figure stickFigure(const KenkenModel& model, const std::vector<Sample>& samples,
                           const std::vector<double>& times, const std::string& title) {
  if (samples.empty() || times.empty())
    throw std::invalid_argument("a stick-figure strip needs samples and snapshot times");
  // One index per kind of mark, one block per snapshot (blank line between
  // blocks, two between indexes), all in the world frame W.
  std::ostringstream body, leg, spring, force, labels;
  for (auto* os : {&body, &leg, &spring, &force, &labels}) os->precision(6);
  double x_lo = INFINITY, x_hi = -INFINITY, z_hi = 0.5;
  int arrows = 0;
  double hip_lo = INFINITY, hip_hi = -INFINITY, robot_width = 0;
  std::vector<std::string> panel_titles;
  auto label_of = [](double t) {
    char label[48];
    std::snprintf(label, sizeof label, "t = %.2f s", t);
    return std::string(label);
  };
  const int n = static_cast<int>(times.size());
  for (int i = 0; i < n; ++i) {
    const Sample& s = nearestSample(samples, times[static_cast<std::size_t>(i)]);
    const LinkPoints p = model.linkPoints(s.q);
    for (const SimTK::Vec2& v : {p.p_WTail, p.p_WNose, p.p_WH, p.p_WK, p.p_WA, p.p_WT, p.p_WHeel}) {
      x_lo = std::min(x_lo, v[0]);
      x_hi = std::max(x_hi, v[0]);
      z_hi = std::max(z_hi, v[1]);
    }
    const long c = snapshotColour(i, n);
    auto row = [](std::ostringstream& os, const SimTK::Vec2& v, long colour) {
      os << v[0] << " " << v[1] << " " << colour << "\n";
    };
    body << "# t = " << s.t << "\n";
    row(body, p.p_WTail, c);
    row(body, p.p_WNose, c);
    body << "\n";
    // The leg as one polyline: hip, knee, ankle, toe, back to the ankle, heel.
    for (const SimTK::Vec2& v : {p.p_WH, p.p_WK, p.p_WA, p.p_WT, p.p_WA, p.p_WHeel}) row(leg, v, c);
    leg << "\n";
    row(spring, p.p_WS, c);
    row(spring, p.p_WHeel, c);
    spring << "\n";
    // Ground reaction force on the toe, 1 mm per 4 N; a block for every
    // snapshot (NaN in flight) so that block i is snapshot i's.
    if (std::hypot(s.grf_x, s.grf_z) > 1.0) {
      force << p.p_WT[0] << " " << p.p_WT[1] << " " << s.grf_x / 4000.0 << " " << s.grf_z / 4000.0
            << "\n\n";
      ++arrows;
    } else {
      force << "NaN NaN 0 0\n\n";
    }
    hip_lo = std::min(hip_lo, p.p_WH[0]);
    hip_hi = std::max(hip_hi, p.p_WH[0]);
    double lo = INFINITY, hi = -INFINITY;
    for (const SimTK::Vec2& v : {p.p_WTail, p.p_WNose, p.p_WH, p.p_WK, p.p_WA, p.p_WT, p.p_WHeel}) {
      lo = std::min(lo, v[0]);
      hi = std::max(hi, v[0]);
    }
    robot_width = std::max(robot_width, hi - lo);
    panel_titles.push_back(label_of(s.t));
    // A data file's string column is double-quoted (the label holds none).
    labels << p.p_WH[0] << " " << std::max(p.p_WTail[1], p.p_WNose[1]) + 0.06 << " \""
           << label_of(s.t) << "\"\n";
  }
  common::Figure fig;
  fig.stem = "stick_figures";
  fig.data = body.str() + "\n\n" + leg.str() + "\n\n" + spring.str() + "\n\n" + force.str() +
             "\n\n" + labels.str();
  const double margin = 0.15;
  x_lo -= margin;
  x_hi += margin;
  const double z_lo = -0.06;
  z_hi += 0.12;
  // One world frame either way. A robot that travels further than half its
  // own width over the strip is drawn in one panel, the snapshots side by
  // side where they were; one that stays in place (a stance experiment) gets
  // a panel per snapshot, every panel with the same world axes, so that the
  // figures do not pile up on each other.
  const bool overlay = n == 1 || hip_hi - hip_lo > 0.5 * robot_width;
  const std::string d = "'stick_figures.dat'";
  auto plot = [&](const std::string& block, bool with_labels) {
    std::ostringstream p;
    p << "plot 0 w l lw 1.5 lc rgb 'black' t 'ground z = 0', "
      << d << " index 0" << block << " u 1:2:3 w l lw 4 lc rgb variable t 'body', "
      << d << " index 1" << block << " u 1:2:3 w lp lw 3 pt 7 ps 0.6 lc rgb variable "
         "t 'leg (dots: hip, knee, ankle, toe, heel)', "
      << d << " index 2" << block << " u 1:2 w l lw 1.5 dt 2 lc rgb '#d62728' t 'leg spring'";
    if (arrows > 0)
      p << ", " << d << " index 3" << block
        << " u 1:2:3:4 w vectors head filled size 0.02,20 lw 2 lc rgb '#2ca02c' "
           "t 'ground reaction force (1 mm per 4 N)'";
    if (with_labels) p << ", " << d << " index 4 u 1:2:3 w labels font ',8' notitle";
    return p.str() + "\n";
  };
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set size ratio -1\nset xrange [" << num(x_lo) << ":" << num(x_hi) << "]\nset yrange ["
     << num(z_lo) << ":" << num(z_hi) << "]\n"
     << "set xlabel 'x (m)'\nset ylabel 'z (m)'\nset grid\n"
     << "set object 1 rect from graph 0, first " << num(z_lo) << " to graph 1, first 0 behind "
        "fillcolor rgb '#d9d9d9' fillstyle solid 1.0 noborder\n";
  const double aspect = (x_hi - x_lo) / (z_hi - z_lo);
  if (overlay) {
    gp << "set title " << common::gnuplotQuoted(title + " (world frame; later snapshots darker)")
       << "\nset key outside below horizontal Left reverse\n"
       << plot("", true);
    fig.height = 520;
    fig.width = static_cast<int>(std::clamp(140 + 400 * aspect, 520.0, 3000.0));
  } else {
    // The key once, across the bottom; fixed margins keep the panels alike.
    gp << "set multiplot layout 1," << n << " title "
       << common::gnuplotQuoted(title + " (one world frame in every panel)") << "\n"
       << "set lmargin 7; set rmargin 1; set tmargin 2; set bmargin 9\n"
       << "set key at screen 0.5, screen 0.02 center bottom horizontal Left reverse maxrows 2\n";
    for (int i = 0; i < n; ++i) {
      gp << "set title " << common::gnuplotQuoted(panel_titles[static_cast<std::size_t>(i)]) << "\n";
      if (i == 1) gp << "unset key\nunset ylabel\n";
      gp << plot(" every :::" + std::to_string(i) + "::" + std::to_string(i), false);
    }
    gp << "unset multiplot\n";
    fig.width = static_cast<int>(std::clamp(n * (60 + 260 * aspect), 520.0, 4000.0));
    fig.height = 560;
  }
  fig.body = gp.str();
  return fig;
}

bool writeStickFigures(const std::string& dir, const KenkenModel& model,
                       const std::vector<Sample>& samples, const std::vector<double>& times,
                       const std::string& title, std::string* error) {
  if (samples.empty() || times.empty()) {
    if (error) *error = "no samples or no snapshot times";
    return false;
  }
  const std::string why = common::writeFigure(stickFigure(model, samples, times, title), dir);
  if (!why.empty() && error) *error = why;
  return why.empty();
}

}  // namespace hoptune::sim
