#include "sim/kenken_model.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "controller/four_bar.h"
#include "sim/apex_watcher.h"
#include "common/atomic_file.h"
#include "sim/control_sampler.h"
#include "sim/controller_state_json.h"
#include "sim/disturbance.h"

namespace hoptune::sim {
namespace {

using SimTK::Inertia;
using SimTK::MassProperties;
using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

/// Mass properties of a slender link hanging along −y of its frame from the
/// proximal joint at the origin, plus `extra_axis_inertia` about the joint
/// axis (the reflected piston mass).
MassProperties linkMass(const LinkParams& l, double extra_axis_inertia) {
  const Vec3 com(0, -l.com_fraction * l.length, 0);
  const double i_rod = l.mass * l.length * l.length / 12;
  // A thin rod: no inertia about its own axis; a tiny value keeps the
  // inertia physically valid without touching the planar dynamics.
  const Inertia about_com(Vec3(i_rod, 1e-6 * i_rod, i_rod));
  Inertia about_origin = about_com.shiftFromMassCenter(com, l.mass);
  if (extra_axis_inertia > 0) about_origin += Inertia(extra_axis_inertia);
  return MassProperties(l.mass, com, about_origin);
}

/// Rotation that turns a pin's axis from +Z to −Z: a q measured clockwise.
const Rotation kFlipZ(SimTK::Pi, SimTK::YAxis);

}  // namespace

KenkenModel::KenkenModel(const ModelParams& params)
    : params_(params), matter_(system_), forces_(system_) {
  validate(params_);
  const auto& b = params_.body;
  const auto& leg = params_.leg;
  const auto& hp = params_.hydraulics;

  SimTK::Force::UniformGravity(forces_, matter_, Vec3(0, -params_.simulation.gravity, 0));

  // Body: Table 1 gives the inertia about the hip; shift it to the CM.
  const Vec3 com_B(b.com_x, b.com_z, 0);
  const double i_cm = b.inertia_about_hip - b.mass * (b.com_x * b.com_x + b.com_z * b.com_z);
  const MassProperties body_mass(b.mass, com_B,
                                 Inertia(i_cm).shiftFromMassCenter(com_B, b.mass));
  // Planar mobilizer: q = [φ, x, z] in Simbody's X–Y plane.
  body_ = SimTK::MobilizedBody::Planar(matter_.Ground(), Transform(),
                                       SimTK::Body::Rigid(body_mass), Transform());

  const double reflected = hp.piston_mass * hp.moment_arm * hp.moment_arm;
  // Hip: q1 positive = extension = thigh turns clockwise, so the pin is about −Z.
  thigh_ = SimTK::MobilizedBody::Pin(body_, Transform(kFlipZ),
                                     SimTK::Body::Rigid(linkMass(leg.thigh, reflected)),
                                     Transform(kFlipZ));
  // Knee: counter-clockwise q2, negative when flexed.
  shank_ = SimTK::MobilizedBody::Pin(thigh_, Transform(Vec3(0, -leg.thigh.length, 0)),
                                     SimTK::Body::Rigid(linkMass(leg.shank, reflected)),
                                     Transform());
  // Ankle: q3 measured clockwise so that q3 = q2 keeps the foot parallel to the thigh.
  foot_ = SimTK::MobilizedBody::Pin(shank_, Transform(kFlipZ, Vec3(0, -leg.shank.length, 0)),
                                    SimTK::Body::Rigid(linkMass(leg.foot, 0.0)),
                                    Transform(kFlipZ));

  // Leg spring, thigh anchor to heel. At rest length it is the fourth bar of
  // a parallelogram with the shank (paper Fig. 4), so its rest length is the
  // shank length when both levers are equal.
  p_TA_ = Vec3(0, -leg.thigh.length + leg.spring_lever, 0);
  p_FH_ = Vec3(0, leg.spring_lever, 0);
  p_FT_ = Vec3(0, -leg.foot.length, 0);
  auto* spring = new LegSpring(thigh_, p_TA_, foot_, p_FH_, leg, leg.shank.length);
  SimTK::Force::Custom(forces_, spring);
  spring_ = spring;

  // Joint stops. Table 1's leg length range 0.31–0.52 m sets the knee stops.
  SimTK::Force::MobilityLinearStop(forces_, thigh_, SimTK::MobilizerQIndex(0), leg.stop_stiffness,
                                   leg.stop_damping, leg.hip_min, leg.hip_max);
  SimTK::Force::MobilityLinearStop(forces_, shank_, SimTK::MobilizerQIndex(0), leg.stop_stiffness,
                                   leg.stop_damping, leg.knee_min, leg.knee_max);
  SimTK::Force::MobilityLinearStop(forces_, foot_, SimTK::MobilizerQIndex(0), leg.stop_stiffness,
                                   leg.stop_damping, leg.ankle_min, leg.ankle_max);

  // Actuators: a positive current extends the piston and raises q.
  auto* hip = new HydraulicForce(forces_, thigh_, hp,
                                 ActuatorLinkage{hp.moment_arm, leg.hip_min, hp.stroke_margin});
  auto* knee = new HydraulicForce(forces_, shank_, hp,
                                  ActuatorLinkage{hp.moment_arm, leg.knee_min, hp.stroke_margin});
  SimTK::Force::Custom(forces_, hip);
  SimTK::Force::Custom(forces_, knee);
  hip_ = hip;
  knee_ = knee;

  auto* contact = new ToeContact(forces_, foot_, p_FT_, params_.contact);
  SimTK::Force::Custom(forces_, contact);
  contact_ = contact;

  auto* push = new PushForce(forces_, body_);
  SimTK::Force::Custom(forces_, push);
  push_ = push;

  auto* sampler = new ControlSampler(*this, params_.simulation.control_period);
  system_.addEventHandler(sampler);
  sampler_ = sampler;
  auto* apex = new ApexWatcher(*this);
  system_.addEventHandler(apex);
  apex_ = apex;
  // After the controller's sampler, so that at a shared sample time the
  // controller reads the state before the push changes.
  auto* push_sampler = new PushSampler(*this, params_.simulation.control_period);
  system_.addEventHandler(push_sampler);
  push_sampler_ = push_sampler;

  system_.realizeTopology();
}

KenkenModel::~KenkenModel() = default;

SimTK::State KenkenModel::defaultState() const {
  SimTK::State s = system_.getDefaultState();
  system_.realizeModel(s);
  return s;
}

Configuration KenkenModel::configuration(const SimTK::State& s) const {
  Configuration c;
  c.phi = body_.getOneQ(s, 0);
  c.x = body_.getOneQ(s, 1);
  c.z = body_.getOneQ(s, 2);
  c.q1 = thigh_.getOneQ(s, 0);
  c.q2 = shank_.getOneQ(s, 0);
  c.q3 = foot_.getOneQ(s, 0);
  return c;
}

Velocity KenkenModel::velocity(const SimTK::State& s) const {
  Velocity v;
  v.phid = body_.getOneU(s, 0);
  v.xd = body_.getOneU(s, 1);
  v.zd = body_.getOneU(s, 2);
  v.q1d = thigh_.getOneU(s, 0);
  v.q2d = shank_.getOneU(s, 0);
  v.q3d = foot_.getOneU(s, 0);
  return v;
}

void KenkenModel::setConfiguration(SimTK::State& s, const Configuration& c) const {
  body_.setOneQ(s, 0, c.phi);
  body_.setOneQ(s, 1, c.x);
  body_.setOneQ(s, 2, c.z);
  thigh_.setOneQ(s, 0, c.q1);
  shank_.setOneQ(s, 0, c.q2);
  foot_.setOneQ(s, 0, c.q3);
}

void KenkenModel::setVelocity(SimTK::State& s, const Velocity& v) const {
  body_.setOneU(s, 0, v.phid);
  body_.setOneU(s, 1, v.xd);
  body_.setOneU(s, 2, v.zd);
  thigh_.setOneU(s, 0, v.q1d);
  shank_.setOneU(s, 0, v.q2d);
  foot_.setOneU(s, 0, v.q3d);
}

double KenkenModel::totalMass() const {
  const auto& l = params_.leg;
  return params_.body.mass + l.thigh.mass + l.shank.mass + l.foot.mass;
}

SimTK::Vec2 KenkenModel::toeInBody(const SimTK::State& s) const {
  const Vec3 p_BT = foot_.findStationLocationInAnotherBody(s, p_FT_, body_);
  return {p_BT[0], p_BT[1]};
}

LinkPoints KenkenModel::linkPoints(const SimTK::State& s) const {
  auto xz = [](const Vec3& p) { return SimTK::Vec2(p[0], p[1]); };
  const auto& b = params_.body;
  LinkPoints p;
  p.p_WTail = xz(body_.findStationLocationInGround(s, Vec3(b.tail_x, 0, 0)));
  p.p_WNose = xz(body_.findStationLocationInGround(s, Vec3(b.tail_x + b.length, 0, 0)));
  p.p_WH = xz(thigh_.getBodyOriginLocation(s));
  p.p_WK = xz(shank_.getBodyOriginLocation(s));
  p.p_WA = xz(foot_.getBodyOriginLocation(s));
  p.p_WT = xz(foot_.findStationLocationInGround(s, p_FT_));
  p.p_WHeel = xz(foot_.findStationLocationInGround(s, p_FH_));
  p.p_WS = xz(thigh_.findStationLocationInGround(s, p_TA_));
  return p;
}

LinkPoints KenkenModel::linkPoints(const Configuration& q) const {
  SimTK::State s = defaultState();
  setConfiguration(s, q);
  system_.realize(s, SimTK::Stage::Position);
  return linkPoints(s);
}

Configuration KenkenModel::nominalPose(double leg_length, double toe_height) const {
  const double l = params_.leg.shank.length;
  const double c = (leg_length * leg_length / (l * l) - 5.0) / 4.0;
  if (c < -1.0 || c > 1.0)
    throw std::runtime_error("nominal leg length " + std::to_string(leg_length) +
                             " m is outside the reach of the leg");
  Configuration q;
  q.q2 = -std::acos(c);
  q.q3 = q.q2;
  // Toe under the system CM: iterate on the hip angle; the CM moves with the
  // leg, so a few fixed-point steps are needed (each shifts θ by the
  // horizontal CM–toe offset over the leg length).
  SimTK::State s = defaultState();
  double theta = 0.0;
  for (int k = 0; k < 30; ++k) {
    q.q1 = -theta + std::atan2(std::sin(q.q2), 2.0 + std::cos(q.q2));
    setConfiguration(s, q);
    system_.realize(s, SimTK::Stage::Position);
    const Vec3 cm = matter_.calcSystemMassCenterLocationInGround(s);
    const Vec3 toe = foot_.findStationLocationInGround(s, p_FT_);
    const double offset = cm[0] - toe[0];
    if (std::abs(offset) < 1e-12) break;
    theta += offset / leg_length;
  }
  setConfiguration(s, q);
  system_.realize(s, SimTK::Stage::Position);
  q.z = toe_height - foot_.findStationLocationInGround(s, p_FT_)[1];
  return q;
}

SimTK::State KenkenModel::initialState(const InitialCondition& ic) const {
  SimTK::State s = defaultState();
  switch (ic.kind) {
    case InitialCondition::Kind::kDrop:
    case InitialCondition::Kind::kStanding: {
      // Standing: the toe pressed in by the static penetration that carries
      // the robot's weight, k δ^1.5 = m g.
      const double weight = matter_.calcSystemMass(s) * params_.simulation.gravity;
      const double static_penetration = std::pow(weight / params_.contact.stiffness, 2.0 / 3.0);
      const double toe_height =
          ic.kind == InitialCondition::Kind::kDrop ? ic.drop_height : -static_penetration;
      setConfiguration(s, nominalPose(ic.leg_length, toe_height));
      Velocity v;
      v.xd = ic.forward_speed;
      setVelocity(s, v);
      break;
    }
    case InitialCondition::Kind::kFile:
      loadStateJson(*this, s, ic.state_file);
      break;
  }
  system_.realize(s, SimTK::Stage::Position);
  return s;
}

controller::SensorReading KenkenModel::readSensors(const SimTK::State& s) const {
  const Configuration c = configuration(s);
  controller::SensorReading r;
  r.t = s.getTime();
  r.x = c.x;
  r.z = c.z;
  r.phi = c.phi;
  r.q1 = c.q1;
  r.q2 = c.q2;
  r.q3 = c.q3;
  r.foot_switch = contact_->footSwitch(s);
  return r;
}

void KenkenModel::applyCommand(SimTK::State& s, const controller::CurrentCommand& cmd) const {
  hip_->setCurrent(s, cmd.i1);
  knee_->setCurrent(s, cmd.i2);
}

EnergyTerms KenkenModel::energy(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Dynamics);
  EnergyTerms e;
  e.kinetic = system_.calcKineticEnergy(s);
  e.potential = system_.calcPotentialEnergy(s);
  return e;
}

