#pragma once
/// @file
/// Recorded streams as CSV text: the sensor log that `hoptune-controller
/// --replay` feeds to its loop (written by `hoptune simulate --sensor-log`,
/// or converted from a robot's recording), and the command log the replay
/// writes. Numbers are exact (exact_number.h), so a replay sees the doubles
/// that were recorded.
///
/// Sensor log: lines starting with '#' are comments, then the header
///   seq,t,x,z,phi,q1,q2,q3,foot_switch            or
///   seq,t,x,z,phi,q1,q2,q3,foot_switch,i1,i2
/// and one line per frame (foot_switch 0 or 1). The optional i1, i2 are the
/// currents the recording's controller applied for that frame [A].
///
/// Command log: the header
///   seq,t,status,phase,event,i1,i2
/// and one line per command frame sent: status ok/held/safe, phase and
/// event as names (fsm_controller.h, safety_monitor.h).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "controller/controller_io.h"
#include "robot/frame_protocol.h"

namespace hoptune::robot {

/// One recorded sensor frame, with the command applied if recorded.
struct SensorLogRow {
  std::uint64_t seq = 0;
  controller::SensorReading reading;
  bool has_command = false;
  controller::CurrentCommand command;
};

class StreamLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole sensor log; with_commands selects the header with i1, i2.
std::string sensorLogCsv(const std::vector<SensorLogRow>& rows, bool with_commands);

/// Parses a sensor log; throws StreamLogError naming `source`, the line and
/// the column.
std::vector<SensorLogRow> parseSensorLog(std::string_view text, const std::string& source);

/// Reads a sensor log file. Throws StreamLogError.
std::vector<SensorLogRow> readSensorLog(const std::string& path);

/// The whole command log.
std::string commandLogCsv(const std::vector<CommandFrame>& commands);

/// Parses a command log; throws StreamLogError.
std::vector<CommandFrame> parseCommandLog(std::string_view text, const std::string& source);

}  // namespace hoptune::robot
