#include "poincare/poincare_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "common/text.h"

namespace hoptune::poincare {

namespace {

/// Draws `figure` into `dir` (common::writeFigure).
PlotResult render(const common::Figure& figure, const std::string& dir) {
  PlotResult r;
  if (figure.body.empty()) {
    r.message = "nothing to plot";
    return r;
  }
  r.message = common::writeFigure(figure, dir);
  if (!r.message.empty()) return r;
  r.png = dir + "/" + figure.stem + ".png";
  r.ok = true;
  return r;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

int classIndex(MultiplierKind k) {
  switch (k) {
    case MultiplierKind::kStable: return 0;
    case MultiplierKind::kUnstable: return 1;
    case MultiplierKind::kMarginal: return 2;
    case MultiplierKind::kNeutral: return 3;
  }
  return 2;
}

/// Half the width of the complex-plane view: the multipliers' reach, but
/// at least 1.2 (the unit circle with room) and at most 2.5, so that one
/// multiplier of modulus 200 does not shrink the unit circle to a dot.
constexpr double kPlaneMax = 2.5;

}  // namespace

common::Figure multiplierFigure(const FloquetResult& floquet, const std::string& stem,
                                const std::string& title) {
  std::ostringstream data;
  data << std::setprecision(17)
       << "# re im modulus class(0 stable,1 unstable,2 marginal,3 neutral) rank\n";
  double reach = 1.2;
  std::vector<double> moduli;
  std::string off_scale;
  int rank = 0;
  for (const auto& m : floquet.multipliers) {
    data << m.value.real() << " " << m.value.imag() << " " << m.modulus << " "
         << classIndex(m.kind) << " " << ++rank << "\n";
    if (m.modulus > 0) moduli.push_back(m.modulus);  // a log axis shows these
    if (std::abs(m.value.real()) > kPlaneMax || std::abs(m.value.imag()) > kPlaneMax) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.4g", m.modulus);
      off_scale += (off_scale.empty() ? "" : ", ") + std::string(buf);
    } else {
      reach = std::max(reach, 1.1 * std::max(std::abs(m.value.real()), std::abs(m.value.imag())));
    }
  }
  const double extent = std::min(reach, kPlaneMax);
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  const std::string classes[4][3] = {{"0", "pt 7 ps 1.3 lc rgb '#1a9850'", "stable"},
                                     {"1", "pt 7 ps 1.3 lc rgb '#d73027'", "unstable"},
                                     {"2", "pt 7 ps 1.3 lc rgb '#fc8d59'", "marginal"},
                                     {"3", "pt 6 ps 1.8 lw 2 lc rgb '#4575b4'", "neutral"}};
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set multiplot layout 1,2 title "
     << common::gnuplotQuoted(title + " (spectral radius excl. neutral " +
                              num(floquet.spectral_radius_excluding_neutral) + ", " +
                              toString(floquet.verdict) + ")")
     << "\n"
     << "set grid\nset key outside below horizontal\n"
     // Panel 1: the complex plane.
     << "set size square\nset parametric\nset trange [0:2*pi]\n"
     << "set xrange [" << -extent << ":" << extent << "]\nset yrange [" << -extent << ":" << extent
     << "]\nset xlabel 'Re λ'\nset ylabel 'Im λ'\n";
  if (!off_scale.empty())
    gp << "set label 1 " << common::gnuplotQuoted("off scale: |λ| = " + off_scale)
       << " at graph 0.03, graph 0.95 left front\n";
  gp << "plot cos(t), sin(t) w l lc rgb 'gray40' t 'unit circle |λ| = 1'";
  for (const auto& c : classes)
    gp << ", " << f << " u ($4==" << c[0] << "?$1:1/0):2 w p " << c[1] << " t '" << c[2] << "'";
  gp << "\n"
     // Panel 2: the moduli by rank.
     << "unset parametric\nunset label 1\nset size nosquare\nset autoscale\n"
     << "set xlabel 'rank (largest first)'\nset ylabel '|λ|'\n"
     << "set xrange [0.5:" << num(rank + 0.5) << "]\n";
  // |λ| = 1 inside the frame, never on its border.
  double top = 1.0, bottom = 1.0;
  for (double m : moduli) {
    top = std::max(top, m);
    bottom = std::min(bottom, m);
  }
  if (common::spansDecades(moduli))
    gp << "set logscale y\nset format y '%g'\nset yrange [" << num(bottom / 3) << ":"
       << num(top * 3) << "]\n";
  else
    gp << "set yrange [0:" << num(std::max(1.2, 1.1 * top)) << "]\n";
  if (rank <= 12) gp << "set xtics 1\n";
  // One key (the first panel's) for both; the reference line is labelled
  // where it is drawn.
  gp << "unset key\nset label 2 '|λ| = 1' at graph 0.98, first 1 right offset 0,0.7 front\n"
     << "plot 1 w l lw 1.5 dt 2 lc rgb 'black' notitle";
  for (const auto& c : classes)
    gp << ", " << f << " u 5:($4==" << c[0] << " && $3>0?$3:1/0) w p " << c[1] << " notitle";
  gp << "\nunset multiplot\n";
  common::Figure fig;
  fig.stem = stem;
  fig.data = data.str();
  fig.body = gp.str();
  fig.width = 1100;
  fig.height = 560;
  return fig;
}

PlotResult writeMultiplierPlot(const FloquetResult& floquet, const std::string& dir,
                               const std::string& stem, const std::string& title) {
  if (!floquet.ok) return {false, "", "no Floquet analysis: " + floquet.failure};
  return render(multiplierFigure(floquet, stem, title), dir);
}

common::Figure decayFigure(const DecayCheck& decay, const std::string& stem,
                           const std::string& title) {
  std::ostringstream data;
  data << std::setprecision(17) << "# one block per trajectory: stride modal_norm state_norm predicted\n";
  for (const auto& t : decay.trajectories) {
    data << "# sign " << t.sign << "\n";
    for (std::size_t k = 0; k < t.deviation.size(); ++k) {
      const double predicted =
          t.modal_deviation.front() * std::pow(decay.predicted, static_cast<double>(k));
      data << k << " " << t.modal_deviation[k] << " " << t.deviation[k] << " " << predicted << "\n";
    }
    data << "\n\n";
  }
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set title " << common::gnuplotQuoted(title + ": predicted |λ| " + num(decay.predicted) +
                                              ", measured " + num(decay.measured))
     << "\n"
     << "set logscale y\nset format y '%g'\nset grid\nset xlabel 'stride k'\n"
     << "set ylabel 'scaled deviation from x* (1)'\nset key outside right top vertical Left reverse\n"
     << "plot ";
  for (std::size_t i = 0; i < decay.trajectories.size(); ++i) {
    const std::string sign = decay.trajectories[i].sign > 0 ? "+" : "−";
    gp << f << " index " << i << " u 1:2 w lp pt 7 t 'modal norm (" << sign
       << ")', " << f << " index " << i << " u 1:3 w lp pt 4 dt 2 t 'state norm ("
       << sign << ")', " << f << " index " << i
       << " u 1:4 w l lw 2 lc rgb 'black' dt 3 t " << (i == 0 ? "'predicted d_0·|λ|^k'" : "''")
       << (i + 1 < decay.trajectories.size() ? ", \\\n  " : "\n");
  }
  common::Figure fig;
  fig.stem = stem;
  fig.data = data.str();
  fig.body = gp.str();
  fig.width = 900;
  fig.height = 520;
  return fig;
}