std::optional<std::string> KenkenModel::fallReason(const SimTK::State& s) const {
  const Configuration c = configuration(s);
  const auto& sim = params_.simulation;
  if (!std::isfinite(c.x) || !std::isfinite(c.z) || !std::isfinite(c.phi))
    return std::string("non-finite state");
  if (c.z < sim.fall_hip_height)
    return "hip height " + std::to_string(c.z) + " m below " + std::to_string(sim.fall_hip_height);
  if (std::abs(c.phi) > sim.fall_pitch)
    return "body pitch " + std::to_string(c.phi) + " rad beyond ±" + std::to_string(sim.fall_pitch);
  const auto& b = params_.body;
  const Vec3 tail = body_.findStationLocationInGround(s, Vec3(b.tail_x, 0, 0));
  const Vec3 nose = body_.findStationLocationInGround(s, Vec3(b.tail_x + b.length, 0, 0));
  // The ground under each point (flat, or a run's ground steps).
  auto below = [&](const Vec3& p) { return p[1] < contact_->groundHeight(p[0]); };
  if (below(tail)) return std::string("body tail hit the ground");
  if (below(nose)) return std::string("body nose hit the ground");
  const Vec3 knee = shank_.getBodyOriginLocation(s);
  if (below(knee)) return std::string("knee hit the ground");
  return std::nullopt;
}

