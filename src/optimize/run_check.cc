#include "optimize/run_check.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/process.h"
#include "sim/model_params.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The subcommands whose outputs are recorded runs; a record naming any other
// is refused rather than run.
const std::set<std::string> kRecordedCommands = {"simulate", "actuator", "sweep", "poincare"};

// Fields that differ between identical runs (timing, threads) or are checked
// on their own row (model hash) or only document the run (command, revision).
const std::set<std::string> kNotCompared = {"command",  "git_revision",    "model_hash",
                                            "wall_time", "realtime_factor", "threads"};

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    json j;
    in >> j;
    return j;
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

// A table cell: no line breaks, and '|' escaped for the Markdown table.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') out += ' ';
    else if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

std::string valueText(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    char b[48];
    std::snprintf(b, sizeof b, "%.12g", v.get<double>());
    return b;
  }
  if (v.is_array()) return std::to_string(v.size()) + " entries";
  if (v.is_object()) return "an object";
  std::string s = v.dump();
  if (s.size() > 100) s = s.substr(0, 97) + "...";
  return s;
}

std::string join(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) {
    const bool quote = a.empty() || a.find_first_of(" \t'\"$\\|&;<>()*?[]#~") != std::string::npos;
    out += (out.empty() ? "" : " ") + (quote ? "'" + a + "'" : a);
  }
  return out;
}

