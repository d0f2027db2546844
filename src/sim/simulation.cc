#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "sim/apex_watcher.h"
#include "controller/fsm_controller.h"
#include "sim/control_sampler.h"
#include "sim/disturbance.h"
#include "sim/sampled_integrator.h"

namespace hoptune::sim {

const char* toString(EndReason r) {
  switch (r) {
    case EndReason::kCompleted: return "completed";
    case EndReason::kSection: return "section";
    case EndReason::kFell: return "fell";
    case EndReason::kNonFinite: return "non_finite";
    case EndReason::kIntegratorFailure: return "integrator_failure";
    case EndReason::kControllerError: return "controller_error";
  }
  return "unknown";
}

namespace {

/// The largest |start time| and duration a run accepts [s]: far beyond any
/// experiment, and small enough that the 0.5 ms sample clock stays exact.
constexpr double kMaxStartTime = 1e6;

bool finiteState(const SimTK::State& s) {
  for (const auto* v : {&s.getQ(), &s.getU(), &s.getZ()})
    for (int i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i])) return false;
  return true;
}

}  // namespace

RunResult runSimulation(KenkenModel& model, InputSource* source, const RunOptions& options) {
  RunResult result;
  SimTK::State state;
  try {
    state = model.initialState(options.initial);
  } catch (const std::exception& e) {
    result.summary.duration_requested = options.duration;
    result.summary.end = EndReason::kIntegratorFailure;
    result.summary.detail = std::string("initial state: ") + e.what();
    return result;
  }
  return runSimulationFrom(model, source, state, options);
}

namespace {

/// The one interface the run loop needs from either scheme.
class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void initialize(const SimTK::State& s) = 0;
  /// Advances to t; false when the run must end here (a requested section,
  /// a stop by a handler, or a failure; failure() tells which).
  virtual bool stepTo(double t) = 0;
  virtual const SimTK::State& state() const = 0;
  virtual std::string failure() const = 0;
  virtual long steps() const = 0;
  virtual long attempts() const = 0;
  virtual long evaluations() const = 0;
};

/// Simbody's Runge–Kutta–Merson through its TimeStepper: the controller
/// sample and the apex are Simbody events (the reference scheme).
class RkmStepper final : public Stepper {
 public:
  RkmStepper(KenkenModel& model, double accuracy)
      : integ_(model.multibodySystem()), stepper_(model.multibodySystem(), integ_) {
    integ_.setAccuracy(accuracy);
  }
  void initialize(const SimTK::State& s) override { stepper_.initialize(s); }
  bool stepTo(double t) override {
    stepper_.stepTo(t);
    return !(integ_.isSimulationOver() && integ_.getTime() < t - 1e-12);
  }
  const SimTK::State& state() const override { return stepper_.getState(); }
  std::string failure() const override {
    if (!integ_.isSimulationOver()) return "";
    if (integ_.getTerminationReason() == SimTK::Integrator::EventHandlerRequestedTermination)
      return "";
    return std::string("integrator stopped: ") +
           SimTK::Integrator::getTerminationReasonString(integ_.getTerminationReason());
  }
  long steps() const override { return integ_.getNumStepsTaken(); }
  long attempts() const override { return integ_.getNumStepsAttempted(); }
  long evaluations() const override { return integ_.getNumRealizations(); }

 private:
  SimTK::RungeKuttaMersonIntegrator integ_;
  SimTK::TimeStepper stepper_;
};

