#include "sim/control_sampler.h"

#include <cmath>
#include <exception>

#include "sim/kenken_model.h"

namespace hoptune::sim {

ControlSampler::ControlSampler(const KenkenModel& model, double period)
    : SimTK::PeriodicEventHandler(period), model_(model) {}

void ControlSampler::sampleNow(SimTK::State& state) const {
  if (source_ == nullptr || state.getTime() == last_sample_time_) return;
  last_sample_time_ = state.getTime();
  model_.multibodySystem().realize(state, SimTK::Stage::Velocity);
  controller::CurrentCommand cmd;
  try {
    cmd = source_->update(model_.readSensors(state));
  } catch (const std::exception& e) {
    error_ = std::string("controller raised: ") + e.what();
    cmd = {};
  }
  if (!std::isfinite(cmd.i1) || !std::isfinite(cmd.i2)) {
    error_ = "controller returned a non-finite current";
    cmd = {};
  }
  model_.applyCommand(state, cmd);
}

void ControlSampler::handleEvent(SimTK::State& state, SimTK::Real /*accuracy*/,
                                 bool& should_terminate) const {
  sampleNow(state);
  if (!error_.empty()) should_terminate = true;
}

}  // namespace hoptune::sim
