#include "sim/speed_tracking.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/text.h"

namespace hoptune::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fixed(double v, const char* format = "%.3f") { return common::tableNumber(v, format); }

/// The last switch at or before `t` (the first one if none is).
const ScheduleSwitch* switchAt(const std::vector<ScheduleSwitch>& switches, double t) {
  const ScheduleSwitch* at = switches.empty() ? nullptr : &switches.front();
  for (const ScheduleSwitch& s : switches)
    if (s.time <= t) at = &s;
  return at;
}

std::vector<SegmentTracking> segmentsOf(const controller::SpeedProfile& profile,
                                        const std::vector<TrackedHop>& hops, double end) {
  std::vector<SegmentTracking> out;
  const auto& p = profile.points;
  for (size_t k = 0; k < p.size(); ++k) {
    if (p[k].time >= end && k > 0) break;  // the run ended before this segment
    SegmentTracking s;
    s.start = p[k].time;
    s.end = k + 1 < p.size() ? std::min(p[k + 1].time, end) : end;
    s.speed_from = profile.at(s.start);
    // The speed just before the segment's end (a step profile jumps there).
    s.speed_to = k + 1 < p.size() && s.end >= p[k + 1].time
                     ? (profile.shape == controller::ProfileShape::kStep ? p[k].speed : p[k + 1].speed)
                     : profile.at(s.end);
    double sum = 0, sum2 = 0;
    for (const TrackedHop& h : hops) {
      if (h.segment != static_cast<int>(k)) continue;
      const double e = h.measured_speed - h.desired_speed;
      sum += e;
      sum2 += e * e;
      ++s.hops;
    }
    s.mean_error = s.hops > 0 ? sum / s.hops : kNaN;
    s.rms_error = s.hops > 0 ? std::sqrt(sum2 / s.hops) : kNaN;
    out.push_back(s);
  }
  return out;
}

}  // namespace

double SpeedTracking::worstSegmentRms() const {
  double worst = kNaN;
  for (const SegmentTracking& s : segments)
    if (s.hops > 0 && !(s.rms_error <= worst)) worst = s.rms_error;
  return worst;
}

SpeedTracking trackSpeed(const RunSummary& run, const controller::SpeedProfile& profile,
                         const std::vector<ScheduleSwitch>& switches) {
  SpeedTracking t;
  for (const HopRecord& h : run.hops) {
    if (!std::isfinite(h.forward_speed) || !std::isfinite(h.next_touchdown)) continue;
    TrackedHop row;
    row.touchdown = h.touchdown;
    row.next_touchdown = h.next_touchdown;
    const double mid = 0.5 * (h.touchdown + h.next_touchdown);
    row.desired_speed = profile.at(mid);
    row.segment = profile.segment(mid);
    row.measured_speed = h.forward_speed;
    if (const ScheduleSwitch* s = switchAt(switches, h.touchdown)) {
      row.commanded_speed = s->set.desired_speed;
      row.set = s->label;
    } else {
      row.commanded_speed = kNaN;
    }
    t.hops.push_back(row);
  }
  for (const ScheduleSwitch& s : switches) t.switches += s.initial ? 0 : 1;
  t.fell = run.fell();
  t.end_detail = run.detail;
  t.end_time = run.duration_simulated;
  t.desired_at_end = profile.at(t.end_time);
  if (const ScheduleSwitch* s = switchAt(switches, t.end_time)) t.set_at_end = s->label;
  t.segments = segmentsOf(profile, t.hops, t.end_time);
  return t;
}

std::string trackingCsv(const SpeedTracking& t) {
  std::ostringstream os;
  os << "hop,touchdown_s,next_touchdown_s,desired_speed_mps,commanded_speed_mps,"
        "measured_speed_mps,error_mps,segment,set\n";
  for (size_t i = 0; i < t.hops.size(); ++i) {
    const TrackedHop& h = t.hops[i];
    os << i + 1 << "," << fixed(h.touchdown, "%.4f") << "," << fixed(h.next_touchdown, "%.4f")
       << "," << fixed(h.desired_speed, "%.4f") << "," << fixed(h.commanded_speed, "%.4f") << ","
       << fixed(h.measured_speed, "%.4f") << ","
       << fixed(h.measured_speed - h.desired_speed, "%.4f") << "," << h.segment + 1 << ","
       << common::csvQuoted(h.set) << "\n";
  }
  return os.str();
}

std::string trackingSummaryLine(const SpeedTracking& t) {
  char head[256];
  if (t.fell) {
    std::snprintf(head, sizeof head,
                  "FELL at t = %.2f s (%s), desired speed %.2f m/s, set %s; %zu hops, %d set "
                  "changes before",
                  t.end_time, t.end_detail.c_str(), t.desired_at_end, t.set_at_end.c_str(),
                  t.hops.size(), t.switches);
  } else {
    std::snprintf(head, sizeof head, "no fall in %.4g s, %zu hops, %d set changes", t.end_time,
                  t.hops.size(), t.switches);
  }
  std::string line = head;
  line += "; tracking RMS per segment:";
  for (const SegmentTracking& s : t.segments) {
    char seg[96];
    std::snprintf(seg, sizeof seg, " %g-%g s %s,", s.start, s.end,
                  s.hops > 0 ? fixed(s.rms_error).c_str() : "-");
    line += seg;
  }
  line.back() = ' ';
  return line + "m/s";
}

