#include "common/gnuplot.h"
#include "common/text.h"
#include "optimize/study_compare.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "optimize/candidate_evaluator.h"
#include "optimize/study.h"
#include "common/atomic_file.h"
#include "sim/run_output.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;

struct History {
  std::string name;
  std::vector<double> penalized;
  std::vector<bool> failed;
};

History readHistory(const std::string& dir) {
  History h;
  h.name = fs::path(dir).filename().string();
  std::ifstream in(dir + "/history.csv");
  if (!in) throw StudyError(dir + "/history.csv: cannot open");
  std::string line;
  std::getline(in, line);
  if (line.rfind("eval,cost,penalized,failed", 0) != 0)
    throw StudyError(dir + "/history.csv: not a study history (header '" + line + "')");
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string eval, cost, pen, fail;
    std::getline(ss, eval, ',');
    std::getline(ss, cost, ',');
    std::getline(ss, pen, ',');
    std::getline(ss, fail, ',');
    h.penalized.push_back(std::stod(pen));
    h.failed.push_back(fail == "1");
  }
  try {
    std::ifstream si(dir + "/study.yaml");
    std::string l;
    while (std::getline(si, l))
      if (l.rfind("  name: ", 0) == 0) {  // algorithm.name, the only indented 'name'
        h.name += " (" + l.substr(8) + ")";
        break;
      }
  } catch (...) {
  }
  return h;
}

}  // namespace

std::string compareConvergence(const std::vector<std::string>& dirs, const std::vector<int>& marks,
                               const std::string& out_stem) {
  std::vector<History> hs;
  for (const auto& d : dirs) hs.push_back(readHistory(d));
  std::ostringstream md;
  md << "| run | evaluations | failed |";
  for (int m : marks) md << " best after " << m << " |";
  md << " final best |\n|---|---|---|";
  for (size_t i = 0; i < marks.size(); ++i) md << "---|";
  md << "---|\n";
  for (const auto& h : hs) {
    int failed = 0;
    for (bool f : h.failed) failed += f;
    md << "| " << h.name << " | " << h.penalized.size() << " | " << failed << " |";
    double best = INFINITY;
    size_t k = 0;
    for (int m : marks) {
      for (; k < h.penalized.size() && static_cast<int>(k) < m; ++k) best = std::min(best, h.penalized[k]);
      md << " " << (static_cast<int>(h.penalized.size()) >= m ? common::tableNumber(best) : "–") << " |";
    }
    for (; k < h.penalized.size(); ++k) best = std::min(best, h.penalized[k]);
    md << " " << common::tableNumber(best) << " |\n";
  }
  // Best-so-far curves, one data block per run; the figure's files sit
  // beside out_stem.md and name each other without a folder.
  const std::filesystem::path stem_path(out_stem);
  const std::string dir = stem_path.has_parent_path() ? stem_path.parent_path().string() : ".";
  const std::string stem = stem_path.filename().string();
  std::ostringstream dat, plot;
  for (size_t r = 0; r < hs.size(); ++r) {
    double best = INFINITY;
    for (size_t k = 0; k < hs[r].penalized.size(); ++k) {
      best = std::min(best, hs[r].penalized[k]);
      dat << k + 1 << " " << best << "\n";
    }
    dat << "\n\n";
    plot << (r ? ", " : "plot ") << common::gnuplotQuoted(stem + ".dat") << " index " << r
         << " w steps lw 2 t " << common::gnuplotQuoted(hs[r].name);
  }
  common::writeFileAtomic(out_stem + ".md", md.str());
  common::Figure fig;
  fig.stem = stem;
  fig.data = dat.str();
  fig.body = "set encoding utf8\nset termoption noenhanced\nset grid\nset logscale y\n"
             "set key outside right top vertical Left reverse\n"
             "set xlabel 'evaluation'\nset ylabel 'best cost so far, penalized (1)'\n" +
             plot.str() + "\n";
  fig.width = 900;
  fig.height = 480;
  const std::string err = common::writeFigure(fig, dir);
  if (!err.empty()) std::fprintf(stderr, "compare: plot: %s\n", err.c_str());
  return md.str();
}

std::string compareHeldOut(const std::string& held_out_study, const std::vector<std::string>& dirs,
                           const std::string& out_md,
                           const std::function<std::string(const std::string&)>& resolve) {
  const Study study = loadStudy(resolve(held_out_study), resolve);
  if (study.held_out.members == 0)
    throw StudyError(held_out_study + ": key 'held_out.members' is 0; the study has no held-out "
                     "ensemble");
  const sim::ModelParams model = sim::loadModelParams(resolve(study.model_file));
  const controller::FsmParams start = controller::readFsmParams(resolve(study.start_file));
  std::ostringstream md;
  md << "Held-out ensemble of `" << held_out_study << "`: " << study.held_out.members
     << " models (seed " << study.held_out.seed << "), " << study.duration
     << " s runs at ẋ_d = " << common::tableNumber(study.speeds.front(), "%.2f")
     << " m/s, the study's objective over the last " << study.window << " hops.\n\n"
     << "| tuned set | mean cost | worst cost | falls | mean speed RMS [m/s] | mean pitch max [deg] |\n"
     << "|---|---|---|---|---|---|\n";
  Study scoring = study;
  scoring.ensemble = study.held_out;
  for (const auto& dir : dirs) {
    const controller::FsmParams p = controller::readFsmParams(dir + "/best_params.yaml");
    std::vector<CandidateScore> s;
    double sum = 0, worst = -INFINITY, rms = 0, pmax = 0;
    int falls = 0, ok = 0;
    for (double v : study.speeds) {
      CandidateEvaluator ev(scoring, start, makeScenarios(model, scoring, v, study.held_out));
      const CandidateScore c = ev.evaluate({p}).front();
      for (const auto& sc : c.scenarios) {
        sum += sc.cost;
        worst = std::max(worst, sc.cost);
        if (sc.failed) {
          ++falls;
        } else {
          ++ok;
          rms += sc.terms.speed_rms;
          pmax += sc.metrics.pitch_max;
        }
      }
    }
    const double mean = sum / (falls + ok);
    md << "| `" << dir << "` | " << common::tableNumber(mean) << " | " << common::tableNumber(worst) << " | " << falls << " of "
       << falls + ok << " | " << common::tableNumber(ok ? rms / ok : NAN, "%.3f") << " | "
       << common::tableNumber(ok ? pmax / ok * 180 / M_PI : NAN, "%.1f") << " |\n";
  }
  common::writeFileAtomic(out_md, md.str());
  return md.str();
}

}  // namespace hoptune::optimize
