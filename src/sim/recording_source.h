#pragma once
/// @file
/// An InputSource that records what passes through another one: each
/// sensor reading and the command returned for it, numbered like the frames
/// of the UDP protocol (seq 1, 2, …). `hoptune simulate --sensor-log FILE`
/// writes the record as a sensor log (controller/stream_log.h) that
/// `hoptune-controller --replay` can feed to the robot-side loop.
///
/// The readings are recorded as the plant produced them, before any encoder
/// noise an FsmSource adds itself, so a replay reproduces the currents
/// exactly only with ideal sensors (the default).

#include <vector>

#include "robot/stream_log.h"
#include "sim/control_sampler.h"

namespace hoptune::sim {

class RecordingSource : public InputSource {
 public:
  /// `inner` is not owned and must outlive this source.
  explicit RecordingSource(InputSource& inner) : inner_(inner) {}

  controller::CurrentCommand update(const controller::SensorReading& reading) override;
  int phase() const override { return inner_.phase(); }

  const std::vector<robot::SensorLogRow>& rows() const { return rows_; }

 private:
  InputSource& inner_;
  std::vector<robot::SensorLogRow> rows_;
};

/// Writes `rows` with their commands as a sensor log, atomically, creating
/// the folder if needed.
void writeSensorLog(const std::string& path, const std::vector<robot::SensorLogRow>& rows);

}  // namespace hoptune::sim
