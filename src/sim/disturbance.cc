#include "sim/disturbance.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "common/exact_number.h"
#include "sim/apex_watcher.h"
#include "sim/kenken_model.h"

namespace hoptune::sim {

const char* toString(PushTrigger t) {
  switch (t) {
    case PushTrigger::kTime: return "time";
    case PushTrigger::kApex: return "apex";
    case PushTrigger::kMidFlight: return "mid_flight";
    case PushTrigger::kTouchdown: return "touchdown";
    case PushTrigger::kMidStance: return "mid_stance";
    case PushTrigger::kLiftOff: return "lift_off";
  }
  return "unknown";
}

const std::array<common::Field<Push>, 5> kPushFields = {{
    {"t", "s", 0.0, 3600.0, &Push::t,
     "Time trigger: the pulse starts at the first controller sample at or after t."},
    {"after", "s", 0.0, 3600.0, &Push::after,
     "Phase trigger: occurrences of the phase count from this time on."},
    {"jx", "N s", -20.0, 20.0, &Push::jx,
     "Horizontal impulse on the body at its centre of mass, + forward (x_W); 20 N s is 1.5 m/s "
     "on Kenken's 13.26 kg."},
    {"jz", "N s", -20.0, 20.0, &Push::jz, "Vertical impulse on the body, + up."},
    {"duration", "s", 0.0005, 0.2, &Push::duration,
     "Pulse length, rounded to a whole number (at least 1) of controller samples; the force is "
     "the impulse over that length."},
}};

const std::array<common::Field<GroundStep>, 2> kGroundStepFields = {{
    {"x", "m", -1000.0, 1000.0, &GroundStep::x, "The step's edge: the new height holds for x >= x."},
    {"dz", "m", -0.1, 0.1, &GroundStep::dz, "Height change beyond the edge, + up (a curb)."},
}};

const std::vector<std::string>& pushPhaseNames() {
  static const std::vector<std::string> names = {"apex", "mid_flight", "touchdown", "mid_stance",
                                                 "lift_off"};
  return names;
}

Push standardPush() {
  Push p;
  p.trigger = PushTrigger::kMidFlight;
  p.after = 8.0;
  p.occurrence = 1;
  p.jx = 2.5;
  p.jz = 0.0;
  p.duration = 0.01;
  return p;
}

double groundHeight(const std::vector<GroundStep>& steps, double x) {
  double h = 0;
  for (const GroundStep& s : steps)
    if (x >= s.x) h += s.dz;
  return h;
}

namespace {

constexpr int kMaxOccurrence = 1000;

std::string num(double v) { return common::formatExactG(v); }

std::string phaseList() {
  std::string s;
  for (const auto& n : pushPhaseNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

PushTrigger triggerOf(const std::string& phase) {
  const auto& names = pushPhaseNames();
  const auto it = std::find(names.begin(), names.end(), phase);
  return static_cast<PushTrigger>(1 + (it - names.begin()));
}

/// Which trigger keys a push spec gave.
struct GivenKeys {
  bool standard = false, t = false, phase = false, after = false, n = false;
};

/// The trigger a spec with `given` keys asks for, set into `p`; the conflict
/// in words when there is one (and `p` untouched).
std::string resolveTrigger(const GivenKeys& given, const std::string& phase, Push& p) {
  if (given.t && given.phase) return "gives both t (a time trigger) and phase; give one";
  if (!given.t && !given.phase && !given.standard)
    return "needs t=<time [s]> or phase=<" + phaseList() + ">";
  if (given.phase) p.trigger = triggerOf(phase);
  if (given.t) p.trigger = PushTrigger::kTime;
  if (p.trigger == PushTrigger::kTime && (given.after || given.n))
    return "after and n apply to a phase trigger, not to a time trigger (t)";
  return "";
}

/// `text` split at commas into trimmed items.
std::vector<std::string> items(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = text.find(',', from);
    std::string item = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

/// A "key=value,..." spec: its values by key, each key once and one of
/// `valid`; a bare word allowed only if it is `bare` (returned in `word`).
std::map<std::string, std::string> keyValues(const std::string& text, const std::string& origin,
                                             const std::vector<std::string>& valid,
                                             const std::string& bare, bool& word) {
  word = false;
  std::map<std::string, std::string> out;
  std::string valid_list;
  for (const auto& k : valid) valid_list += (valid_list.empty() ? "" : ", ") + k;
  const std::vector<std::string> parts = items(text);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& it = parts[i];
    const std::size_t eq = it.find('=');
    if (eq == std::string::npos) {
      if (i == 0 && !bare.empty() && it == bare) {
        word = true;
        continue;
      }
      throw DisturbanceError(origin + ": '" + it + "' in \"" + text +
                             "\" is not key=value (keys: " + valid_list +
                             (bare.empty() ? "" : "; or a leading '" + bare + "'") + ")");
    }
    const std::string key = it.substr(0, eq);
    if (std::find(valid.begin(), valid.end(), key) == valid.end())
      throw DisturbanceError(origin + ": field '" + key + "' is unknown (valid: " + valid_list + ")");
    if (out.count(key)) throw DisturbanceError(origin + ": field '" + key + "' is given twice");
    out[key] = it.substr(eq + 1);
  }
  return out;
}

/// The value of field `key` in [lo, hi] `unit`, from its text.
double fieldValue(const std::string& origin, const std::string& key, const std::string& value,
                  double lo, double hi, const std::string& unit) {
  double v = 0;
  const std::string range = "valid range " + common::rangeText(lo, hi) + " " + unit;
  if (!common::parseExact(value, v) || !std::isfinite(v))
    throw DisturbanceError(origin + ": field '" + key + "' = '" + value + "' is not a number (" +
                           range + ")");
  if (!(v >= lo && v <= hi))
    throw DisturbanceError(origin + ": field '" + key + "' = " + value + " is outside the " + range);
  return v;
}

}  // namespace

void validate(const Push& p, const std::string& origin) {
  for (const auto& f : kPushFields)
    if (!common::inRange(f, p.*(f.member)))
      throw DisturbanceError(origin + ": field '" + f.key + "' = " + num(p.*(f.member)) +
                             " is outside the valid range " + common::rangeText(f, num));
  if (p.occurrence < 1 || p.occurrence > kMaxOccurrence)
    throw DisturbanceError(origin + ": field 'n' = " + std::to_string(p.occurrence) +
                           " is outside the valid range [1, 1000]");
  if (p.jx == 0 && p.jz == 0)
    throw DisturbanceError(origin + ": fields 'jx' and 'jz' are both 0: the push does nothing");
}

Push parsePush(const std::string& text, const std::string& origin) {
  std::vector<std::string> keys = {"phase", "n"};
  for (const auto& f : kPushFields) keys.push_back(f.key);
  bool standard = false;
  const auto kv = keyValues(text, origin, keys, "standard", standard);
  Push p = standard ? standardPush() : Push{};
  for (const auto& f : kPushFields)
    if (kv.count(f.key)) p.*(f.member) = fieldValue(origin, f.key, kv.at(f.key), f.min, f.max, f.unit);
  if (kv.count("n")) {
    const double n = fieldValue(origin, "n", kv.at("n"), 1, kMaxOccurrence, "(a whole number)");
    if (n != std::floor(n))
      throw DisturbanceError(origin + ": field 'n' = " + kv.at("n") + " must be a whole number in [1, 1000]");
    p.occurrence = static_cast<int>(n);
  }
  std::string phase;
  if (kv.count("phase")) {
    phase = kv.at("phase");
    const auto& names = pushPhaseNames();
    if (std::find(names.begin(), names.end(), phase) == names.end())
      throw DisturbanceError(origin + ": field 'phase' = '" + phase + "' is not a phase (valid: " +
                             phaseList() + ")");
  }
  GivenKeys given{standard, kv.count("t") > 0, kv.count("phase") > 0, kv.count("after") > 0,
                  kv.count("n") > 0};
  const std::string conflict = resolveTrigger(given, phase, p);
  if (!conflict.empty()) throw DisturbanceError(origin + ": \"" + text + "\" " + conflict);
  validate(p, origin);
  return p;
}

GroundStep parseGroundStep(const std::string& text, const std::string& origin) {
  std::vector<std::string> keys;
  for (const auto& f : kGroundStepFields) keys.push_back(f.key);
  bool word = false;
  const auto kv = keyValues(text, origin, keys, "", word);
  GroundStep g;
  for (const auto& f : kGroundStepFields) {
    if (!kv.count(f.key))
      throw DisturbanceError(origin + ": field '" + f.key + "' is missing (valid range " +
                             common::rangeText(f, num) + ")");
    g.*(f.member) = fieldValue(origin, f.key, kv.at(f.key), f.min, f.max, f.unit);
  }
  return g;
}

Push readPush(common::YamlMap& m, const Push& defaults) {
  GivenKeys given;
  given.standard = m.flag("standard", false);
  Push p = given.standard ? standardPush() : defaults;
  given.t = m.has("t");
  given.phase = m.has("phase");
  given.after = m.has("after");
  given.n = m.has("n");
  for (const auto& f : kPushFields) p.*(f.member) = m.number(f.key, p.*(f.member), f.min, f.max);
  p.occurrence = m.integer("n", p.occurrence, 1, kMaxOccurrence);
  const std::string phase = given.phase ? m.choice("phase", "", pushPhaseNames()) : "";
  // A map that starts from a phase push (the acceptance default) may keep it.
  given.standard = given.standard || defaults.trigger != PushTrigger::kTime;
  const std::string conflict = resolveTrigger(given, phase, p);
  if (!conflict.empty()) m.fail(m.full(given.t ? "t" : "phase"), conflict);
  if (p.jx == 0 && p.jz == 0) m.fail(m.full("jx"), "and jz are both 0: the push does nothing");
  m.finish();
  return p;
}

GroundStep readGroundStep(common::YamlMap& m) {
  GroundStep g;
  for (const auto& f : kGroundStepFields) g.*(f.member) = m.number(f.key, 0, f.min, f.max, true);
  m.finish();
  return g;
}

std::vector<Disturbance> readDisturbances(common::YamlMap& parent, const std::string& key) {
  std::vector<Disturbance> out;
  if (!parent.has(key)) return out;
  const YAML::Node list = parent.child(key);
  const std::string path = parent.full(key);
  if (!list.IsSequence())
    parent.fail(path, "must be a list of {push: {...}} or {ground_step: {...}} entries");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap() || list[i].size() != 1)
      parent.fail(at, "must be a map with one key, push or ground_step");
    common::YamlMap entry(list[i], parent.source(), at);
    Disturbance d;
    if (entry.has("push")) {
      common::YamlMap m = entry.map("push");
      d.push = readPush(m);
    } else if (entry.has("ground_step")) {
      d.kind = Disturbance::Kind::kGroundStep;
      common::YamlMap m = entry.map("ground_step");
      d.ground_step = readGroundStep(m);
    }
    entry.finish();
    out.push_back(d);
  }
  return out;
}

std::string pushText(const Push& p) {
  std::string s = p.trigger == PushTrigger::kTime
                      ? "t=" + num(p.t)
                      : "phase=" + std::string(toString(p.trigger)) + ",n=" +
                            std::to_string(p.occurrence) + ",after=" + num(p.after);
  return s + ",jx=" + num(p.jx) + ",jz=" + num(p.jz) + ",duration=" + num(p.duration);
}

std::string groundStepText(const GroundStep& g) { return "x=" + num(g.x) + ",dz=" + num(g.dz); }

std::string disturbanceText(const Disturbance& d) {
  return d.kind == Disturbance::Kind::kPush ? "push:" + pushText(d.push)
                                            : "ground_step:" + groundStepText(d.ground_step);
}

std::string pushYamlFields(const Push& p) {
  const std::string trigger =
      p.trigger == PushTrigger::kTime
          ? "t: " + num(p.t)
          : "phase: " + std::string(toString(p.trigger)) + ", n: " + std::to_string(p.occurrence) +
                ", after: " + num(p.after);
  return trigger + ", jx: " + num(p.jx) + ", jz: " + num(p.jz) + ", duration: " + num(p.duration);
}

std::string disturbanceYaml(const Disturbance& d) {
  if (d.kind == Disturbance::Kind::kGroundStep)
    return "{ground_step: {x: " + num(d.ground_step.x) + ", dz: " + num(d.ground_step.dz) + "}}";
  return "{push: {" + pushYamlFields(d.push) + "}}";
}

bool PhaseEvents::has(PushTrigger t) const {
  switch (t) {
    case PushTrigger::kTime: return false;
    case PushTrigger::kApex: return apex;
    case PushTrigger::kMidFlight: return mid_flight;
    case PushTrigger::kTouchdown: return touchdown;
    case PushTrigger::kMidStance: return mid_stance;
    case PushTrigger::kLiftOff: return lift_off;
  }
  return false;
}

PhaseEvents PhaseDetector::update(const PhaseReading& r) {
  PhaseEvents ev;
  ev.apex = r.apexes > apexes_;
  apexes_ = r.apexes;
  if (first_) {
    // The run starts in a settled phase (a drop in flight, a stand in stance).
    first_ = false;
    raw_ = stance_ = r.foot_switch;
    mid_done_ = false;
    armed_ = false;
  }
  if (r.foot_switch != raw_) {
    raw_ = r.foot_switch;
    changed_at_ = r.t;
  }
  if (!stance_ && raw_) {
    // touchdown: the switch closes in a confirmed flight, dated at once.
    stance_ = true;
    ev.touchdown = true;
    mid_done_ = armed_ = false;
  } else if (stance_ && !raw_ && r.t - changed_at_ >= kPhaseDebounce - 1e-12) {
    // lift-off: the switch has stayed open for kPhaseDebounce (an impact
    // bounce reopens it for a few ms), dated then.
    stance_ = false;
    ev.lift_off = true;
    mid_done_ = armed_ = false;
  }
  if (raw_ == stance_ && !mid_done_) {
    // Flight: ż_c falls through zero; stance: it rises through zero.
    const bool before = stance_ ? r.cm_vz < 0 : r.cm_vz > 0;
    if (before) {
      armed_ = true;
    } else if (armed_) {
      (stance_ ? ev.mid_stance : ev.mid_flight) = true;
      mid_done_ = true;
    }
  }
  return ev;
}

PushScheduler::PushScheduler(const std::vector<Disturbance>& disturbances, double period)
    : period_(period) {
  for (const Disturbance& d : disturbances) {
    AppliedDisturbance rec;
    rec.disturbance = d;
    rec.text = disturbanceText(d);
    if (d.kind == Disturbance::Kind::kGroundStep) {
      rec.applied = true;
      records_.push_back(rec);
      continue;
    }
    Slot slot;
    slot.record = records_.size();
    slot.samples = std::max(1, static_cast<int>(std::lround(d.push.duration / period)));
    const double tau = slot.samples * period;
    rec.force_x = d.push.jx / tau;
    rec.force_z = d.push.jz / tau;
    records_.push_back(rec);
    slots_.push_back(slot);
  }
}

bool PushScheduler::triggered(Slot& slot, const PhaseEvents& ev, double t) {
  const Push& p = records_[slot.record].disturbance.push;
  if (p.trigger == PushTrigger::kTime) return t >= p.t - 1e-12;
  if (t >= p.after - 1e-12 && ev.has(p.trigger)) ++slot.seen;
  return slot.seen >= p.occurrence;
}

SimTK::Vec2 PushScheduler::update(const PhaseReading& r) {
  const PhaseEvents ev = phases_.update(r);
  SimTK::Vec2 f(0, 0);
  for (Slot& slot : slots_) {
    AppliedDisturbance& rec = records_[slot.record];
    if (slot.state == Slot::State::kWaiting && triggered(slot, ev, r.t)) {
      slot.state = Slot::State::kOn;
      rec.applied = true;
      rec.start = r.t;
    }
    if (slot.state != Slot::State::kOn) continue;
    if (rec.samples == slot.samples) {
      // The pulse has been held for its samples: it ends at this one.
      slot.state = Slot::State::kDone;
      rec.end = r.t;
      rec.jx = rec.force_x * (rec.end - rec.start);
      rec.jz = rec.force_z * (rec.end - rec.start);
      continue;
    }
    ++rec.samples;
    f += SimTK::Vec2(rec.force_x, rec.force_z);
  }
  return f;
}

void PushScheduler::finish(double t) {
  for (Slot& slot : slots_) {
    if (slot.state != Slot::State::kOn) continue;
    AppliedDisturbance& rec = records_[slot.record];
    slot.state = Slot::State::kDone;
    rec.end = t;
    rec.jx = rec.force_x * (rec.end - rec.start);
    rec.jz = rec.force_z * (rec.end - rec.start);
  }
}

bool PushScheduler::pending() const {
  for (const Slot& slot : slots_)
    if (slot.state != Slot::State::kDone) return true;
  return false;
}

PushForce::PushForce(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body)
    : subsystem_(forces.getMySubsystemIndex()), body_(body) {}

void PushForce::realizeTopology(SimTK::State& state) const {
  // A new force changes the dynamics, so it invalidates Stage::Dynamics.
  index_ = state.allocateDiscreteVariable(subsystem_, SimTK::Stage::Dynamics,
                                          new SimTK::Value<SimTK::Vec2>(SimTK::Vec2(0, 0)));
}

SimTK::Vec2 PushForce::force(const SimTK::State& state) const {
  return SimTK::Value<SimTK::Vec2>::downcast(state.getDiscreteVariable(subsystem_, index_));
}

void PushForce::setForce(SimTK::State& state, const SimTK::Vec2& f) const {
  SimTK::Value<SimTK::Vec2>::updDowncast(state.updDiscreteVariable(subsystem_, index_)) = f;
}

void PushForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                          SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                          SimTK::Vector& /*mobility_forces*/) const {
  const SimTK::Vec2 f = force(state);
  if (f[0] == 0 && f[1] == 0) return;
  // At the centre of mass: no moment about it. Simbody's x–y plane is x–z of W.
  body_.applyForceToBodyPoint(state, body_.getBodyMassCenterStation(state),
                              SimTK::Vec3(f[0], f[1], 0), body_forces);
}

