#pragma once
/// @file
/// An explicit embedded Runge–Kutta integrator for a Simbody System that is
/// driven by a sampled (zero-order-hold) controller.
///
/// Why a project integrator: Simbody's TimeStepper treats every controller
/// sample as an event that ends a step, and its step-size controller does
/// not grow a step that was clipped to such a time (`hWasArtificiallyLimited`
/// in SimTKmath's AbstractIntegratorRep.cpp). Removing the 0.5 ms sample
/// boundaries alone saved 15 % of the steps of a hopping run (issue 16).
/// This integrator instead
///  - steps from sample to sample and clips a step to the next sample time
///    without letting the clip shrink the step it proposes next;
///  - evaluates the derivative once after each sample (the held inputs
///    change there, so the derivative from the end of the step is stale);
///  - localizes one section crossing (a witness function falling through
///    zero, the flight apex for Kenken) on the step's cubic Hermite dense
///    output and then re-steps exactly to the crossing, so the state there is
///    an integrator state, not an interpolated one.
///
/// Derivatives come from Simbody's own realization (Stage::Acceleration),
/// so the model is the one the reference integrator sees. The error norm is
/// Simbody's: the weighted RMS of each of q, u and z with the weight
/// min(unit weight, 1/|y_i|) taken at the start of the step, the largest of
/// the three compared with the accuracy. The q weights are the u weights,
/// which is exact when q̇ = u (every mobilizer of Kenken: planar and pins);
/// the constructor refuses a system where nq ≠ nu.
///
/// Tableaus: Kutta–Merson 4(3) (Hairer, Nørsett & Wanner, Solving ODEs I,
/// 2nd ed., table 4.1; the pair of Simbody's RungeKuttaMersonIntegrator,
/// five evaluations per attempt and one at the end of a kept step) for
/// accuracy ≥ 2e-6, and Dormand–Prince 5(4) (Dormand & Prince 1980,
/// J. Comput. Appl. Math. 6(1), first-same-as-last) below it. Measured on
/// the 1.0 m/s gait at accuracy 1e-4, Bogacki–Shampine 3(2) took 30 % more
/// steps and missed the 1° pitch contract; Dormand–Prince took 50 % more
/// evaluations. Step-size control is the usual h' = 0.9 h (acc/err)^(1/p),
/// between 0.1 h and 5 h.

#include <Simbody.h>

#include <functional>
#include <string>
#include <vector>

namespace hoptune::sim {

class SampledIntegrator {
 public:
  /// `sample_period` > 0: the controller's sample grid is every multiple of
  /// it in absolute time. `accuracy` in (0, 0.1].
  SampledIntegrator(const SimTK::System& system, double accuracy, double sample_period);

  /// Called at every sample time with the state there; it may change
  /// discrete variables (the held inputs). Returns false to stop the run.
  void setSampleHandler(std::function<bool(SimTK::State&)> handler) { on_sample_ = std::move(handler); }
  /// The section: `witness(state)` (state realized to Stage::Velocity) falls
  /// through zero. At each localized crossing `on_crossing(state)` is called
  /// and returns true to stop the run there.
  void setSection(std::function<double(const SimTK::State&)> witness,
                  std::function<bool(SimTK::State&)> on_crossing) {
    witness_ = std::move(witness);
    on_crossing_ = std::move(on_crossing);
  }

  /// How a handler's change of discrete variables (the held inputs) reaches
  /// the integrator's work states. The default copies the whole State,
  /// which is general but costs more than a dynamics evaluation; a model
  /// that knows its discrete variables passes a copier of just those.
  void setDiscreteCopier(std::function<void(const SimTK::State& from, SimTK::State& to)> copier) {
    copy_discrete_ = std::move(copier);
  }

  /// Starts from `state`. A sample exactly at its time is not taken here
  /// (the caller decides whether the start is sampled); the first sample
  /// is the next grid time after it.
  void initialize(const SimTK::State& state);

  enum class Status { kReached, kStopped, kFailed };
  /// Advances to `t_target` (or to a stop, or to a failure).
  Status stepTo(double t_target);

  const SimTK::State& state() const { return state_; }
  double time() const { return state_.getTime(); }
  /// Why the last stepTo() failed.
  const std::string& failure() const { return failure_; }

  long steps() const { return steps_; }
  long attempts() const { return attempts_; }
  /// Derivative evaluations (realizations through Stage::Acceleration).
  long evaluations() const { return evaluations_; }
  /// Accepted step sizes, when recording is switched on (for diagnostics).
  void recordSteps(bool on) { record_steps_ = on; }
  const std::vector<double>& stepSizes() const { return step_sizes_; }
  /// "rkm43" or "dp54".
  const char* tableau() const;

  /// An explicit Butcher tableau with an embedded pair.
  struct Tableau;

 private:
  void evaluate(double t, const SimTK::Vector& y, SimTK::Vector& ydot);
  /// One attempted step of size h from the current state, ending at
  /// `t_end` (= t + h, or the exact boundary time): fills y_new_, f_new_
  /// and cand_ and returns the error norm.
  double attempt(double h, double t_end, bool always_end = false);
  double errorNorm(const SimTK::Vector& err) const;
  /// err_ from the stages k_ of a step of size h, and its norm (infinite
  /// if the new solution or the estimate is not finite).
  double estimateError(double h);
  /// The candidate (realized by attempt()) becomes the current state.
  void accept(double t_new);
  void computeScales();
  double nextSampleTime() const;
  /// After a handler changed the state: realize it again (counted only if a
  /// stage was invalidated), refresh f_, and copy its discrete variables
  /// into the work states. Returns whether anything had changed.
  bool refreshAfterHandler();

  const SimTK::System& system_;
  double accuracy_;
  double period_;
  const Tableau* tableau_;
  SimTK::State state_;  // the current accepted state, realized to Acceleration
  SimTK::State stage_;  // inner stages and dense-output witness values
  SimTK::State cand_;   // the candidate end of step (the last stage)
  SimTK::Vector y_, f_, y_new_, f_new_, err_, stage_y_;
  std::vector<SimTK::Vector> k_;
  SimTK::Vector u_scale_, z_scale_;
  int nq_ = 0, nu_ = 0, nz_ = 0;
  double h_ = 0;           // proposed step size, not shrunk by clipping
  long next_sample_ = 0;   // index of the next sample on the grid
  bool witness_armed_ = true;  // false until the witness is positive again
  std::function<bool(SimTK::State&)> on_sample_;
  std::function<double(const SimTK::State&)> witness_;
  std::function<bool(SimTK::State&)> on_crossing_;
  std::function<void(const SimTK::State&, SimTK::State&)> copy_discrete_;
  std::string failure_;
  long steps_ = 0, attempts_ = 0, evaluations_ = 0;
  bool record_steps_ = false;
  std::vector<double> step_sizes_;
};

}  // namespace hoptune::sim