PlotResult writeDecayPlot(const DecayCheck& decay, const std::string& dir,
                          const std::string& stem, const std::string& title) {
  if (decay.trajectories.empty()) return {false, "", "no decay trajectories: " + decay.failure};
  return render(decayFigure(decay, stem, title), dir);
}

common::Figure basinFigure(const BasinTable& table, const std::string& stem,
                           const std::string& title) {
  std::ostringstream data;
  data << std::setprecision(17) << "# offsets..., fate (0 recovered, 1 not recovered, 2 failed)\n";
  for (const auto& p : table.points) {
    for (double o : p.offsets) data << o << " ";
    if (table.axes.size() == 1) data << "0 ";
    data << (p.recovered ? 0 : (p.failure.empty() ? 1 : 2)) << "\n";
  }
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  const std::string x = common::gnuplotQuoted("offset of " + table.axes[0]);
  const std::string y = table.axes.size() > 1 ? common::gnuplotQuoted("offset of " + table.axes[1]) : "''";
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set title " << common::gnuplotQuoted(title + " (" + std::to_string(table.recovered) + "/" +
                                              std::to_string(table.points.size()) + " recovered)")
     << "\n"
     << "set xlabel " << x << "\nset ylabel " << y << "\nset grid\nset key outside below horizontal\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
     << "plot " << f << " u 1:($3==0?$2:1/0) w p pt 5 lc rgb '#1a9850' t 'recovered', \\\n"
     << "  " << f << " u 1:($3==1?$2:1/0) w p pt 5 lc rgb '#fc8d59' t 'not recovered', \\\n"
     << "  " << f << " u 1:($3==2?$2:1/0) w p pt 5 lc rgb '#d73027' t 'failed'\n";
  common::Figure fig;
  fig.stem = stem;
  fig.data = data.str();
  fig.body = gp.str();
  fig.width = 750;
  fig.height = 650;
  return fig;
}

