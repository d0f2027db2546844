#pragma once
/// @file
/// Open-loop current schedules for the two servovalves: zero, constant,
/// step, sine, or piecewise-linear from a CSV file. They are sampled by the
/// same 0.5 ms zero-order hold as a controller.

#include <string>
#include <vector>

#include "sim/control_sampler.h"

namespace hoptune::sim {

/// The schedule of one valve current.
struct ChannelSchedule {
  enum class Kind { kZero, kConstant, kStep, kSine };
  Kind kind = Kind::kZero;
  double value = 0.0;      ///< Constant value, or the value after the step [A].
  double before = 0.0;     ///< Value before the step [A].
  double step_time = 0.0;  ///< Step time [s].
  double amplitude = 0.0;  ///< Sine amplitude [A].
  double frequency = 0.0;  ///< Sine frequency [Hz].
  double offset = 0.0;     ///< Sine offset [A].

  double at(double t) const;
};

/// A schedule for both currents: two channel schedules, or a table.
class OpenLoopSchedule : public InputSource {
 public:
  OpenLoopSchedule() = default;
  OpenLoopSchedule(ChannelSchedule hip, ChannelSchedule knee) : hip_(hip), knee_(knee) {}
  /// Reads a CSV with header `t,i1,i2` (s, A, A), times strictly increasing;
  /// linear in between, held beyond the ends. Throws std::runtime_error with
  /// the file, line and column of a bad entry.
  static OpenLoopSchedule fromCsv(const std::string& path);

  controller::CurrentCommand at(double t) const;
  controller::CurrentCommand update(const controller::SensorReading& reading) override {
    return at(reading.t);
  }

 private:
  ChannelSchedule hip_, knee_;
  std::vector<double> t_, i1_, i2_;  // table form when non-empty
};

}  // namespace hoptune::sim
