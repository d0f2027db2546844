#include "common/yaml_reader.h"

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "common/exact_number.h"

namespace hoptune::common {
namespace {

// Counts the documents of a YAML stream without building them, and whether
// every document after the first held nothing but a null.
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  int events_in_document = 0;
  bool null_only_document = true;
  bool only_nulls_after_first = true;
  void OnDocumentStart(const YAML::Mark&) override {
    ++documents;
    events_in_document = 0;
    null_only_document = true;
  }
  void OnDocumentEnd() override {
    if (documents > 1 && !(null_only_document && events_in_document <= 1))
      only_nulls_after_first = false;
  }
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { ++events_in_document; }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { other(); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {
    other();
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    other();
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    other();
  }
  void OnMapEnd() override {}

 private:
  void other() {
    ++events_in_document;
    null_only_document = false;
  }
};

// Where a node stands in its file, for messages about keys.
std::string lineOf(const YAML::Node& node) {
  return "line " + std::to_string(node.Mark().line + 1);
}

// A key that is not a plain string as the file wrote it, near enough for a
// message: a quoted scalar in quotes, a list or map in flow form.
std::string keyText(const YAML::Node& key) {
  if (key.IsScalar()) return "\"" + key.Scalar() + "\"";
  YAML::Emitter out;
  out << YAML::Flow << key;
  return out.good() ? std::string(out.c_str()) : std::string("<not a string>");
}

// The value of a plain-number scalar `node`, ±inf as they are; refuses
// anything else with "<source>: key '<key>' ...", stating `range`.
double scalarNumber(const YAML::Node& node, const std::string& source, const std::string& key,
                    const std::string& range) {
  const auto fail = [&](const std::string& what) {
    throw InputError(source + ": key '" + key + "' " + what);
  };
  if (!node.IsDefined()) fail("is missing (valid range " + range + ")");
  if (!node.IsScalar()) fail("must be a number in " + range);
  double v = 0;
  if (!plainNumber(node, v))
    fail("= '" + node.Scalar() + "' is not a number (valid range " + range + ")");
  return v;
}

}  // namespace

std::string boundText(double v) {
  if (v >= kNoBound) return "inf";
  if (v <= -kNoBound) return "-inf";
  return formatExactG(v);
}

std::string readInputFile(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot open the file");
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": is not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    throw InputError(path + ": is " + std::to_string(st.st_size) + " bytes, above the limit of " +
                     std::to_string(max_bytes) + " bytes for an input file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  // Bounded even if the file grows while it is read.
  char buffer[4096];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(path + ": grew above the limit of " + std::to_string(max_bytes) +
                       " bytes for an input file while it was read");
  }
  return text;
}

YAML::Node parseYamlMap(const std::string& text, const std::string& source) {
  if (text.size() > kMaxInputFileBytes)
    throw InputError(source + ": is " + std::to_string(text.size()) + " bytes, above the limit of " +
                     std::to_string(kMaxInputFileBytes) + " bytes for an input file");
  // YAML::LoadAll is not used: yaml-cpp 0.7 reads a stray ',' at the top
  // level as an endless run of empty documents and allocates without bound
  // (found by fuzz_scenario). The documents are counted with a handler that
  // builds nothing, up to kMaxDocuments, and only one is built.
  constexpr int kMaxDocuments = 3;
  DocumentCounter counter;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (counter.documents < kMaxDocuments && parser.HandleNextDocument(counter)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": not valid YAML: " + e.what());
  }
  if (counter.documents >= kMaxDocuments && counter.only_nulls_after_first)
    throw InputError(source + ": not valid YAML: a stray ',', ']' or '}' at the top level");
  if (counter.documents > 1)
    throw InputError(source + ": holds " + std::to_string(counter.documents) +
                     (counter.documents >= kMaxDocuments ? " or more" : "") +
                     " YAML documents; an input file is one document (remove the '---' lines)");
  YAML::Node document;
  try {
    document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": not valid YAML: " + e.what());
  }
  if (!document.IsMap()) throw InputError(source + ": the top level must be a YAML map of keys");
  return document;
}

