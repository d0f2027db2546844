#include "sim/hop_detector.h"

#include <algorithm>
#include <cmath>

namespace hoptune::sim {

void HopDetector::add(const Sample& s) {
  if (first_) {
    first_ = false;
    in_stance_ = s.foot_switch;
    return;
  }
  // Debounce the foot switch. Samples of a pending change are held back, and
  // counted in the new phase if the change is confirmed, in the old one if
  // the switch returns (a bounce).
  if (!pending_) {
    if (s.foot_switch == in_stance_) {
      track(s);
      return;
    }
    pending_ = true;
    held_.assign(1, s);
  } else {
    held_.push_back(s);
  }
  if (s.foot_switch == in_stance_) {  // bounce: the change did not persist
    pending_ = false;
    for (const Sample& h : held_) track(h);
    held_.clear();
    return;
  }
  if (s.t - held_.front().t >= debounce_ - 1e-12) confirmChange();
}

void HopDetector::confirmChange() {
  pending_ = false;
  const Sample e = held_.front();
  const double energy = e.hip_supply_energy + e.knee_supply_energy;
  if (e.foot_switch) {  // touchdown
    ++touchdowns_;
    if (have_open_) {
      open_.next_touchdown = e.t;
      open_.forward_speed = (e.q.x - open_x_) / open_.period();
      open_.supply_energy = energy - open_energy_;
      hops_.push_back(open_);
    }
    open_ = HopRecord{};
    have_open_ = true;
    open_.touchdown = e.t;
    open_.pitch_min = open_.pitch_max = e.q.phi;
    open_x_ = e.q.x;
    open_energy_ = energy;
    open_.bottom = e.t;
    open_.bottom_height = e.q.z;
  } else if (have_open_) {  // lift-off
    open_.lift_off = e.t;
    open_.apex = e.t;
    open_.apex_height = e.q.z;
  }
  in_stance_ = e.foot_switch;
  for (const Sample& h : held_) track(h);
  held_.clear();
}

void HopDetector::track(const Sample& s) {
  if (!have_open_) return;
  open_.pitch_min = std::min(open_.pitch_min, s.q.phi);
  open_.pitch_max = std::max(open_.pitch_max, s.q.phi);
  if (in_stance_ && s.q.z < open_.bottom_height) {
    open_.bottom = s.t;
    open_.bottom_height = s.q.z;
  } else if (!in_stance_ && std::isfinite(open_.lift_off) && s.q.z > open_.apex_height) {
    open_.apex = s.t;
    open_.apex_height = s.q.z;
  }
}

}  // namespace hoptune::sim
