#include "sim/fsm_source.h"

#include <cmath>

namespace hoptune::sim {
namespace {

double quantise(double v, double quantum) {
  return quantum > 0 ? quantum * std::round(v / quantum) : v;
}

}  // namespace

FsmSource::FsmSource(const controller::FsmParams& params, const SensorNoise& noise,
                     controller::Phase start)
    : params_(params),
      state_(controller::initialState(params, start)),
      noise_(noise),
      rng_(noise.seed) {}

FsmSource::FsmSource(const controller::GaitSchedule& schedule, const SensorNoise& noise,
                     double start_time)
    : noise_(noise), rng_(noise.seed), schedule_(schedule) {
  useSet(start_time, true);
  state_ = controller::initialState(params_);
}

void FsmSource::useSet(double t, bool initial) {
  ScheduleSwitch s;
  s.time = t;
  s.phase = state_.phase;
  s.initial = initial;
  s.set = controller::gaitSetFor(schedule_->library, schedule_->profile.at(t), schedule_->blend);
  s.label = controller::activeSetLabel(schedule_->library, s.set);
  params_ = s.set.params;
  switches_.push_back(std::move(s));
}

controller::SensorReading FsmSource::corrupt(const controller::SensorReading& r) {
  controller::SensorReading out = r;
  std::normal_distribution<double> unit(0.0, 1.0);
  auto joint = [&](double q) {
    const double n = noise_.joint_noise > 0 ? noise_.joint_noise * unit(rng_) : 0.0;
    return quantise(q + n, noise_.joint_resolution);
  };
  auto boom = [&](double p) {
    const double n = noise_.boom_noise > 0 ? noise_.boom_noise * unit(rng_) : 0.0;
    return quantise(p + n, noise_.boom_resolution);
  };
  out.x = boom(r.x);
  out.z = boom(r.z);
  out.phi = quantise(r.phi, noise_.pitch_resolution);
  out.q1 = joint(r.q1);
  out.q2 = joint(r.q2);
  out.q3 = joint(r.q3);
  return out;
}

controller::CurrentCommand FsmSource::update(const controller::SensorReading& reading) {
  const controller::CurrentCommand command = controller::step(corrupt(reading), params_, state_);
  // A scheduled run swaps sets between samples, at the flight apex only.
  if (schedule_ && controller::passedApex(state_, schedule_state_)) useSet(reading.t, false);
  return command;
}

}  // namespace hoptune::sim
