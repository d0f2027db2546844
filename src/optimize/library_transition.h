#pragma once
/// @file
/// The speed-transition acceptance run of a gait library: one run of the
/// library's sets scheduled over a desired-speed profile
/// (controller/gait_schedule.h), from the study's initial condition on its
/// model, exactly as `hoptune simulate --library DIR --speed-profile ...`
/// runs it. The study file states it as
///
///   acceptance:
///     transition: {profile: "0:0,6:1.0,...", duration: 30, shape: ramp, blend: interpolate}
///
/// and `hoptune check` holds it to one row: the run must not fall.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "common/yaml_reader.h"
#include "controller/gait_schedule.h"
#include "controller/speed_profile.h"
#include "sim/model_params.h"
#include "sim/simulate_run.h"

namespace hoptune::optimize {

struct Study;

/// acceptance.transition of a study.
struct TransitionSpec {
  bool enabled = false;             ///< The study has a transition run.
  controller::SpeedProfile profile; ///< Within the study's speed range.
  double duration = 30.0;           ///< Simulated time [s], [1, 600].
  controller::GaitBlend blend = controller::GaitBlend::kInterpolate;
};

/// Reads `acceptance.transition` from the acceptance map `acceptance` when it
/// is there; the profile's speeds must lie within [min, max] of `speeds`
/// (the study's). Throws common::InputError naming the key, the entry and
/// the valid range.
void readTransitionSpec(common::YamlMap& acceptance, const std::vector<double>& speeds,
                        TransitionSpec& spec);

/// Writes the `  transition: {...}` line of the resolved study (nothing when
/// not enabled, so that a study without one keeps its text and hash).
void writeTransitionSpec(std::ostream& os, const TransitionSpec& spec);

/// Runs the transition of `study` with the library in results folder
/// `library_dir` on `model` (the study's model, loaded). Throws when the
/// library cannot be read; what happens in the run is in the outcome (its
/// `tracking` is always set).
sim::SimulateOutcome runLibraryTransition(const std::string& library_dir, const Study& study,
                                          const sim::ModelParams& model,
                                          const std::function<std::string(const std::string&)>& resolve);

/// The check row's criterion text, "transition 0:0,...,30:0.5 (ramp,
/// interpolate) in 30 s: no fall".
std::string transitionCriterion(const TransitionSpec& spec);

/// The command that re-makes the committed transition outputs of a library
/// results folder `library_dir` into `out` (for READMEs and messages).
std::string transitionCommand(const std::string& library_dir, const TransitionSpec& spec,
                              const std::string& out);

}  // namespace hoptune::optimize
