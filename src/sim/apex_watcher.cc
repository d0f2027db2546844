#include "sim/apex_watcher.h"

#include "sim/kenken_model.h"

namespace hoptune::sim {

ApexWatcher::ApexWatcher(const KenkenModel& model, double window)
    : SimTK::TriggeredEventHandler(SimTK::Stage::Velocity), model_(model) {
  // ż falls through zero at the apex: trigger on + → − only.
  getTriggerInfo().setTriggerOnRisingSignTransition(false);
  getTriggerInfo().setTriggerOnFallingSignTransition(true);
  getTriggerInfo().setRequiredLocalizationTimeWindow(window);
}

SimTK::Real ApexWatcher::getValue(const SimTK::State& state) const {
  return model_.velocity(state).zd;
}

void ApexWatcher::handleEvent(SimTK::State& state, SimTK::Real /*accuracy*/,
                              bool& should_terminate) const {
  model_.multibodySystem().realize(state, SimTK::Stage::Velocity);
  // An apex only in flight: the toe is above the ground (no contact force).
  if (model_.contact().evaluate(state).penetration > 0) return;
  if (state.getTime() < earliest_) return;
  times_.push_back(state.getTime());
  ++seen_;
  if (stop_after_ > 0 && seen_ >= stop_after_) {
    stopped_ = true;
    should_terminate = true;
  }
}

}  // namespace hoptune::sim
