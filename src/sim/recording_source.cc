#include "sim/recording_source.h"

#include <filesystem>

#include "common/atomic_file.h"

namespace hoptune::sim {

controller::CurrentCommand RecordingSource::update(const controller::SensorReading& reading) {
  const controller::CurrentCommand command = inner_.update(reading);
  robot::SensorLogRow row;
  row.seq = rows_.size() + 1;
  row.reading = reading;
  row.has_command = true;
  row.command = command;
  rows_.push_back(row);
  return command;
}

void writeSensorLog(const std::string& path, const std::vector<robot::SensorLogRow>& rows) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) common::makeDirectories(parent.string());
  common::writeFileAtomic(path, robot::sensorLogCsv(rows, true));
}

}  // namespace hoptune::sim