Sample KenkenModel::sample(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Acceleration);
  Sample out;
  out.t = s.getTime();
  out.q = configuration(s);
  out.u = velocity(s);
  // Virtual leg from the simulated toe, and the paper's "dummy" leg of the
  // ideal four-bar (q3 = q2) from the controller's kinematics.
  const SimTK::Vec2 toe_B = toeInBody(s);
  const controller::VirtualLeg actual =
      controller::virtualLegFromToe(controller::PlanarPoint{toe_B[0], toe_B[1]});
  out.r = actual.r;
  out.theta = actual.theta;
  const controller::VirtualLeg ideal = controller::idealForwardKinematics(
      controller::LegJoints{out.q.q1, out.q.q2}, params_.leg.shank.length);
  out.r_ideal = ideal.r;
  out.theta_ideal = ideal.theta;
  const Vec3 cm = matter_.calcSystemMassCenterLocationInGround(s);
  out.cm_x = cm[0];
  out.cm_z = cm[1];
  const ContactSample contact = contact_->evaluate(s);
  out.toe_x = contact.p_WT[0];
  out.toe_z = contact.p_WT[1];
  out.foot_switch = contact.normal > params_.contact.switch_threshold;
  out.grf_x = contact.tangential;
  out.grf_z = contact.normal;
  out.spring_force = spring_->tension(s);
  out.hip = hip_->evaluate(s);
  out.knee = knee_->evaluate(s);
  out.hip_current = hip_->current(s);
  out.knee_current = knee_->current(s);
  out.hip_supply_energy = hip_->supplyEnergy(s);
  out.knee_supply_energy = knee_->supplyEnergy(s);
  out.hip_work = hip_->pistonWork(s);
  out.knee_work = knee_->pistonWork(s);
  out.energy = energy(s);
  if (sampler_->source() != nullptr) out.phase = sampler_->source()->phase();
  return out;
}

