#include "sim/hop_detector.h"

#include <algorithm>

namespace hoptune::sim {

void HopDetector::add(const Sample& s) {
  const double energy = s.hip_supply_energy + s.knee_supply_energy;
  if (first_) {
    first_ = false;
    in_stance_ = s.foot_switch;
    return;
  }
  if (s.foot_switch && !in_stance_) {  // touchdown
    ++touchdowns_;
    if (have_open_) {
      open_.next_touchdown = s.t;
      open_.forward_speed = (s.q.x - open_x_) / open_.period();
      open_.supply_energy = energy - open_energy_;
      hops_.push_back(open_);
    }
    open_ = HopRecord{};
    have_open_ = true;
    open_.touchdown = s.t;
    open_.pitch_min = open_.pitch_max = s.q.phi;
    open_x_ = s.q.x;
    open_energy_ = energy;
    open_.bottom = s.t;
    open_.bottom_height = s.q.z;
  } else if (!s.foot_switch && in_stance_ && have_open_) {  // lift-off
    open_.lift_off = s.t;
    open_.apex = s.t;
    open_.apex_height = s.q.z;
  }
  in_stance_ = s.foot_switch;
  if (!have_open_) return;
  open_.pitch_min = std::min(open_.pitch_min, s.q.phi);
  open_.pitch_max = std::max(open_.pitch_max, s.q.phi);
  if (in_stance_ && s.q.z < open_.bottom_height) {
    open_.bottom = s.t;
    open_.bottom_height = s.q.z;
  } else if (!in_stance_ && s.q.z > open_.apex_height) {
    open_.apex = s.t;
    open_.apex_height = s.q.z;
  }
}

}  // namespace hoptune::sim
