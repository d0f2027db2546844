#include "sim/run_output.h"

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
  return j;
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
  for (const char* name : {"states.png", "hydraulics.png", "stick_figures.png"})
    std::remove((dir + "/" + name).c_str());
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

bool writeRunPlots(const std::string& dir, const std::string& title, std::string* error) {
  // Layout of the paper's Fig. 21: one column of states against time.
  std::ostringstream gp;
  gp << "set datafile separator ','\n"
     << "set terminal pngcairo size 900,1500 font 'Sans,9' noenhanced\n"
     << "set output " << common::gnuplotQuoted(dir + "/states.png") << "\n"
     << "set multiplot layout 9,1 title " << common::gnuplotQuoted(title) << "\n"
     << "set lmargin 12; set rmargin 3; set tmargin 0.5; set bmargin 1.5\n"
     << "set grid; set key right top horizontal\n"
     << "f = " << common::gnuplotQuoted(dir + "/timeseries.csv") << "\n"
     << "plot f using 't':'x' with lines lw 1.5 title 'x [m]'\n"
     << "plot f using 't':'xd' with lines lw 1.5 title 'XD [m/s]'\n"
     << "plot f using 't':'z' with lines lw 1.5 title 'z [m]'\n"
     << "plot f using 't':'zd' with lines lw 1.5 title 'ZD [m/s]'\n"
     << "plot f using 't':(column('phi')*180/pi) with lines lw 1.5 title 'phi [deg]'\n"
     << "plot f using 't':'r' with lines lw 1.5 title 'r [m]', "
        "f using 't':'r_ideal' with lines dt 2 title 'r if q3=q2'\n"
     << "plot f using 't':(column('theta')*180/pi) with lines lw 1.5 title 'theta [deg]', "
        "f using 't':(column('theta_ideal')*180/pi) with lines dt 2 title 'theta if q3=q2'\n"
     << "set yrange [-0.2:1.2]\n"
     << "plot f using 't':'foot_switch' with steps lw 1.5 title 'foot SW'\n"
     << "set autoscale y; set xlabel 't [s]'\n"
     << "plot f using 't':(column('i1')*1000) with steps lw 1.5 title 'i1 [mA]', "
        "f using 't':(column('i2')*1000) with steps lw 1.5 title 'i2 [mA]'\n"
     << "unset multiplot\n"
     << "set terminal pngcairo size 900,900 font 'Sans,9' noenhanced\n"
     << "set output " << common::gnuplotQuoted(dir + "/hydraulics.png") << "\n"
     << "unset xlabel\n"
     << "set multiplot layout 4,1 title " << common::gnuplotQuoted(title + ": actuators") << "\n"
     << "plot f using 't':(column('hip_P1')/1e6) with lines title 'hip P1 [MPa]', "
        "f using 't':(column('hip_P2')/1e6) with lines title 'hip P2 [MPa]', "
        "f using 't':(column('knee_P1')/1e6) with lines title 'knee P1 [MPa]', "
        "f using 't':(column('knee_P2')/1e6) with lines title 'knee P2 [MPa]'\n"
     << "plot f using 't':'hip_force' with lines title 'hip F [N]', "
        "f using 't':'knee_force' with lines title 'knee F [N]'\n"
     << "plot f using 't':'grf_z' with lines title 'GRF z [N]', "
        "f using 't':'grf_x' with lines title 'GRF x [N]'\n"
     << "set xlabel 't [s]'\n"
     << "plot f using 't':(column('hip_supply_energy')+column('knee_supply_energy')) "
        "with lines title 'supply energy [J]', f using 't':'mechanical_energy' with lines "
        "title 'mechanical energy [J]'\n"
     << "unset multiplot\n";
  return common::runGnuplotScript(gp.str(), dir + "/plots.gp", error);
}

