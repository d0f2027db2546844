#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <exception>

#include "sim/apex_watcher.h"
#include "controller/fsm_controller.h"
#include "sim/control_sampler.h"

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
  HopDetector hops;

  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(options.accuracy > 0 ? options.accuracy : sp.accuracy);
  SimTK::TimeStepper stepper(model.system(), integ);

  const double t0 = state.getTime();
  const double t_end = t0 + options.duration;
  auto finish = [&](EndReason why, const std::string& detail) {
    sum.end = why;
    sum.detail = detail;
  };

  try {
    // The first sample at t0; the periodic handler takes the later ones.
    if (options.sample_at_start) {
      sampler.sampleNow(state);
    } else {
      sampler.markSampled(options.last_sample_time);
    }
    stepper.initialize(state);
    auto record = [&](const SimTK::State& s) {
      const Sample smp = model.sample(s);
      hops.add(smp);
      if (options.record) result.samples.push_back(smp);
    };
    record(stepper.getState());
    double next_progress = t0 + 0.1;
    long k = 0;
    while (true) {
      const double t_next = std::min(t_end, t0 + (++k) * sp.output_interval);
      stepper.stepTo(t_next);
      const SimTK::State& s = stepper.getState();
      if (!sampler.error().empty()) {
        finish(EndReason::kControllerError, sampler.error());
        break;
      }
      if (!finiteState(s)) {
        finish(EndReason::kNonFinite, "non-finite state at t = " + std::to_string(s.getTime()));
        break;
      }
      record(s);
      if (model.apex().stopped()) {
        finish(EndReason::kSection, "");
        break;
      }
      if (integ.isSimulationOver() && s.getTime() < t_end - 1e-12) {
        finish(EndReason::kIntegratorFailure,
               std::string("integrator stopped: ") +
                   SimTK::Integrator::getTerminationReasonString(integ.getTerminationReason()));
        break;
      }
      if (options.stop_on_controller_fall && source &&
          source->phase() == static_cast<int>(controller::Phase::FALLEN)) {
        finish(EndReason::kFell,
               "controller entered its safe state (FALLEN) at t = " + std::to_string(s.getTime()));
        break;
      }
      if (options.stop_on_fall) {
        model.system().realize(s, SimTK::Stage::Position);
        if (auto why = model.fallReason(s)) {
          finish(EndReason::kFell, *why + " at t = " + std::to_string(s.getTime()));
          break;
        }
      }
      if (options.progress && s.getTime() >= next_progress) {
        options.progress(s.getTime());
        next_progress += 0.1;
      }
      if (s.getTime() >= t_end - 1e-12) break;
    }
  } catch (const std::exception& e) {
    finish(EndReason::kIntegratorFailure, e.what());
  }

  try {
    result.final_state = integ.getState();
    sum.duration_simulated = integ.getTime() - t0;
  } catch (const std::exception&) {
    result.final_state = state;  // the integrator never started
  }
  sum.steps = integ.getNumStepsTaken();
  sum.step_attempts = integ.getNumStepsAttempted();
  sum.realizations = integ.getNumRealizations();
  sum.hops = hops.hops();
  sum.apex_times = model.apex().times();
  sum.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  sum.realtime_factor = sum.wall_time > 0 ? sum.duration_simulated / sum.wall_time : 0;
  sampler.setSource(nullptr);
  return result;
}

}  // namespace hoptune::sim