/// The project's sample-to-sample embedded Runge–Kutta (sim/sampled_integrator.h).
class SampledStepper final : public Stepper {
 public:
  SampledStepper(KenkenModel& model, double accuracy)
      : integ_(model.multibodySystem(), accuracy, model.params().simulation.control_period) {
    const ControlSampler& sampler = model.sampler();
    const PushSampler& pushes = model.pushSampler();
    integ_.setSampleHandler([&sampler, &pushes](SimTK::State& s) {
      sampler.sampleNow(s);
      pushes.sampleNow(s);
      return sampler.error().empty();
    });
    integ_.setDiscreteCopier([&model](const SimTK::State& from, SimTK::State& to) {
      model.hip().setCurrent(to, model.hip().current(from));
      model.knee().setCurrent(to, model.knee().current(from));
      const SimTK::Vec2 push = model.push().force(from);
      if (push != model.push().force(to)) model.push().setForce(to, push);
    });
    const ApexWatcher& apex = model.apex();
    integ_.setSection([&apex](const SimTK::State& s) { return apex.getValue(s); },
                      [&apex](SimTK::State& s) {
                        bool stop = false;
                        apex.handleEvent(s, 0, stop);
                        return stop;
                      });
  }
  void initialize(const SimTK::State& s) override { integ_.initialize(s); }
  bool stepTo(double t) override {
    status_ = integ_.stepTo(t);
    return status_ == SampledIntegrator::Status::kReached;
  }
  const SimTK::State& state() const override { return integ_.state(); }
  std::string failure() const override {
    return status_ == SampledIntegrator::Status::kFailed
               ? "integrator stopped: " + integ_.failure()
               : std::string();
  }
  long steps() const override { return integ_.steps(); }
  long attempts() const override { return integ_.attempts(); }
  long evaluations() const override { return integ_.evaluations(); }

 private:
  SampledIntegrator integ_;
  SampledIntegrator::Status status_ = SampledIntegrator::Status::kReached;
};

/// The scheme simulation.integrator names, at `accuracy`.
std::unique_ptr<Stepper> makeStepper(KenkenModel& model, double accuracy) {
  if (model.params().simulation.integrator == IntegratorScheme::kSampled)
    return std::make_unique<SampledStepper>(model, accuracy);
  return std::make_unique<RkmStepper>(model, accuracy);
}

/// Why no integrator can honour these settings (a start time of 1e300 s
/// from a state file, a NaN duration, an accuracy out of range), or "".
std::string refusedSettings(double start_time, double duration, double accuracy) {
  if (!std::isfinite(start_time) || std::abs(start_time) > kMaxStartTime)
    return "start time " + std::to_string(start_time) + " s is outside [-1e6, 1e6] s";
  if (!(duration > 0) || !std::isfinite(duration) || duration > kMaxStartTime)
    return "duration " + std::to_string(duration) + " s is outside (0, 1e6] s";
  if (!(accuracy > 0 && accuracy <= 0.1))
    return "accuracy " + std::to_string(accuracy) + " is outside (0, 0.1]";
  return "";
}

/// How a run ends, and why in words.
struct RunEnd {
  EndReason reason;
  std::string detail;
};

/// The end of the run at `s`, checked before `s` is recorded: the
/// controller failed, or the state is not finite.
std::optional<RunEnd> brokenState(const ControlSampler& sampler, const SimTK::State& s) {
  if (!sampler.error().empty()) return RunEnd{EndReason::kControllerError, sampler.error()};
  if (!finiteState(s))
    return RunEnd{EndReason::kNonFinite, "non-finite state at t = " + std::to_string(s.getTime())};
  return std::nullopt;
}

/// The end of the run at the stepper's state, checked after it is
/// recorded, in this order: the requested apex, an integrator that stopped
/// before t_end (`reached` false), the controller's safe state (with
/// options.stop_on_controller_fall), a fall (with options.stop_on_fall).
std::optional<RunEnd> stopAt(KenkenModel& model, const InputSource* source, const Stepper& stepper,
                             bool reached, double t_end, const RunOptions& options) {
  const SimTK::State& s = stepper.state();
  if (model.apex().stopped()) return RunEnd{EndReason::kSection, ""};
  if (!reached && s.getTime() < t_end - 1e-12) {
    const std::string why = stepper.failure();
    return RunEnd{EndReason::kIntegratorFailure,
                  why.empty() ? "integrator stopped at t = " + std::to_string(s.getTime()) : why};
  }
  if (options.stop_on_controller_fall && source &&
      source->phase() == static_cast<int>(controller::Phase::kFallen))
    return RunEnd{EndReason::kFell,
                  "controller entered its safe state (FALLEN) at t = " + std::to_string(s.getTime())};
  if (options.stop_on_fall) {
    model.multibodySystem().realize(s, SimTK::Stage::Position);
    if (auto why = model.fallReason(s))
      return RunEnd{EndReason::kFell, *why + " at t = " + std::to_string(s.getTime())};
  }
  return std::nullopt;
}