std::string speedLabel(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// "characteristic/passive_drop": the folder and its parent, to tell apart
// folders of the same name (section5/library, ...).
std::string displayName(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string parent = p.parent_path().filename().string();
  return parent.empty() ? p.filename().string() : parent + "/" + p.filename().string();
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// ---- comparison ------------------------------------------------------------

class Comparer {
 public:
  explicit Comparer(double tol) : tol_(tol) {}

  void walk(const json& rec, const json* now, const std::string& path,
            std::vector<std::string> comps, bool in_array) {
    if (rec.is_object()) {
      if (!now || !now->is_object()) {
        value(comps, in_array, path, false, 0, valueText(rec), now ? valueText(*now) : "missing");
        return;
      }
      for (const auto& [k, v] : rec.items()) {
        if (kNotCompared.count(k)) continue;
        std::vector<std::string> c = comps;
        c.push_back(k);
        walk(v, now->contains(k) ? &(*now)[k] : nullptr, path.empty() ? k : path + "." + k, c,
             in_array);
      }
      return;
    }
    if (rec.is_array()) {
      if (comps.empty()) comps.push_back("");
      comps.back() += "[]";
      if (!now || !now->is_array()) {
        value(comps, in_array, path, false, 0, valueText(rec), now ? valueText(*now) : "missing");
        return;
      }
      if (rec.size() != now->size()) {
        std::vector<std::string> c = comps;
        c.back() += " length";
        value(c, false, path + " length", false, 0, std::to_string(rec.size()),
              std::to_string(now->size()));
      }
      for (size_t i = 0; i < std::min(rec.size(), now->size()); ++i)
        walk(rec[i], &(*now)[i], path + "[" + std::to_string(i) + "]", comps, true);
      return;
    }
    if (!now) {
      value(comps, in_array, path, false, 0, valueText(rec), "missing");
      return;
    }
    bool same = false;
    double rel = 0;
    if (rec.is_number() && now->is_number()) {
      const double a = rec.get<double>(), b = now->get<double>();
      const double d = std::abs(a - b), scale = std::max(std::abs(a), std::abs(b));
      rel = scale > 0 ? d / scale : 0;
      same = a == b || d <= tol_ * scale;
    } else {
      same = rec == *now;
      rel = same ? 0 : INFINITY;
    }
    value(comps, in_array, path, same, rel, valueText(rec), valueText(*now));
  }

  void rows(const std::string& name, const std::string& file, const std::string& speed,
            CheckReport& rep) const {
    for (const Group& g : groups_) {
      const std::string where = file.empty() ? "" : file + " ";
      CheckRow r{name, speed, "", "", "", g.differ == 0};
      if (g.values == 1 && !g.array) {
        r.criterion = "reproduces: " + where + g.path0;
        r.recorded = g.rec0;
        r.now = g.now0;
      } else if (g.differ == 0) {
        r.criterion = "reproduces: " + where + g.key + " (" + std::to_string(g.values) +
                      (g.values == 1 ? " value)" : " values)");
        r.recorded = std::to_string(g.values) + (g.values == 1 ? " value" : " values");
        char b[64];
        std::snprintf(b, sizeof b, "max rel. diff %.2g", g.max_rel);
        r.now = g.max_rel == 0 ? "identical" : b;
      } else {
        r.criterion = "reproduces: " + where + g.fpath + " (" + std::to_string(g.differ) + " of " +
                      std::to_string(g.values) + " values in " + g.key + " differ)";
        r.recorded = g.frec;
        r.now = g.fnow;
      }
      r.criterion = cell(r.criterion);
      r.recorded = cell(r.recorded);
      r.now = cell(r.now);
      rep.rows.push_back(std::move(r));
    }
  }

 private:
  struct Group {
    std::string key;
    bool array = false;
    int values = 0, differ = 0;
    double max_rel = 0;
    std::string path0, rec0, now0;  // the first value
    std::string fpath, frec, fnow;  // the first that differs
  };

  void value(const std::vector<std::string>& comps, bool in_array, const std::string& path,
             bool same, double rel, const std::string& rec, const std::string& now) {
    // A group: the first two components of the path, array indices dropped
    // (metrics.mean_speed, per_hop[].apex, fixed_point.x).
    std::string key;
    for (size_t i = 0; i < comps.size() && i < 2; ++i) key += (i ? "." : "") + comps[i];
    if (key.empty()) key = "(the file)";
    auto [it, fresh] = index_.try_emplace(key, groups_.size());
    if (fresh) {
      groups_.emplace_back();
      groups_.back().key = key;
    }
    Group& g = groups_[it->second];
    g.array = g.array || in_array || comps.size() > 2;
    if (g.values++ == 0) {
      g.path0 = path.empty() ? key : path;
      g.rec0 = rec;
      g.now0 = now;
    }
    if (std::isfinite(rel)) g.max_rel = std::max(g.max_rel, rel);
    if (!same && g.differ++ == 0) {
      g.fpath = path.empty() ? key : path;
      g.frec = rec;
      g.fnow = now;
    }
  }

  double tol_;
  std::vector<Group> groups_;
  std::map<std::string, size_t> index_;
};

// ---- the folder's files ----------------------------------------------------

// A sub-folder checked on its own: a study, another sweep or Poincaré run,
// or (below a folder that is not a sweep) any recorded run.
bool separateFolder(const fs::path& sub, bool parent_is_sweep) {
  if (isFile(sub / "study.yaml") || isFile(sub / "sweep.json") || isFile(sub / "stability.json"))
    return true;
  return isFile(sub / "summary.json") && !parent_is_sweep;
}

// The JSON files a run folder holds, relative to it: its own, and those of a
// sweep's per-speed folders.
std::vector<std::string> runJsonFiles(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  const bool sweep = isFile(fs::path(dir) / "sweep.json");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".json") {
      out.push_back(e.path().filename().string());
    } else if (e.is_directory() && sweep && !separateFolder(e.path(), true)) {
      for (const auto& f : fs::directory_iterator(e.path(), ec))
        if (f.is_regular_file() && f.path().extension() == ".json")
          out.push_back(e.path().filename().string() + "/" + f.path().filename().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The speed column of a file's rows: speed_0.50/summary.json -> 0.50, a
// record with a desired speed -> that, else "-".
std::string fileSpeed(const std::string& rel, const json& rec) {
  const std::string top = fs::path(rel).parent_path().string();
  if (top.rfind("speed_", 0) == 0) return top.substr(6);
  if (rec.is_object() && rec.contains("desired_speed") && rec["desired_speed"].is_number())
    return speedLabel(rec["desired_speed"].get<double>());
  return "-";
}

std::string runSpeed(const json& run) {
  for (const char* k : {"desired_speed", "speed"})
    if (run.is_object() && run.contains(k) && run[k].is_number()) return speedLabel(run[k].get<double>());
  return "-";
}

// Compares one file, a sweep's "runs" one run per row group (by its speed).
void compareFile(const json& rec, const json& now, const std::string& name, const std::string& rel,
                 double tol, CheckReport& rep) {
  const bool runs = rec.is_object() && rec.contains("runs") && rec["runs"].is_array() &&
                    now.is_object() && now.contains("runs") && now["runs"].is_array();
  if (!runs) {
    compareRecorded(rec, now, name, rel, fileSpeed(rel, rec), tol, rep);
    return;
  }
  json rec_top = rec, now_top = now;
  rec_top.erase("runs");
  now_top.erase("runs");
  compareRecorded(rec_top, now_top, name, rel, "-", tol, rep);
  const json& a = rec["runs"];
  const json& b = now["runs"];
  if (a.size() != b.size())
    rep.rows.push_back({name, "-", "reproduces: " + rel + " number of runs", std::to_string(a.size()),
                        std::to_string(b.size()), false});
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    compareRecorded(a[i], b[i], name, rel, runSpeed(a[i]), tol, rep);
}

// ---- command lines and logs ----------------------------------------------

std::string lastLines(const std::string& path, int n) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    // A progress line rewrites itself after '\r': keep its last version.
    std::string last, part;
    std::istringstream parts(line);
    while (std::getline(parts, part, '\r'))
      if (!part.empty()) last = part;
    if (!last.empty()) lines.push_back(last);
  }
  std::string out;
  for (size_t i = lines.size() > static_cast<size_t>(n) ? lines.size() - n : 0; i < lines.size(); ++i)
    out += (out.empty() ? "" : " / ") + lines[i];
  return out;
}

// The value of `--flag V` or `--flag=V` in a command line, or "".
std::string flagValue(const std::vector<std::string>& cmd, const std::string& flag) {
  for (size_t i = 0; i < cmd.size(); ++i) {
    if (cmd[i] == flag && i + 1 < cmd.size()) return cmd[i + 1];
    if (cmd[i].rfind(flag + "=", 0) == 0) return cmd[i].substr(flag.size() + 1);
  }
  return "";
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The command that most likely wrote a folder without a recorded command,
// from what its record says (a hint: options it did not record are not
// known, e.g. a sweep's --snapshots).
std::string regenerateHint(const std::string& dir, const std::string& file, const json& rec) {
  const std::string out = " --out " + dir;
  if (file == "sweep.json") {
    const json runs = rec.is_array() ? rec : rec.value("runs", json::array());
    if (!runs.empty() && runs[0].is_object() && runs[0].contains("spectral_radius")) {
      std::string sweep = "LO:HI:STEP";
      if (runs.size() >= 2 && runs[0].value("speed", json()).is_number()) {
        const double lo = runs[0]["speed"].get<double>();
        sweep = number(lo) + ":" + number(runs.back().value("speed", lo)) + ":" +
                number(runs[1].value("speed", lo) - lo);
      }
      return "hoptune poincare --sweep " + sweep + " [options]" + out;
    }
    std::string speeds, params, library;
    bool one_set = true;
    for (const auto& r : runs) {
      if (!r.is_object()) continue;
      if (r.contains("desired_speed") && r["desired_speed"].is_number())
        speeds += " " + number(r["desired_speed"].get<double>());
      const std::string p = r.value("params_file", "");
      if (params.empty()) params = p;
      one_set = one_set && p == params;
      const fs::path pp(p);
      if (pp.filename() == "best_params.yaml" &&
          pp.parent_path().filename().string().rfind("v_", 0) == 0)
        library = pp.parent_path().parent_path().string();
    }
    std::string duration;
    if (!runs.empty() && runs[0].is_object() && runs[0].value("desired_speed", json()).is_number()) {
      try {
        const json s = readJson(dir + "/speed_" + speedLabel(runs[0]["desired_speed"].get<double>()) +
                                "/summary.json");
        if (s.contains("duration_requested")) duration = " --duration " + valueText(s["duration_requested"]);
      } catch (const std::exception&) {
      }
    }
    const std::string source = !one_set && !library.empty() ? " --library " + library
                               : params.empty()              ? ""
                                                             : " --params " + params;
    return "hoptune sweep" + source + " --speeds" + (speeds.empty() ? " ..." : speeds) + duration +
           " [--snapshots ...]" + out;
  }
  if (file == "stability.json") {
    std::string s = "hoptune poincare --params " + rec.value("params_file", std::string("FILE"));
    if (rec.contains("desired_speed") && rec["desired_speed"].is_number())
      s += " --speed " + number(rec["desired_speed"].get<double>());
    return s + " [options]" + out;
  }
  if (rec.contains("scenario") && rec["scenario"].is_string())
    return "hoptune simulate --scenario " + rec["scenario"].get<std::string>() + out;
  if (rec.contains("mode") && !rec.contains("per_hop"))
    return "hoptune actuator --mode " + rec.value("mode", std::string("servo")) + " [options]" + out;
  if (rec.contains("params_file")) {
    std::string s = "hoptune simulate --controller fsm --params " + rec.value("params_file", std::string());
    if (rec.contains("desired_speed") && rec["desired_speed"].is_number())
      s += " --speed " + number(rec["desired_speed"].get<double>());
    return s + " [options]" + out;
  }
  return "hoptune simulate [options]" + out;
}

// ---- the check of one folder ----------------------------------------------

// The rows of one folder's check, each labelled with the folder's name.
struct FolderRows {
  CheckReport& report;
  std::string name;
  void add(const std::string& speed, const std::string& what, const std::string& recorded,
           const std::string& now, bool pass) const {
    report.rows.push_back({name, speed, cell(what), cell(recorded), cell(now), pass});
  }
};

// The recorded command line: "command" as an array of at least two strings
// (the program and its subcommand), or nothing when it is not one.
std::optional<std::vector<std::string>> commandOf(const json& cmd) {
  if (!cmd.is_array() || cmd.size() < 2) return std::nullopt;
  std::vector<std::string> command;
  for (const auto& a : cmd) {
    if (!a.is_string()) return std::nullopt;
    command.push_back(a.get<std::string>());
  }
  return command;
}

// The row comparing the recorded model hash with the hash of the current
// model file: the recorded "model_file", else the command's --model, else
// the commands' default.
void addModelHashRow(const json& rec, const std::optional<std::vector<std::string>>& command,
                     const CheckOptions& opt, const FolderRows& rows) {
  std::string model_file = rec.value("model_file", json()).is_string() ? rec["model_file"].get<std::string>() : "";
  if (model_file.empty() && command) model_file = flagValue(*command, "--model");
  if (model_file.empty()) model_file = opt.default_model;
  const std::string hash_then =
      rec.contains("model_hash") && rec["model_hash"].is_string() ? rec["model_hash"].get<std::string>() : "";
  std::string hash_now;
  bool hash_read = true;
  try {
    hash_now = sim::modelHash(sim::loadModelParams(opt.resolve ? opt.resolve(model_file) : model_file));
  } catch (const std::exception& e) {
    hash_now = e.what();
    hash_read = false;
  }
  rows.add("-", "model hash unchanged (" + model_file + ")", hash_then.empty() ? "not recorded" : hash_then,
           hash_now, hash_read && hash_then == hash_now);
}

// The failing row of a record without "command": one speed of a sweep
// points to the sweep's folder, any other record says how to regenerate it.
void addMissingCommandRow(const std::string& dir, const std::string& file, const json& rec,
                          const FolderRows& rows) {
  const fs::path parent = fs::path(dir).lexically_normal().parent_path();
  if (file == "summary.json" && isFile(parent / "sweep.json"))
    rows.add("-", "recorded command (" + file + " \"command\")", "-",
             "none: this folder is one speed of the sweep in " + parent.string() +
                 "; check that folder",
             false);
  else
    rows.add("-", "recorded command (" + file + " \"command\")", "-",
             "missing: " + file +
                 " does not record the command that wrote it; regenerate this folder with that "
                 "command, which now records its command line, model hash and git revision, e.g. `" +
                 regenerateHint(dir, file, rec) + "`",
             false);
}

// Runs the re-run `argv` (its stderr into `scratch`) and adds its row for the
// recorded `command`. True when it ended with exit status 0 or 1 (1: a run
// that ended as recorded results say, an actuator error or a failed Poincaré
// analysis, whose files are compared like any other) and wrote `file` into
// `out`.
bool rerun(const std::vector<std::string>& argv, const std::vector<std::string>& command,
           const std::string& scratch, const std::string& out, const std::string& file,
           const FolderRows& rows) {
  const std::string err_log = scratch + "/stderr.txt";
  const int exit_code = common::runProgram({argv, "", err_log, ""});
  const bool wrote = isFile(fs::path(out) / file);
  const bool ran = (exit_code == 0 || exit_code == 1) && wrote;
  std::string status = exit_code < 0 ? "cannot start " + argv[0] : "exit " + std::to_string(exit_code);
  if (!ran) {
    if (exit_code >= 0 && !wrote) status += ", no " + file + " written";
    const std::string tail = lastLines(err_log, 3);
    if (!tail.empty()) status += ": " + tail;
  }
  rows.add("-", "re-run of the recorded command", join(command), status, ran);
  return ran;
}

// Compares every JSON file the re-run wrote into `out` with the recorded
// file of the same name in `dir`; a file only one of them has is a failing
// row.
void compareRunFiles(const std::string& dir, const std::string& out, double tol,
                     const FolderRows& rows) {
  const std::vector<std::string> now_files = runJsonFiles(out);
  const std::vector<std::string> rec_files = runJsonFiles(dir);
  for (const std::string& rel : now_files) {
    if (!std::binary_search(rec_files.begin(), rec_files.end(), rel)) {
      rows.add(fileSpeed(rel, json()), "recorded file " + rel, "missing", "written by the re-run", false);
      continue;
    }
    try {
      compareFile(readJson(dir + "/" + rel), readJson(out + "/" + rel), rows.name, rel, tol,
                  rows.report);
    } catch (const std::exception& e) {
      rows.add(fileSpeed(rel, json()), "recorded file " + rel + " readable", "-", e.what(), false);
    }
  }
  for (const std::string& rel : rec_files)
    if (!std::binary_search(now_files.begin(), now_files.end(), rel))
      rows.add(fileSpeed(rel, json()), "re-run writes " + rel, "recorded", "not written", false);
}

// Re-runs the recorded `command` into a scratch folder (removed afterwards)
// and, if it ran, compares what it wrote with the recorded files.
void rerunAndCompare(const std::string& dir, const std::string& file,
                     const std::vector<std::string>& command, const CheckOptions& opt,
                     const FolderRows& rows) {
  std::string tmpl = (fs::temp_directory_path() / "hoptune-check-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) {
    rows.add("-", "re-run of the recorded command", join(command),
             std::string("cannot make a scratch folder: ") + std::strerror(errno), false);
    return;
  }
  const std::string scratch = tmpl;
  const std::string out = scratch + "/out";
  const std::vector<std::string> argv = rerunCommand(command, opt.hoptune_binary, out);
  if (opt.progress)
    std::fprintf(stderr, "check %s: re-running %s\n", rows.name.c_str(), join(command).c_str());
  if (rerun(argv, command, scratch, out, file, rows)) compareRunFiles(dir, out, opt.run_rel_tol, rows);
  std::error_code ec;
  fs::remove_all(scratch, ec);
}

}  // namespace

std::string recordFileOf(const std::string& dir) {
  const fs::path d(dir);
  if (isFile(d / "study.yaml")) return "";
  for (const char* f : {"sweep.json", "stability.json", "summary.json"})
    if (isFile(d / f)) return f;
  return "";
}

std::vector<std::string> findCheckFolders(const std::string& root) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  if (isFile(fs::path(root) / "study.yaml")) return {root};
  const std::string own = recordFileOf(root);
  if (!own.empty()) {
    out.push_back(root);
    if (own != "sweep.json") return out;
  }
  for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (ec) break;
    if (!it->is_directory()) continue;
    const fs::path p = it->path();
    if (isFile(p / "study.yaml")) {
      out.push_back(p.string());
      it.disable_recursion_pending();
      continue;
    }
    const std::string rf = recordFileOf(p.string());
    if (rf.empty()) continue;
    it.disable_recursion_pending();
    // One speed of a sweep: checked with the sweep.
    if (rf == "summary.json" && isFile(p.parent_path() / "sweep.json")) continue;
    out.push_back(p.string());
    // A sweep may hold other sweeps (results/section5/library).
    if (rf == "sweep.json") {
      for (const std::string& sub : findCheckFolders(p.string()))
        if (sub != p.string()) out.push_back(sub);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> rerunCommand(const std::vector<std::string>& command,
                                      const std::string& hoptune, const std::string& out) {
  std::vector<std::string> argv = command;
  if (argv.empty()) return argv;
  argv[0] = hoptune;
  // Every file the run writes goes to the scratch folder: --out, and
  // simulate's --sensor-log beside it.
  const std::pair<std::string, std::string> outputs[] = {
      {"--out", out},
      {"--sensor-log", (fs::path(out).parent_path() / "sensor_log.csv").string()}};
  bool found = false;
  for (size_t i = 1; i < argv.size(); ++i) {
    for (const auto& [flag, to] : outputs) {
      if (argv[i] == flag && i + 1 < argv.size()) {
        argv[++i] = to;
      } else if (argv[i].rfind(flag + "=", 0) == 0) {
        argv[i] = flag + "=" + to;
      } else {
        continue;
      }
      found = found || flag == "--out";
      break;
    }
  }
  if (!found) {
    argv.push_back("--out");
    argv.push_back(out);
  }
  return argv;
}

void compareRecorded(const json& recorded, const json& now, const std::string& name,
                     const std::string& file, const std::string& speed, double rel_tol,
                     CheckReport& report) {
  Comparer c(rel_tol);
  c.walk(recorded, &now, "", {}, false);
  c.rows(name, file, speed, report);
}

CheckReport checkRecordedRun(const std::string& dir, const CheckOptions& opt) {
  CheckReport rep;
  const FolderRows rows{rep, displayName(dir)};
  const std::string file = recordFileOf(dir);
  json rec;
  try {
    if (file.empty())
      throw std::runtime_error(dir + ": no sweep.json, stability.json or summary.json");
    rec = readJson(dir + "/" + file);
  } catch (const std::exception& e) {
    rows.add("-", "recorded run readable", "-", e.what(), false);
    return rep;
  }
  if (!rec.is_object()) rec = json{{"runs", rec}};  // a sweep.json from before the record

  const json* cmd_json = rec.contains("command") ? &rec["command"] : nullptr;
  const std::optional<std::vector<std::string>> command =
      cmd_json ? commandOf(*cmd_json) : std::nullopt;
  addModelHashRow(rec, command, opt, rows);
  if (!cmd_json) {
    addMissingCommandRow(dir, file, rec, rows);
    return rep;
  }
  if (!command || !kRecordedCommands.count((*command)[1])) {
    rows.add("-", "recorded command is hoptune simulate, actuator, sweep or poincare", "-",
             cmd_json->dump(), false);
    return rep;
  }
  if (opt.hoptune_binary.empty()) {
    rows.add("-", "re-run of the recorded command", join(*command),
             "no hoptune binary to run it with", false);
    return rep;
  }
  rerunAndCompare(dir, file, *command, opt, rows);
  return rep;
}

CheckReport checkResultsFolder(const std::string& dir, const CheckOptions& options) {
  return recordFileOf(dir).empty() ? checkStudyResults(dir, options) : checkRecordedRun(dir, options);
}

}  // namespace hoptune::optimize
