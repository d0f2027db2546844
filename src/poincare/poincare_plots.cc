#include "poincare/poincare_plots.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iomanip>
#include <sstream>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/text.h"

namespace hoptune::poincare {

namespace {

// Writes the data and the script, then runs gnuplot from `dir` so that the
// script refers to its files by name only.
PlotResult render(const std::string& dir, const std::string& stem, const std::string& data,
                  const std::string& script) {
  PlotResult r;
  try {
    common::makeDirectories(dir);
    common::writeFileAtomic(dir + "/" + stem + ".dat", data);
    common::writeFileAtomic(dir + "/" + stem + ".gp", script);
  } catch (const std::exception& e) {
    r.message = e.what();
    return r;
  }
  // gnuplot starts in `dir`, so the script names its files without a path.
  r.message = common::runGnuplot(stem + ".gp", dir);
  if (!r.message.empty()) return r;
  r.png = dir + "/" + stem + ".png";
  struct stat st {};
  if (stat(r.png.c_str(), &st) != 0 || st.st_size == 0) {
    r.message = "gnuplot wrote no " + r.png;
    return r;
  }
  r.ok = true;
  return r;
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

}  // namespace

PlotResult writeMultiplierPlot(const FloquetResult& floquet, const std::string& dir,
                               const std::string& stem, const std::string& title) {
  if (!floquet.ok) return {false, "", "no Floquet analysis: " + floquet.failure};
  std::ostringstream data;
  data << std::setprecision(17) << "# re im modulus class(0 stable,1 unstable,2 marginal,3 neutral)\n";
  double extent = 1.2;
  for (const auto& m : floquet.multipliers) {
    data << m.value.real() << " " << m.value.imag() << " " << m.modulus << " "
         << classIndex(m.kind) << "\n";
    extent = std::max(extent, 1.1 * m.modulus);
  }
  const std::string f = common::gnuplotQuoted(stem + ".dat");
  std::ostringstream gp;
  gp << "set terminal pngcairo size 700,700 font 'Sans,10'\n"
     << "set output " << common::gnuplotQuoted(stem + ".png") << "\n"
     << "set title " << common::gnuplotQuoted(title + " (spectral radius excl. neutral " +
                                     std::to_string(floquet.spectral_radius_excluding_neutral) +
                                     ", " + toString(floquet.verdict) + ")")
     << "\n"
     << "set size square\nset grid\nset parametric\nset trange [0:2*pi]\n"
     << "set xrange [" << -extent << ":" << extent << "]\n"
     << "set yrange [" << -extent << ":" << extent << "]\n"
     << "set xlabel 'Re {/Symbol l}'\nset ylabel 'Im {/Symbol l}'\n"
     << "set key outside bottom center horizontal\n"
     << "plot cos(t), sin(t) with lines lc rgb 'gray40' title 'unit circle', \\\n"
     << "  " << f << " using ($4==0?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#1a9850' title 'stable', \\\n"
     << "  " << f << " using ($4==1?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#d73027' title 'unstable', \\\n"
     << "  " << f << " using ($4==2?$1:1/0):2 with points pt 7 ps 1.5 lc rgb '#fc8d59' title 'marginal', \\\n"
     << "  " << f << " using ($4==3?$1:1/0):2 with points pt 6 ps 2 lw 2 lc rgb '#4575b4' title 'neutral'\n";
  return render(dir, stem, data.str(), gp.str());
}

PlotResult writeDecayPlot(const DecayCheck& decay, const std::string& dir,
                          const std::string& stem, const std::string& title) {
  if (decay.trajectories.empty()) return {false, "", "no decay trajectories: " + decay.failure};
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
  gp << "set terminal pngcairo size 800,550 font 'Sans,10'\n"
     << "set output " << common::gnuplotQuoted(stem + ".png") << "\n"
     << "set title " << common::gnuplotQuoted(title + ": predicted |lambda| " + std::to_string(decay.predicted) +
                                     ", measured " + std::to_string(decay.measured))
     << "\n"
     << "set logscale y\nset format y '10^{%L}'\nset grid\nset xlabel 'stride k'\n"
     << "set ylabel 'scaled deviation'\nset key top right\n"
     << "plot ";
  for (std::size_t i = 0; i < decay.trajectories.size(); ++i) {
    const std::string sign = decay.trajectories[i].sign > 0 ? "+" : "-";
    gp << f << " index " << i << " using 1:2 with linespoints pt 7 title 'modal norm (" << sign
       << ")', " << f << " index " << i << " using 1:3 with linespoints pt 4 dt 2 title 'state norm ("
       << sign << ")', " << f << " index " << i
       << " using 1:4 with lines lw 2 lc rgb 'black' dt 3 title " << (i == 0 ? "'predicted'" : "''")
       << (i + 1 < decay.trajectories.size() ? ", \\\n  " : "\n");
  }
  return render(dir, stem, data.str(), gp.str());
}

PlotResult writeBasinPlot(const BasinTable& table, const std::string& dir,
                          const std::string& stem, const std::string& title) {
  if (table.axes.empty() || table.axes.size() > 2)
    return {false, "", "a basin plot needs one or two axes"};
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
  gp << "set terminal pngcairo size 750,650 font 'Sans,10'\n"
     << "set output " << common::gnuplotQuoted(stem + ".png") << "\n"
     << "set title " << common::gnuplotQuoted(title + " (" + std::to_string(table.recovered) + "/" +
                                     std::to_string(table.points.size()) + " recovered)")
     << "\n"
     << "set xlabel " << x << "\nset ylabel " << y << "\nset grid\nset key outside bottom center horizontal\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
     << "plot " << f << " using 1:($3==0?$2:1/0) with points pt 5 lc rgb '#1a9850' title 'recovered', \\\n"
     << "  " << f << " using 1:($3==1?$2:1/0) with points pt 5 lc rgb '#fc8d59' title 'not recovered', \\\n"
     << "  " << f << " using 1:($3==2?$2:1/0) with points pt 5 lc rgb '#d73027' title 'failed'\n";
  return render(dir, stem, data.str(), gp.str());
}

}  // namespace hoptune::poincare