Sample KenkenModel::hopSample(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Velocity);
  Sample out;
  out.t = s.getTime();
  out.q = configuration(s);
  out.u = velocity(s);
  out.foot_switch = contact_->evaluate(s).normal > params_.contact.switch_threshold;
  out.hip_supply_energy = hip_->supplyEnergy(s);
  out.knee_supply_energy = knee_->supplyEnergy(s);
  if (sampler_->source() != nullptr) out.phase = sampler_->source()->phase();
  return out;
}

void saveStateJson(const KenkenModel& model, const SimTK::State& s, const std::string& path,
                   const ControllerSnapshot* controller) {
  nlohmann::json j;
  j["format"] = "hoptune-state-1";
  j["t"] = s.getTime();
  const Configuration c = model.configuration(s);
  const Velocity v = model.velocity(s);
  j["q"] = {{"phi", c.phi}, {"x", c.x}, {"z", c.z}, {"q1", c.q1}, {"q2", c.q2}, {"q3", c.q3}};
  j["u"] = {{"phi", v.phid}, {"x", v.xd}, {"z", v.zd},
            {"q1", v.q1d}, {"q2", v.q2d}, {"q3", v.q3d}};
  auto act = [&](const HydraulicForce& a) {
    const ActuatorState st = a.actuatorState(s);
    return nlohmann::json{{"spool", st.spool}, {"spool_rate", st.spool_rate},
                          {"c1", st.c1}, {"c2", st.c2}, {"current", a.current(s)}};
  };
  j["hip"] = act(model.hip());
  j["knee"] = act(model.knee());
  // The stiction deflection of the toe from its anchor (0 with the
  // regularized friction model, which has no such state).
  j["toe"] = {{"deflection", model.contact().deflection(s)}};
  if (controller != nullptr) j["controller"] = controllerSnapshotJson(*controller);
  common::writeFileAtomic(path, j.dump(2) + "\n");
}

