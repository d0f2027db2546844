#include "robot/stream_log.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <system_error>

#include "common/exact_number.h"
#include "controller/fsm_controller.h"
#include "robot/safety_monitor.h"

namespace hoptune::robot {
namespace {

constexpr std::string_view kSensorHeader = "seq,t,x,z,phi,q1,q2,q3,foot_switch";
constexpr std::string_view kSensorCommandColumns = ",i1,i2";
constexpr std::string_view kCommandHeader = "seq,t,status,phase,event,i1,i2";

[[noreturn]] void refuse(const std::string& source, std::size_t line, const std::string& what) {
  throw StreamLogError(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parseUnsigned(std::string_view text, std::uint64_t& value) {
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// Calls `row(line_number, fields)` for each data line after the header.
template <typename OnRow>
void forEachRow(std::string_view text, const std::string& source, std::string_view& header,
                OnRow on_row) {
  std::size_t line_number = 0;
  bool have_header = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    if (!have_header) {
      have_header = true;
      header = line;
      continue;
    }
    on_row(line_number, splitFields(line));
  }
  if (!have_header) refuse(source, line_number, "no header line");
}

void appendNumber(std::string& out, double value) {
  char buffer[common::kExactNumberMaxLength + 1];
  out.append(buffer, common::formatExact(value, buffer, sizeof buffer));
}

}  // namespace

std::string sensorLogCsv(const std::vector<SensorLogRow>& rows, bool with_commands) {
  std::string out =
      "# hoptune sensor log (src/controller/stream_log.h): one sensor frame per line, SI units,\n"
      "# exact decimals.";
  out += with_commands ? " i1, i2: the currents the recording's controller applied.\n" : "\n";
  out += kSensorHeader;
  if (with_commands) out += kSensorCommandColumns;
  out += '\n';
  for (const SensorLogRow& row : rows) {
    const controller::SensorReading& r = row.reading;
    out += std::to_string(row.seq);
    for (const double v : {r.t, r.x, r.z, r.phi, r.q1, r.q2, r.q3}) {
      out += ',';
      appendNumber(out, v);
    }
    out += r.foot_switch ? ",1" : ",0";
    if (with_commands) {
      out += ',';
      appendNumber(out, row.command.i1);
      out += ',';
      appendNumber(out, row.command.i2);
    }
    out += '\n';
  }
  return out;
}

std::vector<SensorLogRow> parseSensorLog(std::string_view text, const std::string& source) {
  std::vector<SensorLogRow> rows;
  std::string_view header;
  bool with_commands = false;
  bool checked = false;
  forEachRow(text, source, header, [&](std::size_t line, const std::vector<std::string_view>& f) {
    if (!checked) {
      checked = true;
      with_commands = header.size() == kSensorHeader.size() + kSensorCommandColumns.size() &&
                      header.substr(0, kSensorHeader.size()) == kSensorHeader &&
                      header.substr(kSensorHeader.size()) == kSensorCommandColumns;
      if (header != kSensorHeader && !with_commands) {
        refuse(source, line - 1,
               "header '" + std::string(header) + "', expected '" + std::string(kSensorHeader) +
                   "' (optionally with ,i1,i2)");
      }
    }
    const std::size_t columns = with_commands ? 11 : 9;
    if (f.size() != columns) {
      refuse(source, line,
             std::to_string(f.size()) + " columns, expected " + std::to_string(columns));
    }
    SensorLogRow row;
    if (!parseUnsigned(f[0], row.seq)) {
      refuse(source, line, "column seq: '" + std::string(f[0]) + "' is not an unsigned integer");
    }
    static const char* const kNames[] = {"t", "x", "z", "phi", "q1", "q2", "q3"};
    double* values[] = {&row.reading.t,  &row.reading.x,  &row.reading.z, &row.reading.phi,
                        &row.reading.q1, &row.reading.q2, &row.reading.q3};
    for (std::size_t i = 0; i < 7; ++i) {
      if (!common::parseExact(f[i + 1], *values[i])) {
        refuse(source, line,
               std::string("column ") + kNames[i] + ": '" + std::string(f[i + 1]) +
                   "' is not a number");
      }
    }
    if (f[8] != "0" && f[8] != "1") {
      refuse(source, line, "column foot_switch: '" + std::string(f[8]) + "', expected 0 or 1");
    }
    row.reading.foot_switch = f[8] == "1";
    if (with_commands) {
      row.has_command = true;
      if (!common::parseExact(f[9], row.command.i1) || !common::parseExact(f[10], row.command.i2)) {
        refuse(source, line, "columns i1, i2: not numbers");
      }
    }
    rows.push_back(row);
  });
  return rows;
}

std::vector<SensorLogRow> readSensorLog(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw StreamLogError(path + ": cannot open the sensor log");
  std::ostringstream text;
  text << file.rdbuf();
  return parseSensorLog(text.str(), path);
}

std::string commandLogCsv(const std::vector<CommandFrame>& commands) {
  std::string out = std::string(kCommandHeader) + "\n";
  for (const CommandFrame& c : commands) {
    out += std::to_string(c.seq);
    out += ',';
    appendNumber(out, c.t);
    out += ',';
    out += toString(c.status);
    out += ',';
    out += c.phase <= static_cast<std::uint8_t>(controller::Phase::kFallen)
               ? toString(static_cast<controller::Phase>(c.phase))
               : "unknown";
    out += ',';
    out += toString(static_cast<SafetyEvent>(c.event));
    out += ',';
    appendNumber(out, c.command.i1);
    out += ',';
    appendNumber(out, c.command.i2);
    out += '\n';
  }
  return out;
}

std::vector<CommandFrame> parseCommandLog(std::string_view text, const std::string& source) {
  std::vector<CommandFrame> commands;
  std::string_view header;
  bool checked = false;
  forEachRow(text, source, header, [&](std::size_t line, const std::vector<std::string_view>& f) {
    if (!checked) {
      checked = true;
      if (header != kCommandHeader) {
        refuse(
            source, line - 1,
            "header '" + std::string(header) + "', expected '" + std::string(kCommandHeader) + "'");
      }
    }
    if (f.size() != 7) refuse(source, line, std::to_string(f.size()) + " columns, expected 7");
    CommandFrame c;
    if (!parseUnsigned(f[0], c.seq)) refuse(source, line, "column seq: not an unsigned integer");
    if (!common::parseExact(f[1], c.t)) refuse(source, line, "column t: not a number");
    bool status_known = false;
    for (const CommandStatus s : {CommandStatus::kOk, CommandStatus::kHeld, CommandStatus::kSafe}) {
      if (f[2] == toString(s)) {
        c.status = s;
        status_known = true;
      }
    }
    if (!status_known) refuse(source, line, "column status: '" + std::string(f[2]) + "'");
    bool phase_known = false;
    for (int p = 0; p <= static_cast<int>(controller::Phase::kFallen); ++p) {
      if (f[3] == toString(static_cast<controller::Phase>(p))) {
        c.phase = static_cast<std::uint8_t>(p);
        phase_known = true;
      }
    }
    if (!phase_known) refuse(source, line, "column phase: '" + std::string(f[3]) + "'");
    bool event_known = false;
    for (int e = 0; e <= static_cast<int>(kLastSafetyEvent); ++e) {
      if (f[4] == toString(static_cast<SafetyEvent>(e))) {
        c.event = static_cast<std::uint8_t>(e);
        event_known = true;
      }
    }
    if (!event_known) refuse(source, line, "column event: '" + std::string(f[4]) + "'");
    if (!common::parseExact(f[5], c.command.i1) || !common::parseExact(f[6], c.command.i2)) {
      refuse(source, line, "columns i1, i2: not numbers");
    }
    commands.push_back(c);
  });
  return commands;
}

}  // namespace hoptune::robot