PlotResult writeBasinPlot(const BasinTable& table, const std::string& dir,
                          const std::string& stem, const std::string& title) {
  if (table.axes.empty() || table.axes.size() > 2)
    return {false, "", "a basin plot needs one or two axes"};
  return render(basinFigure(table, stem, title), dir);
}

int returnMapCoordinate(const DecayCheck& decay, const ::Eigen::VectorXd& scales,
                        const std::vector<std::string>& names,
                        const std::vector<std::string>& among) {
  const ::Eigen::Index n = decay.direction.size();
  if (n == 0 || n != scales.size()) return 0;
  auto candidate = [&](::Eigen::Index i) {
    return static_cast<std::size_t>(i) < names.size() &&
           std::find(among.begin(), among.end(), names[static_cast<std::size_t>(i)]) != among.end();
  };
  bool any = false;
  for (::Eigen::Index i = 0; i < n; ++i) any = any || candidate(i);
  int best = 0;
  double best_size = -1;
  for (::Eigen::Index i = 0; i < n; ++i) {
    if (any && !candidate(i)) continue;
    const double size = std::abs(decay.direction[i] / scales[i]);
    if (size > best_size) {
      best_size = size;
      best = static_cast<int>(i);
    }
  }
  return best;
}

common::Figure returnMapFigure(const DecayCheck& decay, const ::Eigen::VectorXd& fixed_point,
                               int i, const std::string& name, const std::string& unit,
                               const std::string& stem, const std::string& title) {
  common::Figure fig;
  fig.stem = stem;
  std::ostringstream data;
  data << std::setprecision(17) << "# index 0: x_k x_k+1 of " << name
       << ", one block per trajectory\n";
  double lo = fixed_point.size() > i ? fixed_point[i] : NAN, hi = lo;
  int pairs = 0;
  for (const auto& t : decay.trajectories) {
    data << "# sign " << t.sign << "\n";
    for (std::size_t k = 0; k + 1 < t.points.size(); ++k) {
      const double a = t.points[k][i], b = t.points[k + 1][i];
      data << a << " " << b << "\n";
      lo = std::min({lo, a, b});
      hi = std::max({hi, a, b});
      ++pairs;
    }
    data << "\n";
  }
  if (pairs == 0 || !std::isfinite(lo) || !std::isfinite(hi)) return fig;
  const double pad = std::max(0.08 * (hi - lo), 1e-12 * std::max(1.0, std::abs(hi)));
  lo -= pad;
  hi += pad;
  data << "\n# index 1: the identity line x_k+1 = x_k\n" << lo << " " << lo << "\n" << hi << " " << hi
       << "\n\n\n# index 2: the fixed point\n" << fixed_point[i] << " " << fixed_point[i] << "\n";
  const bool real = std::abs(decay.dominant.imag()) <= 1e-12 * std::abs(decay.dominant);
  if (real) {
    const double l = decay.dominant.real(), c = fixed_point[i];
    data << "\n\n# index 3: x_k+1 = x* + λ (x_k − x*), λ = " << l << "\n"
         << lo << " " << c + l * (lo - c) << "\n" << hi << " " << c + l * (hi - c) << "\n";
  }
  // The data holds the values themselves; the axes show their offset from
  // the fixed point, whose value the title gives (a perturbation of 1e-5 on
  // a value near 1 leaves no readable tick labels otherwise).
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  const std::string c = num(fixed_point[i]);
  const std::string u = unit.empty() ? "" : " (" + unit + ")";
  const std::string off = name + " − " + name + "*";
  const std::string xy = " u ($1-c):($2-c)";
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set title " << common::gnuplotQuoted(title + ": " + name + " from one apex to the next, " +
                                              name + "* = " + c + (unit.empty() ? "" : " " + unit))
     << "\nc = " << c << "\n"
     // The lines end on the frame's corners: clip two draws a segment whose
     // ends both round to just outside it.
     << "set size square\nset grid\nset clip two\nset key outside right top vertical Left reverse\n"
     << "set xrange [" << num(lo - fixed_point[i]) << ":" << num(hi - fixed_point[i])
     << "]\nset yrange [" << num(lo - fixed_point[i]) << ":" << num(hi - fixed_point[i]) << "]\n"
     << "set format x '%g'\nset format y '%g'\nset xtics rotate by -30\n"
     << "set xlabel " << common::gnuplotQuoted(off + " at apex k" + u) << "\n"
     << "set ylabel " << common::gnuplotQuoted(off + " at apex k+1" + u) << "\n"
     << "plot " << f << " index 1" << xy << " w l lw 1.5 dt 2 lc rgb 'black' t 'identity x_k+1 = x_k', "
     << f << " index 0" << xy << " w lp pt 7 ps 0.9 lc rgb '#1f77b4' t 'decay-check iterates', ";
  if (real)
    gp << f << " index 3" << xy << " w l lw 1.2 lc rgb '#d62728' t "
       << common::gnuplotQuoted("slope λ = " + num(decay.dominant.real())) << ", ";
  gp << f << " index 2" << xy << " w p pt 6 ps 2 lw 2 lc rgb 'black' t 'fixed point x*'\n";
  fig.data = data.str();
  fig.body = gp.str();
  fig.width = 820;
  fig.height = 600;
  return fig;
}