namespace {

// The plausible range of each state-file number (checkStateFile()).
struct Plausible {
  const char* group;
  const char* key;
  double lo, hi;
  const char* why;
};

std::vector<Plausible> plausibleRanges(const ModelParams& p) {
  constexpr double kStopMargin = 0.2;  // [rad] past a stop: the stops are compliant
  const double ps = p.hydraulics.supply_pressure;
  const double c_lo = p.hydraulics.vapour_pressure / ps - 0.5;
  const double c_hi = p.hydraulics.relief_pressure / ps + 0.5;
  std::vector<Plausible> r = {
      {"q", "phi", -M_PI, M_PI, "rad, a pitch within ±π"},
      {"q", "x", -1e3, 1e3, "m"},
      {"q", "z", -0.1, 10.0, "m"},
      {"q", "q1", p.leg.hip_min - kStopMargin, p.leg.hip_max + kStopMargin, "rad, the hip stops ± 0.2 rad"},
      {"q", "q2", p.leg.knee_min - kStopMargin, p.leg.knee_max + kStopMargin, "rad, the knee stops ± 0.2 rad"},
      {"q", "q3", p.leg.ankle_min - kStopMargin, p.leg.ankle_max + kStopMargin, "rad, the ankle stops ± 0.2 rad"},
      {"u", "phi", -200, 200, "rad/s"},
      {"u", "x", -20, 20, "m/s"},
      {"u", "z", -20, 20, "m/s"},
      {"u", "q1", -200, 200, "rad/s"},
      {"u", "q2", -200, 200, "rad/s"},
      {"u", "q3", -200, 200, "rad/s"}};
  for (const char* a : {"hip", "knee"}) {
    r.push_back({a, "spool", -2, 2, "rated openings"});
    r.push_back({a, "spool_rate", -1e3, 1e3, "1/ω_n"});
    r.push_back({a, "c1", c_lo, c_hi, "P/P_s, vapour to relief pressure ± 0.5"});
    r.push_back({a, "c2", c_lo, c_hi, "P/P_s, vapour to relief pressure ± 0.5"});
    r.push_back({a, "current", -0.1, 0.1, "A"});
  }
  return r;
}

// `value`, the state file's entry at `key`, checked against [lo, hi].
double checkedNumber(const nlohmann::json& value, const std::string& key, double lo, double hi,
                     const char* why, const std::string& path) {
  const auto fail = [&](const std::string& what) {
    throw StateFileError(path + ": key '" + key + "' " + what);
  };
  if (value.is_null()) fail("is missing");
  if (!value.is_number()) fail("= " + value.dump() + " is not a number");
  const double v = value.get<double>();
  if (!(v >= lo && v <= hi))
    fail("= " + value.dump() + " is outside the plausible range " + common::rangeText(lo, hi) +
         " (" + why + ")");
  return v;
}

// The number at group.key of the state file, checked against its range.
double stateNumber(const nlohmann::json& j, const Plausible& r, const std::string& path) {
  if (!j.contains(r.group) || !j[r.group].is_object())
    throw StateFileError(path + ": key '" + r.group + "' must be an object of numbers");
  const nlohmann::json& group = j[r.group];
  return checkedNumber(group.contains(r.key) ? group[r.key] : nlohmann::json(),
                       std::string(r.group) + "." + r.key, r.lo, r.hi, r.why, path);
}

// The state file's JSON, its format and every number checked.
nlohmann::json checkedStateJson(const KenkenModel& model, const std::string& path) {
  nlohmann::json j;
  try {
    j = readStateFileJson(path);
  } catch (const std::exception& e) {
    throw StateFileError(e.what());
  }
  if (!j.is_object()) throw StateFileError(path + ": a state file is a JSON object");
  const auto format = j.find("format");  // value() would throw on a non-string
  if (format == j.end() || !format->is_string() || *format != "hoptune-state-1")
    throw StateFileError(path + ": key 'format' must be \"hoptune-state-1\" (a file written by "
                         "simulate --save-state or poincare)");
  for (const Plausible& r : plausibleRanges(model.params())) stateNumber(j, r, path);
  if (j.contains("toe")) stateNumber(j, {"toe", "deflection", -0.1, 0.1, "m"}, path);
  if (j.contains("t")) checkedNumber(j["t"], "t", -1e6, 1e6, "s", path);
  return j;
}

}  // namespace