/// Integrates from `state` until t0 + options.duration or an end (see
/// brokenState and stopAt), recording every output interval into `result`
/// and `hops`; an exception ends the run as an integrator failure. Returns
/// whether the stepper was initialized.
bool integrate(KenkenModel& model, InputSource* source, SimTK::State& state,
               const RunOptions& options, Stepper& stepper, HopDetector& hops, RunResult& result) {
  ControlSampler& sampler = model.sampler();
  const double output_interval = model.params().simulation.output_interval;
  const double t0 = state.getTime();
  const double t_end = t0 + options.duration;
  auto finish = [&](const RunEnd& end) {
    result.summary.end = end.reason;
    result.summary.detail = end.detail;
  };
  bool started = false;
  try {
    // The first sample at t0; the sampler takes the later ones.
    if (options.sample_at_start) {
      sampler.sampleNow(state);
      model.pushSampler().sampleNow(state);
    } else {
      sampler.markSampled(options.last_sample_time);
      model.pushSampler().markSampled(options.last_sample_time);
    }
    stepper.initialize(state);
    started = true;
    auto record = [&](const SimTK::State& s) {
      const Sample smp = options.record ? model.sample(s) : model.hopSample(s);
      hops.add(smp);
      if (options.record) result.samples.push_back(smp);
    };
    record(stepper.state());
    double next_progress = t0 + 0.1;
    long k = 0;
    while (true) {
      const double t_next = std::min(t_end, t0 + (++k) * output_interval);
      const bool reached = stepper.stepTo(t_next);
      const SimTK::State& s = stepper.state();
      if (const auto end = brokenState(sampler, s)) {
        finish(*end);
        break;
      }
      record(s);
      if (const auto end = stopAt(model, source, stepper, reached, t_end, options)) {
        finish(*end);
        break;
      }
      if (options.progress && s.getTime() >= next_progress) {
        options.progress(s.getTime());
        next_progress += 0.1;
      }
      if (s.getTime() >= t_end - 1e-12) break;
    }
  } catch (const std::exception& e) {
    finish({EndReason::kIntegratorFailure, e.what()});
  }
  return started;
}

}  // namespace

RunResult runSimulationFrom(KenkenModel& model, InputSource* source, SimTK::State state,
                            const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  RunResult result;
  RunSummary& sum = result.summary;
  sum.duration_requested = options.duration;

  const auto& sp = model.params().simulation;
  ControlSampler& sampler = model.sampler();
  sampler.setSource(source);
  sampler.reset();
  model.apex().reset();
  model.apex().stopAfter(options.stop_at_apex, state.getTime() + options.apex_after);
  // The run's disturbances: its ground, and its pushes from a zero force.
  std::vector<GroundStep> ground;
  for (const Disturbance& d : options.disturbances)
    if (d.kind == Disturbance::Kind::kGroundStep) ground.push_back(d.ground_step);
  model.contact().setGround(std::move(ground));
  model.pushSampler().reset(options.disturbances);
  if (model.push().force(state) != SimTK::Vec2(0, 0)) model.push().setForce(state, SimTK::Vec2(0, 0));

  // Settings no integrator can honour end the run at once, with the reason,
  // instead of hanging or overflowing the sample clock.
  const double accuracy = options.accuracy > 0 ? options.accuracy : sp.accuracy;
  const std::string refused = refusedSettings(state.getTime(), options.duration, accuracy);
  if (!refused.empty()) {
    sum.end = EndReason::kIntegratorFailure;
    sum.detail = "refused before integrating: " + refused;
    result.final_state = state;
    sampler.setSource(nullptr);
    return result;
  }
  const std::unique_ptr<Stepper> stepper = makeStepper(model, accuracy);
  HopDetector hops;
  const double t0 = state.getTime();
  if (integrate(model, source, state, options, *stepper, hops, result)) {
    result.final_state = stepper->state();
    sum.duration_simulated = result.final_state.getTime() - t0;
  } else {
    result.final_state = state;  // the integrator never started
  }
  sum.steps = stepper->steps();
  sum.step_attempts = stepper->attempts();
  sum.realizations = stepper->evaluations();
  sum.scheme = toString(sp.integrator);
  sum.hops = hops.hops();
  sum.apex_times = model.apex().times();
  model.pushSampler().finish(result.final_state.getTime());
  sum.disturbances = model.pushSampler().records();
  sum.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  sum.realtime_factor = sum.wall_time > 0 ? sum.duration_simulated / sum.wall_time : 0;
  sampler.setSource(nullptr);
  return result;
}

}  // namespace hoptune::sim