PlotResult writeReturnMapPlot(const DecayCheck& decay, const ::Eigen::VectorXd& fixed_point, int i,
                              const std::string& name, const std::string& unit,
                              const std::string& dir, const std::string& stem,
                              const std::string& title) {
  if (i < 0 || i >= fixed_point.size()) return {false, "", "no such coordinate"};
  return render(returnMapFigure(decay, fixed_point, i, name, unit, stem, title), dir);
}

common::Figure sweepFigure(const std::vector<double>& speeds, const std::vector<double>& radii,
                           const std::vector<bool>& cycle, const std::string& stem,
                           const std::string& title) {
  std::ostringstream data;
  data << std::setprecision(10);
  std::vector<double> shown;
  double hi = 1.0, lo = 1.0;
  for (std::size_t k = 0; k < speeds.size() && k < radii.size(); ++k) {
    if (!std::isfinite(radii[k])) continue;
    const bool has_cycle = k >= cycle.size() || cycle[k];
    data << speeds[k] << " " << radii[k] << " " << (has_cycle ? 1 : 0) << "\n";
    shown.push_back(radii[k]);
    hi = std::max(hi, radii[k]);
    if (radii[k] > 0) lo = std::min(lo, radii[k]);
  }
  const bool log = common::spansDecades(shown);
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set title " << common::gnuplotQuoted(title) << "\n"
     << "set grid\nset key outside below vertical Left reverse\n"
     << "set xlabel 'desired speed ẋ_d (m/s)'\nset ylabel 'spectral radius ρ (1)'\n"
     << "set offsets graph 0.05, graph 0.05, 0, 0\n";
  // ρ = 1 always inside the range, off the border.
  if (log)
    gp << "set logscale y\nset format y '%g'\nset yrange [" << num(lo / 2) << ":" << num(hi * 2)
       << "]\n";
  else
    gp << "set yrange [0:" << num(1.15 * hi) << "]\n";
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  gp << "plot " << f << " u 1:2 w l lw 1.5 lc rgb '#1f77b4' notitle, "
     << f << " u 1:($3==1?$2:1/0) w p pt 7 ps 1.3 lc rgb '#1f77b4' t 'spectral radius of the cycle', "
     << f << " u 1:($3==0?$2:1/0) w p pt 6 ps 1.5 lw 2 lc rgb '#d62728' "
        "t 'no fixed point: radius of the linearization at the last point', "
        "1 w l lw 1.5 dt 2 lc rgb 'black' t 'ρ = 1 (stability boundary)'\n";
  common::Figure fig;
  fig.stem = stem;
  fig.data = data.str();
  fig.body = shown.empty() ? "" : gp.str();
  fig.width = 760;
  fig.height = 480;
  return fig;
}

PlotResult writeSweepPlot(const std::vector<double>& speeds, const std::vector<double>& radii,
                          const std::vector<bool>& cycle, const std::string& dir,
                          const std::string& stem, const std::string& title) {
  return render(sweepFigure(speeds, radii, cycle, stem, title), dir);
}

}  // namespace hoptune::poincare