PushSampler::PushSampler(const KenkenModel& model, double period)
    : model_(model), period_(period) {}

void PushSampler::reset(const std::vector<Disturbance>& disturbances) const {
  scheduler_ = PushScheduler(disturbances, period_);
  last_sample_time_ = -std::numeric_limits<double>::infinity();
}

void PushSampler::sampleNow(SimTK::State& state) const {
  if (!scheduler_.pending() || state.getTime() == last_sample_time_) return;
  last_sample_time_ = state.getTime();
  model_.multibodySystem().realize(state, SimTK::Stage::Velocity);
  PhaseReading r;
  r.t = state.getTime();
  r.foot_switch = model_.contact().footSwitch(state);
  r.cm_vz = model_.matter().calcSystemMassCenterVelocityInGround(state)[1];
  r.apexes = static_cast<int>(model_.apex().times().size());
  const SimTK::Vec2 f = scheduler_.update(r);
  if (f != model_.push().force(state)) model_.push().setForce(state, f);
}

SimTK::Real PushSampler::getNextEventTime(const SimTK::State& state, bool include_current) const {
  if (!scheduler_.pending()) return SimTK::Infinity;
  // The next time on the controller's grid of multiples of the period.
  const double now = state.getTime();
  long k = static_cast<long>(std::floor(now / period_));
  while (k * period_ < now || (k * period_ == now && !include_current)) ++k;
  return k * period_;
}

void PushSampler::handleEvent(SimTK::State& state, SimTK::Real /*accuracy*/,
                              bool& /*should_terminate*/) const {
  sampleNow(state);
}

}  // namespace hoptune::sim