bool plainNumber(const YAML::Node& node, double& value) {
  if (!node.IsScalar() || node.Tag() != "?") return false;  // "!" marks a quoted scalar
  const std::string& text = node.Scalar();
  if (text == ".inf" || text == "+.inf") {
    value = std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "-.inf") {
    value = -std::numeric_limits<double>::infinity();
    return true;
  }
  double v = 0;
  if (!parseExact(text, v) || std::isnan(v)) return false;  // NaN is never a valid setting
  value = v;
  return true;
}

std::string rangeText(double lo, double hi) {
  return "[" + boundText(lo) + ", " + boundText(hi) + "]";
}

YamlMap::YamlMap(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
  if (!node_) return;
  if (!node_.IsMap()) fail(path_.empty() ? "<top level>" : path_, "must be a map");
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar() || kv.first.Tag() != "?")
      fail(full(keyText(kv.first)),
           "is a key at " + lineOf(kv.first) + " that is not a plain string");
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second) fail(full(k), "is given twice (again at " + lineOf(kv.first) + ")");
  }
}

void YamlMap::fail(const std::string& key, const std::string& what) const {
  throw InputError(source_ + ": key '" + key + "' " + what);
}

std::string YamlMap::full(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlMap::has(const std::string& key) {
  known_.insert(key);
  return node_ && node_[key];
}

YAML::Node YamlMap::child(const std::string& key) {
  known_.insert(key);
  return node_ ? node_[key] : YAML::Node();
}

YamlMap YamlMap::map(const std::string& key) { return YamlMap(child(key), source_, full(key)); }

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  if (node_)
    for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

double readNumber(const YAML::Node& node, const std::string& source, const std::string& key,
                  double lo, double hi) {
  const std::string range = rangeText(lo, hi);
  double v = scalarNumber(node, source, key, range);
  if (std::isinf(v)) v = std::copysign(kNoBound, v);
  if (!(v >= lo && v <= hi))
    throw InputError(source + ": key '" + key + "' = " + node.Scalar() +
                     " is outside the valid range " + range);
  return v;
}

double readFieldNumber(const YAML::Node& node, const std::string& source, const std::string& key,
                       double min, double max, Ends ends, const std::string& range_text) {
  const double v = scalarNumber(node, source, key, range_text);
  if (!inInterval(v, min, max, ends))
    throw InputError(source + ": key '" + key + "' = " + node.Scalar() +
                     " is outside the valid range " + range_text);
  return v;
}

double YamlMap::fieldNumber(const std::string& key, double min, double max, Ends ends,
                            const std::string& range_text) {
  if (!has(key)) fail(full(key), "is missing (valid range " + range_text + ")");
  return readFieldNumber(node_[key], source_, full(key), min, max, ends, range_text);
}

double YamlMap::number(const std::string& key, double fallback, double lo, double hi,
                       bool required) {
  if (!has(key)) {
    if (required) fail(full(key), "is missing (valid range " + rangeText(lo, hi) + ")");
    return fallback;
  }
  return readNumber(node_[key], source_, full(key), lo, hi);
}

int YamlMap::integer(const std::string& key, int fallback, int lo, int hi, bool required) {
  const double v = number(key, fallback, lo, hi, required);
  if (v != std::floor(v)) fail(full(key), "= " + boundText(v) + " must be an integer");
  return static_cast<int>(v);
}

std::string YamlMap::text(const std::string& key, const std::string& fallback, bool required) {
  if (!has(key)) {
    if (required) fail(full(key), "is missing");
    return fallback;
  }
  if (!node_[key].IsScalar()) fail(full(key), "must be a string");
  return node_[key].Scalar();
}

bool YamlMap::flag(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const std::string t = node_[key].IsScalar() ? node_[key].Scalar() : "";
  if (t == "true") return true;
  if (t == "false") return false;
  fail(full(key), "= '" + t + "' must be true or false");
}

std::string YamlMap::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& valid) {
  const std::string v = text(key, fallback);
  for (const auto& c : valid)
    if (v == c) return v;
  std::string list;
  for (const auto& c : valid) list += (list.empty() ? "" : ", ") + c;
  fail(full(key), "= '" + v + "' is not one of: " + list);
}

void YamlMap::finish() const {
  if (!node_) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!known_.count(k)) {
      std::string list;
      for (const auto& c : known_) list += (list.empty() ? "" : ", ") + c;
      fail(full(k), "is unknown (valid keys: " + list + ")");
    }
  }
}

}  // namespace hoptune::common
