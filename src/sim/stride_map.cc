#include "sim/stride_map.h"

#include <cmath>
#include <exception>

#include "sim/control_sampler.h"
#include "sim/fsm_source.h"
#include "sim/simulation.h"

namespace hoptune::sim {

const std::vector<std::string>& KenkenStrideMap::names() {
  static const std::vector<std::string> kNames = {
      // plant: every continuous state but x
      "phi", "z", "q1", "q2", "q3", "phid", "xd", "zd", "q1d", "q2d", "q3d",
      "hip_spool", "hip_spool_rate", "hip_c1", "hip_c2",
      "knee_spool", "knee_spool_rate", "knee_c1", "knee_c2",
      // zero-order hold
      "hip_current", "knee_current",
      // controller memory
      "time_since_lift_off", "theta_lift_off", "r_lift_off", "theta_touchdown", "stance_time",
      "est_xd", "est_zd", "est_phid", "est_q1d", "est_q2d", "est_q3d",
      "est_dx", "est_dz", "est_dphi", "est_dq1", "est_dq2", "est_dq3"};
  return kNames;
}

KenkenStrideMap::KenkenStrideMap(const ModelParams& model, const controller::FsmParams& params,
                                 double accuracy)
    : model_(model), params_(params), accuracy_(accuracy) {}

std::vector<double> KenkenStrideMap::scales() const {
  // Typical size of a meaningful change of each coordinate.
  const double rated = model_.hydraulics.rated_current;
  return {0.1, 0.05, 0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
          0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1,
          rated, rated,
          0.05, 0.1, 0.05, 0.1, 0.05,
          1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
          1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3};
}

SectionPoint KenkenStrideMap::pack(const KenkenModel& model, const SimTK::State& s,
                                   const controller::FsmState& fsm,
                                   double last_sample_time) const {
  const Configuration c = model.configuration(s);
  const Velocity v = model.velocity(s);
  const ActuatorState h = model.hip().actuatorState(s);
  const ActuatorState k = model.knee().actuatorState(s);
  const auto& e = fsm.estimator;
  SectionPoint p;
  p.time = s.getTime();
  p.x_position = c.x;
  p.clock_phase = s.getTime() - last_sample_time;
  p.x = {c.phi, c.z, c.q1, c.q2, c.q3, v.phid, v.xd, v.zd, v.q1d, v.q2d, v.q3d,
         h.spool, h.spool_rate, h.c1, h.c2, k.spool, k.spool_rate, k.c1, k.c2,
         model.hip().current(s), model.knee().current(s),
         s.getTime() - fsm.t_lift_off, fsm.theta_lift_off, fsm.r_lift_off,
         fsm.theta_touchdown, fsm.stance_time,
         e.rate.x, e.rate.z, e.rate.phi, e.rate.q1, e.rate.q2, e.rate.q3,
         e.previous.x - c.x, e.previous.z - c.z, e.previous.phi - c.phi,
         e.previous.q1 - c.q1, e.previous.q2 - c.q2, e.previous.q3 - c.q3};
  return p;
}

void KenkenStrideMap::unpack(const KenkenModel& model, const SectionPoint& p, SimTK::State& s,
                             controller::FsmState& fsm) const {
  const std::vector<double>& x = p.x;
  s = model.defaultState();
  Configuration c;
  c.phi = x[0];
  c.z = x[1];
  c.q1 = x[2];
  c.q2 = x[3];
  c.q3 = x[4];
  model.setConfiguration(s, c);
  model.setVelocity(s, Velocity{x[6], x[7], x[5], x[8], x[9], x[10]});
  model.hip().setActuatorState(s, ActuatorState{x[11], x[12], x[13], x[14]});
  model.knee().setActuatorState(s, ActuatorState{x[15], x[16], x[17], x[18]});
  model.hip().setCurrent(s, x[19]);
  model.knee().setCurrent(s, x[20]);
  // The last sample was at t = 0; the section is clock_phase later.
  s.setTime(p.clock_phase);

  fsm = controller::initialState(params_, controller::Phase::kSwing);
  fsm.started = true;
  fsm.t_previous = 0.0;
  fsm.t_lift_off = p.clock_phase - x[21];
  fsm.theta_lift_off = x[22];
  fsm.r_lift_off = x[23];
  fsm.theta_touchdown = x[24];
  fsm.stance_time = x[25];
  fsm.t_touchdown = fsm.t_lift_off - fsm.stance_time;
  fsm.last_event = controller::Event::kLiftOff;
  fsm.last_event_time = fsm.t_lift_off;
  auto& e = fsm.estimator;
  e.initialized = true;
  e.rate = {x[26], x[27], x[28], x[29], x[30], x[31]};
  e.previous = {c.x + x[32], c.z + x[33], c.phi + x[34], c.q1 + x[35], c.q2 + x[36],
                c.q3 + x[37]};
}

StrideResult KenkenStrideMap::finishAtSample(KenkenModel& model, FsmSource& source,
                                             const RunResult& run, double start_time,
                                             double start_x) const {
  StrideResult r;
  if (run.summary.end != EndReason::kSection) {
    r.reason = std::string(toString(run.summary.end)) +
               (run.summary.detail.empty() ? "" : ": " + run.summary.detail);
    if (run.summary.end == EndReason::kCompleted) r.reason = "no flight apex within the time limit";
    return r;
  }
  if (source.state().phase != controller::Phase::kSwing) {
    r.reason = std::string("controller not in SWING at the apex (") +
               controller::toString(source.state().phase) + ")";
    return r;
  }
  // From the localized apex to the controller's next sample, which is then
  // taken: the section point is a sample instant (clock phase 0), so the map
  // is one of the sampled system and its fixed point a true periodic orbit.
  const double last_sample = model.sampler().lastSampleTime();
  const double t_sample = last_sample + model_.simulation.control_period;
  SimTK::State s = run.final_state;
  if (t_sample > s.getTime()) {
    RunOptions opt;
    opt.duration = t_sample - s.getTime();
    opt.record = false;
    opt.sample_at_start = false;
    opt.last_sample_time = last_sample;
    opt.accuracy = accuracy_;
    const RunResult rest = runSimulationFrom(model, &source, s, opt);
    if (rest.summary.end != EndReason::kCompleted) {
      r.reason = std::string("after the apex: ") + toString(rest.summary.end) +
                 (rest.summary.detail.empty() ? "" : ": " + rest.summary.detail);
      return r;
    }
    s = rest.final_state;
  }
  // The periodic handler may or may not have fired at the end time (it lies
  // within rounding of it); take the sample here if it did not.
  if (!(model.sampler().lastSampleTime() > last_sample)) {
    model.sampler().setSource(&source);  // a finished run detaches it
    model.sampler().sampleNow(s);
  }
  if (!model.sampler().error().empty()) {
    r.reason = "controller error at the section sample: " + model.sampler().error();
    return r;
  }
  if (source.state().phase != controller::Phase::kSwing) {
    r.reason = std::string("controller not in SWING at the section sample (") +
               controller::toString(source.state().phase) + ")";
    return r;
  }
  r.next = pack(model, s, source.state(), model.sampler().lastSampleTime());
  // The end time and the handler's sample time agree to rounding only.
  if (std::abs(r.next.clock_phase) < 1e-9) r.next.clock_phase = 0.0;
  r.period = r.next.time - start_time;
  r.distance = r.next.x_position - start_x;
  for (double v : r.next.x)
    if (!std::isfinite(v)) {
      r.reason = "non-finite section state";
      return r;
    }
  r.ok = true;
  return r;
}

StrideResult KenkenStrideMap::converge(const InitialCondition& initial, int apexes) const {
  try {
    KenkenModel model(model_);
    FsmSource source(params_);
    RunOptions opt;
    opt.initial = initial;
    opt.duration = 2.0 * apexes + 2.0;
    opt.record = false;
    opt.stop_at_apex = apexes;
    opt.accuracy = accuracy_;
    const RunResult run = runSimulation(model, &source, opt);
    return finishAtSample(model, source, run, 0.0, 0.0);
  } catch (const std::exception& e) {
    StrideResult r;
    r.reason = e.what();
    return r;
  }
}

StrideResult KenkenStrideMap::apply(const SectionPoint& start, double max_time) const {
  try {
    KenkenModel model(model_);
    FsmSource source(params_);
    SimTK::State s;
    unpack(model, start, s, source.mutableState());
    model.multibodySystem().realize(s, SimTK::Stage::Position);
    RunOptions opt;
    opt.duration = max_time;
    opt.record = false;
    opt.stop_at_apex = 1;
    opt.sample_at_start = false;
    opt.last_sample_time = 0.0;
    opt.accuracy = accuracy_;
    const RunResult run = runSimulationFrom(model, &source, s, opt);
    return finishAtSample(model, source, run, start.clock_phase, 0.0);
  } catch (const std::exception& e) {
    StrideResult r;
    r.reason = e.what();
    return r;
  }
}

}  // namespace hoptune::sim
