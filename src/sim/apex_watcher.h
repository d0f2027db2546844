#pragma once
/// @file
/// The flight apex as a Poincaré section: the hip's vertical velocity ż
/// falls through zero while the toe is off the ground. Simbody's event
/// handling localizes each crossing to a short time window, independent of
/// the output grid. A crossing during stance (the hip also has ż = 0 at the
/// bottom of the stance) is not an apex and is ignored.

#include <Simbody.h>

#include <vector>

namespace hoptune::sim {

class KenkenModel;

class ApexWatcher : public SimTK::TriggeredEventHandler {
 public:
  /// `window`: localization window of the crossing [s].
  ApexWatcher(const KenkenModel& model, double window = 1e-8);

  SimTK::Real getValue(const SimTK::State& state) const override;
  void handleEvent(SimTK::State& state, SimTK::Real accuracy,
                   bool& should_terminate) const override;

  /// Stop the run at the `count`-th apex (0: never stop), counting only
  /// apexes at or after `earliest` [s] (a run that starts on the section
  /// must not stop at its own starting point).
  void stopAfter(int count, double earliest = -1e300) const {
    stop_after_ = count;
    earliest_ = earliest;
    seen_ = 0;
  }
  void reset() const {
    times_.clear();
    stop_after_ = 0;
    seen_ = 0;
    stopped_ = false;
  }
  /// Times of the apexes accepted since reset() [s].
  const std::vector<double>& times() const { return times_; }
  /// True if the last run ended because the requested apex was reached.
  bool stopped() const { return stopped_; }

 private:
  const KenkenModel& model_;
  // The watcher belongs to one System, which belongs to one thread.
  mutable std::vector<double> times_;
  mutable int stop_after_ = 0;
  mutable int seen_ = 0;
  mutable double earliest_ = -1e300;
  mutable bool stopped_ = false;
};

}  // namespace hoptune::sim
