#pragma once
/// @file
/// The simulator's adapter for the FSM hopping controller of src/controller:
/// it turns the plant's sensor frame into what the robot's encoders would
/// report (optional quantisation and noise) and calls controller::step()
/// with an explicit controller state, exactly as the robot's loop does.
/// Given a gait schedule (controller/gait_schedule.h), it also swaps the
/// parameter set at each flight apex for the library's set at the profile's
/// speed, and records every swap.

#include <cstdint>
#include <random>
#include <optional>
#include <vector>

#include "controller/fsm_controller.h"
#include "controller/gait_schedule.h"
#include "sim/control_sampler.h"

namespace hoptune::sim {

/// Encoder imperfections added by the adapter; all zero means ideal sensors.
struct SensorNoise {
  double joint_resolution = 0.0;  ///< Joint encoder quantum [rad], e.g. 2π/4096.
  double boom_resolution = 0.0;   ///< Boom x, z encoder quantum [m].
  double pitch_resolution = 0.0;  ///< Boom pitch encoder quantum [rad].
  double joint_noise = 0.0;       ///< Std. dev. of white noise on q1..q3 [rad].
  double boom_noise = 0.0;        ///< Std. dev. of white noise on x, z [m].
  std::uint64_t seed = 1;         ///< Seed of the noise generator.
};

/// One parameter swap of a scheduled run.
struct ScheduleSwitch {
  double time = 0.0;  ///< Time stamp of the sample after which the set changed [s].
  controller::Phase phase = controller::Phase::kSwing;  ///< The FSM phase then.
  bool initial = false;  ///< The set chosen before the first sample.
  controller::ActiveSet set;  ///< The set from then on.
  std::string label;          ///< controller::activeSetLabel() of `set`.
};

class FsmSource : public InputSource {
 public:
  FsmSource(const controller::FsmParams& params, const SensorNoise& noise = {},
            controller::Phase start = controller::Phase::kSwing);
  /// A scheduled controller: it starts with the set for the profile's speed
  /// at `start_time` and swaps sets at each flight apex. `schedule` must
  /// have passed validateGaitLibrary() and its profile lie inside the
  /// library's speed range.
  FsmSource(const controller::GaitSchedule& schedule, const SensorNoise& noise = {},
            double start_time = 0.0);

  controller::CurrentCommand update(const controller::SensorReading& reading) override;
  int phase() const override { return static_cast<int>(state_.phase); }

  const controller::FsmState& state() const { return state_; }
  controller::FsmState& mutableState() { return state_; }
  const controller::FsmParams& params() const { return params_; }
  /// Every set a scheduled run used, in time order (the first is the
  /// initial one); empty without a schedule.
  const std::vector<ScheduleSwitch>& switches() const { return switches_; }

 private:
  controller::SensorReading corrupt(const controller::SensorReading& r);
  void useSet(double t, bool initial);

  controller::FsmParams params_;
  controller::FsmState state_;
  SensorNoise noise_;
  std::mt19937_64 rng_;
  std::optional<controller::GaitSchedule> schedule_;
  controller::GaitScheduleState schedule_state_;
  std::vector<ScheduleSwitch> switches_;
};

}  // namespace hoptune::sim
