#include "sim/input_schedule.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hoptune::sim {

double ChannelSchedule::at(double t) const {
  switch (kind) {
    case Kind::kZero: return 0.0;
    case Kind::kConstant: return value;
    case Kind::kStep: return t < step_time ? before : value;
    case Kind::kSine: return offset + amplitude * std::sin(2.0 * M_PI * frequency * t);
  }
  return 0.0;
}

OpenLoopSchedule OpenLoopSchedule::fromCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the current schedule");
  OpenLoopSchedule s;
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      std::string h = line;
      h.erase(std::remove_if(h.begin(), h.end(), ::isspace), h.end());
      if (h != "t,i1,i2")
        throw std::runtime_error(path + ":" + std::to_string(line_no) +
                                 ": header must be 't,i1,i2', found '" + line + "'");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != 3)
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected 3 columns, found " +
                               std::to_string(cells.size()));
    double v[3];
    for (int c = 0; c < 3; ++c) {
      std::string text = cells[c];
      text.erase(std::remove_if(text.begin(), text.end(), ::isspace), text.end());
      size_t used = 0;
      bool parsed = !text.empty();
      if (parsed) {
        try {
          v[c] = std::stod(text, &used);
        } catch (const std::exception&) {
          parsed = false;
        }
      }
      if (!parsed || used != text.size())
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column " +
                                 std::to_string(c + 1) + " '" + cells[c] + "' is not a number");
      if (!std::isfinite(v[c]))
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": non-finite value");
    }
    if (!s.t_.empty() && v[0] <= s.t_.back())
      throw std::runtime_error(path + ":" + std::to_string(line_no) +
                               ": times must increase strictly");
    s.t_.push_back(v[0]);
    s.i1_.push_back(v[1]);
    s.i2_.push_back(v[2]);
  }
  if (s.t_.empty()) throw std::runtime_error(path + ": no rows in the current schedule");
  return s;
}

controller::CurrentCommand OpenLoopSchedule::at(double t) const {
  if (t_.empty()) return {hip_.at(t), knee_.at(t)};
  if (t <= t_.front()) return {i1_.front(), i2_.front()};
  if (t >= t_.back()) return {i1_.back(), i2_.back()};
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const size_t k = static_cast<size_t>(it - t_.begin());
  const double a = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
  return {i1_[k - 1] + a * (i1_[k] - i1_[k - 1]), i2_[k - 1] + a * (i2_[k] - i2_[k - 1])};
}

}  // namespace hoptune::sim