void checkStateFile(const KenkenModel& model, const std::string& path) {
  checkedStateJson(model, path);
}

void loadStateJson(const KenkenModel& model, SimTK::State& s, const std::string& path) {
  const nlohmann::json j = checkedStateJson(model, path);
  const auto num = [&](const char* group, const char* key) { return j[group][key].get<double>(); };
  Configuration c;
  c.phi = num("q", "phi");
  c.x = num("q", "x");
  c.z = num("q", "z");
  c.q1 = num("q", "q1");
  c.q2 = num("q", "q2");
  c.q3 = num("q", "q3");
  Velocity v;
  v.phid = num("u", "phi");
  v.xd = num("u", "x");
  v.zd = num("u", "z");
  v.q1d = num("u", "q1");
  v.q2d = num("u", "q2");
  v.q3d = num("u", "q3");
  model.setConfiguration(s, c);
  model.setVelocity(s, v);
  for (const auto& [actuator, name] : {std::pair<const HydraulicForce*, const char*>{&model.hip(), "hip"},
                                       {&model.knee(), "knee"}}) {
    actuator->setActuatorState(s, ActuatorState{num(name, "spool"), num(name, "spool_rate"),
                                                num(name, "c1"), num(name, "c2")});
    actuator->setCurrent(s, num(name, "current"));
  }
  // Optional: a file from before the stiction model starts on its anchor.
  if (j.contains("toe")) model.contact().setDeflection(s, num("toe", "deflection"));
  s.setTime(j.value("t", 0.0));
}

}  // namespace hoptune::sim
