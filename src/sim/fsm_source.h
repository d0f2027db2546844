#pragma once
/// @file
/// The simulator's adapter for the FSM hopping controller of src/controller:
/// it turns the plant's sensor frame into what the robot's encoders would
/// report (optional quantisation and noise) and calls controller::step()
/// with an explicit controller state, exactly as the robot's loop does.

#include <cstdint>
#include <random>

#include "controller/fsm_controller.h"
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

class FsmSource : public InputSource {
 public:
  FsmSource(const controller::FsmParams& params, const SensorNoise& noise = {},
            controller::Phase start = controller::Phase::kSwing);

  controller::CurrentCommand update(const controller::SensorReading& reading) override;
  int phase() const override { return static_cast<int>(state_.phase); }

  const controller::FsmState& state() const { return state_; }
  controller::FsmState& mutableState() { return state_; }
  const controller::FsmParams& params() const { return params_; }

 private:
  controller::SensorReading corrupt(const controller::SensorReading& r);

  controller::FsmParams params_;
  controller::FsmState state_;
  SensorNoise noise_;
  std::mt19937_64 rng_;
};

}  // namespace hoptune::sim
