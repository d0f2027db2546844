#pragma once
/// @file
/// The sampled-controller adapter between the Simbody plant and any input
/// source: every control period it reads the sensors as the robot has them,
/// asks the source for a current command, and writes it into the actuators'
/// held-current variables (zero-order hold until the next sample).
///
/// The robot runs the same InputSource through its own I/O loop, so the
/// controller cannot tell simulation from hardware.

#include <Simbody.h>

#include <limits>
#include <string>

#include "controller/controller_io.h"

namespace hoptune::sim {

class KenkenModel;

/// Anything that turns a sensor frame into valve currents: an open-loop
/// schedule, the FSM controller, or a remote controller over UDP.
class InputSource {
 public:
  virtual ~InputSource() = default;
  /// Called once per control period with the latest sensor frame.
  virtual controller::CurrentCommand update(const controller::SensorReading& reading) = 0;
  /// Controller phase for the time series, −1 when there is none.
  virtual int phase() const { return -1; }
};

class ControlSampler : public SimTK::PeriodicEventHandler {
 public:
  ControlSampler(const KenkenModel& model, double period);

  /// The source to call; not owned, may be null (currents stay as they are).
  void setSource(InputSource* source) { source_ = source; }
  InputSource* source() const { return source_; }

  /// Takes one sample at the state's time unless one was already taken then.
  void sampleNow(SimTK::State& state) const;
  /// Forget the last sample time and any error, for a fresh run.
  void reset() const {
    last_sample_time_ = -std::numeric_limits<double>::infinity();
    error_.clear();
  }
  /// Record that a sample was taken at `t` (a run restarted between samples).
  void markSampled(double t) const { last_sample_time_ = t; }
  /// Time of the last sample taken.
  double lastSampleTime() const { return last_sample_time_; }
  /// Set when the source threw or returned a non-finite current.
  const std::string& error() const { return error_; }

  void handleEvent(SimTK::State& state, SimTK::Real accuracy,
                   bool& should_terminate) const override;

 private:
  const KenkenModel& model_;
  InputSource* source_ = nullptr;
  // The sampler belongs to one System, which belongs to one thread.
  mutable double last_sample_time_ = -std::numeric_limits<double>::infinity();
  mutable std::string error_;
};

}  // namespace hoptune::sim