std::string trackingMarkdown(const SpeedTracking& t, const std::string& heading) {
  std::ostringstream os;
  os << heading << "\n\n**" << trackingSummaryLine(t) << "**\n\n"
     << "Per profile segment (the error is the measured hop speed minus the profile at the "
        "middle of the hop):\n\n"
     << "| segment | time (s) | desired (m/s) | hops | mean error (m/s) | RMS error (m/s) |\n"
     << "|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < t.segments.size(); ++k) {
    const SegmentTracking& s = t.segments[k];
    os << "| " << k + 1 << " | " << fixed(s.start, "%.2f") << "–" << fixed(s.end, "%.2f") << " | "
       << fixed(s.speed_from, "%.2f") << " → " << fixed(s.speed_to, "%.2f") << " | " << s.hops
       << " | " << fixed(s.mean_error) << " | " << fixed(s.rms_error) << " |\n";
  }
  os << "\nPer hop:\n\n| hop | touchdown (s) | desired (m/s) | set's ẋ_d (m/s) | measured (m/s) "
        "| set |\n|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < t.hops.size(); ++i) {
    const TrackedHop& h = t.hops[i];
    os << "| " << i + 1 << " | " << fixed(h.touchdown) << " | " << fixed(h.desired_speed) << " | "
       << fixed(h.commanded_speed) << " | " << fixed(h.measured_speed) << " | " << h.set << " |\n";
  }
  return os.str();
}

namespace {

common::Figure trackingFigure(const SpeedTracking& t, const controller::SpeedProfile& profile,
                              const std::string& title) {
  std::ostringstream dat;
  dat.precision(10);
  // Block 0: the profile, sampled finely enough to show every ramp and step.
  dat << "# profile: t_s desired_speed_mps\n";
  const double end = std::max(t.end_time, profile.points.back().time);
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double time = end * i / n;
    dat << time << " " << profile.at(time) << "\n";
  }
  // Block 1: per hop, middle time, measured speed, set's ẋ_d.
  dat << "\n\n# hops: t_mid_s measured_speed_mps commanded_speed_mps\n";
  for (const TrackedHop& h : t.hops)
    dat << 0.5 * (h.touchdown + h.next_touchdown) << " " << h.measured_speed << " "
        << h.commanded_speed << "\n";
  if (t.hops.empty()) dat << "0 NaN NaN\n";
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\nset title "
     << common::gnuplotQuoted(title) << "\nset grid\nset key top left\n"
     << "set xlabel 'time (s)'\nset ylabel 'forward speed (m/s)'\n"
     << "set xrange [0:" << end << "]\n";
  if (t.fell)
    gp << "set arrow from " << t.end_time << ", graph 0 to " << t.end_time
       << ", graph 1 nohead lw 2 lc rgb '#d62728'\nset label "
       << common::gnuplotQuoted("fell") << " at " << t.end_time << ", graph 0.95 right offset -0.5,0 "
          "tc rgb '#d62728'\n";
  gp << "plot 'transition.dat' index 0 u 1:2 w l lw 2 lc rgb '#7f7f7f' t 'desired (profile)', "
        "'transition.dat' index 1 u 1:3 w steps lw 1 dt 2 lc rgb '#2ca02c' t \"set's ẋ_d at the "
        "hop's touchdown\", "
        "'transition.dat' index 1 u 1:2 w lp pt 7 ps 0.6 lw 1 lc rgb '#1f77b4' "
        "t 'measured (hop travel / hop period)'\n";
  common::Figure fig;
  fig.stem = "transition";
  fig.data = dat.str();
  fig.body = gp.str();
  fig.width = 1000;
  fig.height = 500;
  return fig;
}

}  // namespace

std::string writeTrackingOutputs(const std::string& dir, const SpeedTracking& tracking,
                                 const controller::SpeedProfile& profile,
                                 const std::string& title, const std::string& heading) {
  common::makeDirectories(dir);
  common::writeFileAtomic(dir + "/transition.csv", trackingCsv(tracking));
  common::writeFileAtomic(dir + "/transition.md", trackingMarkdown(tracking, heading));
  return common::writeFigure(trackingFigure(tracking, profile, title), dir);
}

void removeTrackingOutputs(const std::string& dir) {
  common::removeFigure(dir, "transition");
  std::error_code ec;
  for (const char* f : {"transition.csv", "transition.md"})
    std::filesystem::remove(std::filesystem::path(dir) / f, ec);
}

}  // namespace hoptune::sim