bool writeStickFigures(const std::string& png_path, const ModelParams& params,
                       const std::vector<Sample>& samples, const std::vector<double>& times,
                       const std::string& title, std::string* error) {
  if (samples.empty() || times.empty()) {
    if (error) *error = "no samples or no snapshot times";
    return false;
  }
  const auto& leg = params.leg;
  const auto& body = params.body;
  std::ostringstream data;      // one block of polylines per snapshot
  std::ostringstream plots;
  data.precision(6);
  int panel = 0;
  for (double t : times) {
    // Nearest sample (samples are in time order).
    size_t k = 0;
    while (k + 1 < samples.size() && samples[k + 1].t <= t) ++k;
    if (k + 1 < samples.size() && samples[k + 1].t - t < t - samples[k].t) ++k;
    const Sample& s = samples[k];
    // Absolute link angles measured counter-clockwise from −z (conventions.md).
    auto dir = [](double a) { return std::pair<double, double>{std::sin(a), -std::cos(a)}; };
    const double a1 = s.q.phi - s.q.q1, a2 = a1 + s.q.q2, a3 = a2 - s.q.q3;
    const double hx = s.q.x, hz = s.q.z;
    const double cx = std::cos(s.q.phi), cz = std::sin(s.q.phi);
    auto [d1x, d1z] = dir(a1);
    auto [d2x, d2z] = dir(a2);
    auto [d3x, d3z] = dir(a3);
    const double kx = hx + leg.thigh.length * d1x, kz = hz + leg.thigh.length * d1z;
    const double ax = kx + leg.shank.length * d2x, az = kz + leg.shank.length * d2z;
    const double tx = ax + leg.foot.length * d3x, tz = az + leg.foot.length * d3z;
    const double ex = ax - leg.spring_lever * d3x, ez = az - leg.spring_lever * d3z;
    const double sx = kx - leg.spring_lever * d1x, sz = kz - leg.spring_lever * d1z;
    const double tail = body.tail_x, nose = body.tail_x + body.length;
    data << "# t = " << s.t << "\n";
    data << hx + tail * cx << " " << hz + tail * cz << "\n"
         << hx + nose * cx << " " << hz + nose * cz << "\n\n";  // body
    data << hx << " " << hz << "\n" << kx << " " << kz << "\n" << ax << " " << az << "\n"
         << tx << " " << tz << "\n" << ax << " " << az << "\n" << ex << " " << ez << "\n\n";
    data << sx << " " << sz << "\n" << ex << " " << ez << "\n\n";  // spring
    // Ground reaction force arrow, 1 mm per 4 N.
    data << tx << " " << tz << "\n"
         << tx + s.grf_x / 4000.0 << " " << tz + s.grf_z / 4000.0 << "\n\n\n";
    char label[64];
    std::snprintf(label, sizeof label, "t = %.2f s", s.t);
    plots << "set title " << common::gnuplotQuoted(label) << "\n"
          << "set xrange [" << hx - 0.45 << ":" << hx + 0.75 << "]\n"
          << "plot f index " << panel << " every :::0::0 w l lw 4 lc rgb '#444444' notitle, "
          << "f index " << panel << " every :::1::1 w lp lw 3 pt 7 ps 0.6 lc rgb '#1f77b4' notitle, "
          << "f index " << panel << " every :::2::2 w l lw 1.5 dt 2 lc rgb '#d62728' notitle, "
          << "f index " << panel << " every :::3::3 w l lw 2 lc rgb '#2ca02c' notitle, "
          << "0 w l lc rgb 'black' notitle\n";
    ++panel;
  }
  const std::string data_path = png_path + ".dat";
  common::writeFileAtomic(data_path, data.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 260 * panel << ",420 font 'Sans,9' noenhanced\n"
     << "set output " << common::gnuplotQuoted(png_path) << "\n"
     << "set multiplot layout 1," << panel << " title " << common::gnuplotQuoted(title) << "\n"
     << "set size ratio -1; unset key; set yrange [-0.05:0.95]; set xtics 0.3; set ytics 0.3\n"
     << "f = " << common::gnuplotQuoted(data_path) << "\n"
     << plots.str() << "unset multiplot\n";
  const bool ok = common::runGnuplotScript(gp.str(), png_path + ".gp", error);
  std::remove(data_path.c_str());
  std::remove((png_path + ".gp").c_str());
  return ok;
}

}  // namespace hoptune::sim
