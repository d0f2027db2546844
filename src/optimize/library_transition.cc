#include "optimize/library_transition.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "common/exact_number.h"
#include "common/text.h"
#include "optimize/study.h"
#include "sim/gait_library.h"
#include "sim/kenken_model.h"

namespace hoptune::optimize {

void readTransitionSpec(common::YamlMap& acceptance, const std::vector<double>& speeds,
                        TransitionSpec& spec) {
  if (!acceptance.has("transition")) return;
  common::YamlMap t = acceptance.map("transition");
  spec.enabled = true;
  const std::string text = t.text("profile", "", true);
  spec.duration = t.number("duration", spec.duration, 1, 600);
  const controller::ProfileShape shape = controller::profileShapeFromString(
      t.choice("shape", "ramp", {"ramp", "step"}), t.full("shape"));
  spec.blend = controller::gaitBlendFromString(
      t.choice("blend", controller::toString(spec.blend), {"interpolate", "nearest"}),
      t.full("blend"));
  const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
  try {
    spec.profile = controller::parseSpeedProfile(text, "is refused", *lo, *hi, shape,
                                                 spec.duration);
  } catch (const controller::ProfileError& e) {
    t.fail(t.full("profile"), e.what());
  }
  t.finish();
}

void writeTransitionSpec(std::ostream& os, const TransitionSpec& spec) {
  if (!spec.enabled) return;
  os << "\n  transition: {profile: " << common::yamlQuoted(controller::toString(spec.profile))
     << ", duration: " << common::formatExactG(spec.duration)
     << ", shape: " << controller::toString(spec.profile.shape)
     << ", blend: " << controller::toString(spec.blend) << "}";
}

sim::SimulateOutcome runLibraryTransition(
    const std::string& library_dir, const Study& study, const sim::ModelParams& model,
    const std::function<std::string(const std::string&)>& resolve) {
  const TransitionSpec& spec = study.acceptance.transition;
  const sim::GaitLibraryFiles lib =
      sim::loadGaitLibrary(library_dir, "acceptance.transition of", resolve);
  sim::SimulateSpec run;
  run.model_file = study.model_file;
  run.controller = "fsm";
  run.gait_schedule = controller::GaitSchedule{lib.library, spec.profile, spec.blend};
  run.library_dir = library_dir;
  run.options.duration = spec.duration;
  run.options.initial = study.initial;
  run.options.record = false;
  sim::KenkenModel kenken(model);
  return sim::runSimulateSpec(kenken, model, run);
}

std::string transitionCriterion(const TransitionSpec& spec) {
  return "transition " + controller::toString(spec.profile) + " (" +
         controller::toString(spec.profile.shape) + ", " + controller::toString(spec.blend) +
         ") in " + common::formatExactG(spec.duration) + " s: no fall";
}

std::string transitionCommand(const std::string& library_dir, const TransitionSpec& spec,
                              const std::string& out) {
  return "hoptune simulate --library " + library_dir + " --speed-profile \"" +
         controller::toString(spec.profile) + "\" --profile-shape " +
         controller::toString(spec.profile.shape) + " --blend " + controller::toString(spec.blend) +
         " --duration " + common::formatExactG(spec.duration) + " --out " + out;
}

}  // namespace hoptune::optimize
