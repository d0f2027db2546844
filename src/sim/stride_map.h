#pragma once
/// @file
/// Kenken's stride map on the flight-apex section, the system that the
/// Poincaré analysis of src/optimize linearizes.
///
/// The section is the controller sample that follows the flight apex: the
/// apex (ż falls through 0 with the toe off the ground, apex_watcher.h) is
/// localized by event handling, the plant is integrated on to the next
/// 0.5 ms sample, and that sample is taken. A point on it is a flat vector
/// of named coordinates:
///  - every continuous plant state except the horizontal position x (the
///    dynamics do not depend on it): φ, z, q1–q3, their rates, and each
///    actuator's spool, spool rate and chamber pressures (scaled states);
///  - the held valve currents, which the controller wrote at that sample;
///  - the controller's memory that survives to the next stride: time since
///    lift-off, θ_lo, r_lo, θ_f, T_s, the rate estimator's filtered rates and
///    its stored positions (as offsets from the plant's positions, zero at a
///    sample instant).
///
/// Why a sample instant and not the apex itself: the controller samples on
/// a fixed 0.5 ms clock, so the future of a state at the apex depends on the
/// time since the last sample (the clock phase), and an apex-to-apex stride
/// generally ends at another clock phase than it started. A fixed point of
/// an apex map that holds the phase fixed is then not a periodic orbit, and
/// Newton's residual cannot fall below the change of phase-dependent
/// coordinates (measured: 0.5 in the scaled norm on a gait whose hop speeds
/// repeat to 0.005 m/s). At a sample instant the phase is 0 by construction,
/// the map is the stride map of the sampled system, and its fixed point is a
/// periodic orbit of that system (its period a whole number of samples).
/// SectionPoint::clock_phase is kept for the record (0 on this section).
/// The map is only piecewise smooth in the state: the sample that follows
/// the apex, or at which an event fires, can change by one. That is why the
/// analysis checks its Jacobian at two step sizes and confirms predicted
/// decay by direct simulation (shared/DEPENDENCIES.md).
///
/// apply() builds its own Simbody system for every call, so it is const and
/// safe to call from several threads at once.

#include <string>
#include <vector>

#include "controller/fsm_controller.h"
#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::sim {

/// One point on the section, with its clock phase.
struct SectionPoint {
  std::vector<double> x;    ///< Coordinates, named by KenkenStrideMap::names().
  double clock_phase = 0;   ///< Time since the last controller sample [s].
  double time = 0;          ///< Absolute time of the crossing in its run [s].
  double x_position = 0;    ///< Hip x at the crossing [m] (not part of x).
};

/// Result of one stride.
struct StrideResult {
  bool ok = false;
  std::string reason;        ///< Why not, if !ok.
  SectionPoint next;
  double period = 0;         ///< Apex-to-apex time [s].
  double distance = 0;       ///< Hip travel over the stride [m].
};

class KenkenStrideMap {
 public:
  /// `accuracy`: integrator accuracy of the map (analysis grade ~1e-9).
  KenkenStrideMap(const ModelParams& model, const controller::FsmParams& params,
                  double accuracy = 1e-9);

  static const std::vector<std::string>& names();
  int dimension() const { return static_cast<int>(names().size()); }
  /// Typical magnitudes for finite-difference steps and error norms.
  std::vector<double> scales() const;

  /// Simulates from `initial` to its `apexes`-th flight apex and returns that
  /// section point. `ok` false (with the reason) if it falls first.
  StrideResult converge(const InitialCondition& initial, int apexes) const;
  /// One stride: from `start` to the section after the next flight apex.
  /// Never throws.
  StrideResult apply(const SectionPoint& start, double max_time = 2.0) const;
  /// Ends a stride: `run` stopped at a localized flight apex; integrates on
  /// to the controller's next sample, takes it, and packs that point
  /// (clock phase 0). `start_time`, `start_x`: the stride's start in the run.
  StrideResult finishAtSample(KenkenModel& model, FsmSource& source, const RunResult& run,
                              double start_time, double start_x) const;

  /// Packs a state at a crossing, with the controller state, into a point.
  SectionPoint pack(const KenkenModel& model, const SimTK::State& s,
                    const controller::FsmState& fsm, double last_sample_time) const;
  /// Builds a plant state (time = clock phase, x = 0) and controller state.
  void unpack(const KenkenModel& model, const SectionPoint& p, SimTK::State& s,
              controller::FsmState& fsm) const;

  const ModelParams& model() const { return model_; }
  const controller::FsmParams& params() const { return params_; }

 private:
  ModelParams model_;
  controller::FsmParams params_;
  double accuracy_;
};

}  // namespace hoptune::sim
