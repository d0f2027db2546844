#pragma once
/// @file
/// Splits a run into hops, online, from the recorded samples (paper Fig. 5:
/// touchdown, bottom, lift-off, apex). A hop runs from one touchdown to the
/// next. Event times are resolved to the output interval; the Poincaré
/// analysis locates its section crossings with Simbody's event handling
/// instead.

#include <limits>
#include <vector>

#include "sim/kenken_model.h"

namespace hoptune::sim {

/// One hop, touchdown k to touchdown k + 1.
struct HopRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double touchdown = kNaN;   ///< [s]
  double bottom = kNaN;      ///< Lowest hip height in stance [s].
  double lift_off = kNaN;    ///< [s]
  double apex = kNaN;        ///< Highest hip height in the following flight [s].
  double next_touchdown = kNaN;  ///< [s]
  double apex_height = kNaN;     ///< Hip height at apex [m].
  double bottom_height = kNaN;   ///< Hip height at bottom [m].
  double forward_speed = kNaN;   ///< Hip travel / hop period [m/s].
  double pitch_min = kNaN, pitch_max = kNaN;  ///< Over the hop [rad].
  double supply_energy = kNaN;   ///< Hydraulic supply energy, both actuators [J].
  double period() const { return next_touchdown - touchdown; }
  double stance_time() const { return lift_off - touchdown; }
};

class HopDetector {
 public:
  /// A contact change counts once the foot switch has kept its new value
  /// for `debounce` seconds; the event is dated at the first sample of the
  /// change. This keeps the toe's impact bounces (real on the robot too)
  /// from splitting a stance into several hops.
  explicit HopDetector(double debounce = 0.01) : debounce_(debounce) {}

  /// Feed samples in time order.
  void add(const Sample& s);
  /// Completed hops.
  const std::vector<HopRecord>& hops() const { return hops_; }
  /// Touchdowns seen so far (the first one opens hop 0).
  int touchdowns() const { return touchdowns_; }

 private:
  std::vector<HopRecord> hops_;
  HopRecord open_;
  double debounce_;
  bool have_open_ = false;
  bool pending_ = false;      // raw switch differs from the debounced one
  std::vector<Sample> held_;  // samples since the pending change began

  void confirmChange();
  void track(const Sample& s);  // bottom, apex and pitch range of the open hop
  bool in_stance_ = false;
  bool first_ = true;
  int touchdowns_ = 0;
  double open_x_ = 0, open_energy_ = 0;
};

}  // namespace hoptune::sim
