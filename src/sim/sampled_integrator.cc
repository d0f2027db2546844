#include "sim/sampled_integrator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hoptune::sim {

/// An explicit Butcher tableau with an embedded pair.
struct SampledIntegrator::Tableau {
  const char* name;
  int stages;
  std::vector<double> c;
  std::vector<std::vector<double>> a;  ///< a[i][j], j < i.
  std::vector<double> b;               ///< Higher-order weights (= last row of a).
  std::vector<double> e;               ///< b − b̂: the error weights.
  int error_order;                     ///< The error estimate scales as h^error_order.
  bool fsal = true;  ///< The last stage is the solution (else one more evaluation).
};

namespace {

using Tableau = SampledIntegrator::Tableau;

const Tableau& dormandPrince() {
  static const Tableau t = [] {
    Tableau t{"dp54", 7, {0, 0.2, 0.3, 0.8, 8.0 / 9, 1.0, 1.0}, {}, {}, {}, 5};
    t.a = {{},
           {0.2},
           {3.0 / 40, 9.0 / 40},
           {44.0 / 45, -56.0 / 15, 32.0 / 9},
           {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
           {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
           {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
    t.b = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
    const std::vector<double> bhat = {5179.0 / 57600,    0,           7571.0 / 16695, 393.0 / 640,
                                      -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};
    for (int i = 0; i < 7; ++i) t.e.push_back(t.b[i] - bhat[i]);
    return t;
  }();
  return t;
}

/// y += c x, element by element, without the temporary vector that
/// SimTK's `y += c * x` allocates (the same operations, so the same bits).
void addScaled(SimTK::Vector& y, double c, const SimTK::Vector& x) {
  double* py = y.updContiguousScalarData();
  const double* px = x.getContiguousScalarData();
  for (int i = 0, n = y.size(); i < n; ++i) py[i] += c * px[i];
}

/// y = x, element by element, into a vector of the same size.
void assign(SimTK::Vector& y, const SimTK::Vector& x) {
  double* py = y.updContiguousScalarData();
  const double* px = x.getContiguousScalarData();
  for (int i = 0, n = y.size(); i < n; ++i) py[i] = px[i];
}

constexpr double kSafety = 0.9, kMinShrink = 0.1, kMaxGrow = 5.0;
constexpr double kMinStep = 1e-12;  // [s]
constexpr long kMaxAttemptsPerCall = 2000000;

const Tableau& kuttaMerson() {
  static const Tableau t = [] {
    Tableau t{"rkm43", 5, {0, 1.0 / 3, 1.0 / 3, 0.5, 1.0}, {}, {}, {}, 4, false};
    t.a = {{}, {1.0 / 3}, {1.0 / 6, 1.0 / 6}, {0.125, 0, 0.375}, {0.5, 0, -1.5, 2.0}};
    t.b = {1.0 / 6, 0, 0, 2.0 / 3, 1.0 / 6};
    // b − b̂ against the embedded third-order weights (1, 0, 3, 4, 2)/10.
    t.e = {2.0 / 30, 0, -9.0 / 30, 8.0 / 30, -1.0 / 30};
    return t;
  }();
  return t;
}

}  // namespace

SampledIntegrator::SampledIntegrator(const SimTK::System& system, double accuracy,
                                     double sample_period)
    : system_(system),
      accuracy_(accuracy),
      period_(sample_period),
      tableau_(accuracy < 2e-6 ? &dormandPrince() : &kuttaMerson()) {
  if (!(accuracy > 0 && accuracy <= 0.1))
    throw std::invalid_argument("SampledIntegrator: accuracy " + std::to_string(accuracy) +
                                " outside (0, 0.1]");
  if (!(sample_period > 0))
    throw std::invalid_argument("SampledIntegrator: sample period must be positive");
}

const char* SampledIntegrator::tableau() const { return tableau_->name; }

void SampledIntegrator::evaluate(double t, const SimTK::Vector& y, SimTK::Vector& ydot) {
  stage_.setTime(t);
  stage_.updY() = y;
  system_.realize(stage_, SimTK::Stage::Acceleration);
  ydot = stage_.getYDot();
  ++evaluations_;
}

void SampledIntegrator::computeScales() {
  // Simbody's relative scaling: min(unit weight, 1/|x|) per entry.
  const SimTK::Vector& uw = state_.getUWeights();
  const SimTK::Vector& zw = state_.getZWeights();
  const SimTK::Vector& u = state_.getU();
  const SimTK::Vector& z = state_.getZ();
  for (int i = 0; i < nu_; ++i)
    u_scale_[i] = std::abs(u[i]) > 0 ? std::min(uw[i], 1 / std::abs(u[i])) : uw[i];
  for (int i = 0; i < nz_; ++i)
    z_scale_[i] = std::abs(z[i]) > 0 ? std::min(zw[i], 1 / std::abs(z[i])) : zw[i];
}

double SampledIntegrator::errorNorm(const SimTK::Vector& err) const {
  const SimTK::Vector& uw = state_.getUWeights();
  auto rms = [](double sum, int n) { return n > 0 ? std::sqrt(sum / n) : 0.0; };
  double q = 0, u = 0, z = 0;
  for (int i = 0; i < nq_; ++i) q += SimTK::square(err[i] * uw[i]);
  for (int i = 0; i < nu_; ++i) u += SimTK::square(err[nq_ + i] * u_scale_[i]);
  for (int i = 0; i < nz_; ++i) z += SimTK::square(err[nq_ + nu_ + i] * z_scale_[i]);
  return std::max({rms(q, nq_), rms(u, nu_), rms(z, nz_)});
}

void SampledIntegrator::initialize(const SimTK::State& state) {
  state_ = state;
  system_.realize(state_, SimTK::Stage::Acceleration);
  ++evaluations_;
  stage_ = state_;
  cand_ = state_;
  nq_ = state_.getNQ();
  nu_ = state_.getNU();
  nz_ = state_.getNZ();
  if (nq_ != nu_)
    throw std::invalid_argument(
        "SampledIntegrator: the error norm needs qdot = u (nq = nu), got nq = " +
        std::to_string(nq_) + ", nu = " + std::to_string(nu_));
  const int ny = state_.getNY();
  y_ = state_.getY();
  f_ = state_.getYDot();
  y_new_.resize(ny);
  f_new_.resize(ny);
  err_.resize(ny);
  stage_y_.resize(ny);
  k_.assign(tableau_->stages, SimTK::Vector(ny, 0.0));
  u_scale_.resize(nu_);
  z_scale_.resize(nz_);
  computeScales();
  // A first guess that the error control corrects within a step or two.
  h_ = 0.25 * period_;
  next_sample_ = static_cast<long>(std::floor(state_.getTime() / period_ + 1e-9)) + 1;
  witness_armed_ = !witness_ || witness_(state_) > 0;
  failure_.clear();
}

double SampledIntegrator::nextSampleTime() const { return next_sample_ * period_; }

bool SampledIntegrator::refreshAfterHandler() {
  if (state_.getSystemStage() >= SimTK::Stage::Acceleration) return false;
  system_.realize(state_, SimTK::Stage::Acceleration);
  ++evaluations_;
  y_ = state_.getY();
  f_ = state_.getYDot();
  // The work states must see the new discrete variables (held inputs).
  if (copy_discrete_) {
    copy_discrete_(state_, stage_);
    copy_discrete_(state_, cand_);
  } else {
    stage_ = state_;
    cand_ = state_;
  }
  computeScales();
  return true;
}

double SampledIntegrator::attempt(double h, double t_end, bool always_end) {
  const Tableau& tb = *tableau_;
  const double t = state_.getTime();
  k_[0] = f_;
  const int last = tb.stages - 1;
  if (!tb.fsal) {
    for (int i = 1; i < tb.stages; ++i) {
      assign(stage_y_, y_);
      for (int j = 0; j < i; ++j)
        if (tb.a[i][j] != 0) addScaled(stage_y_, h * tb.a[i][j], k_[j]);
      evaluate(t + tb.c[i] * h, stage_y_, k_[i]);
    }
    assign(y_new_, y_);
    for (int i = 0; i < tb.stages; ++i)
      if (tb.b[i] != 0) addScaled(y_new_, h * tb.b[i], k_[i]);
    const double norm = estimateError(h);
    if (!std::isfinite(norm)) return norm;
    if (norm <= accuracy_ || always_end) {  // only a step kept needs f at its end
      cand_.setTime(t_end);
      cand_.updY() = y_new_;
      system_.realize(cand_, SimTK::Stage::Acceleration);
      ++evaluations_;
      f_new_ = cand_.getYDot();
    }
    return norm;
  }
  for (int i = 1; i <= last; ++i) {
    assign(stage_y_, y_);
    for (int j = 0; j < i; ++j)
      if (tb.a[i][j] != 0) addScaled(stage_y_, h * tb.a[i][j], k_[j]);
    if (i < last) {
      evaluate(t + tb.c[i] * h, stage_y_, k_[i]);
      continue;
    }
    // First same as last: the last stage is the new solution, evaluated in
    // the candidate state so that an accepted step needs no new realization.
    y_new_ = stage_y_;
    cand_.setTime(t_end);
    cand_.updY() = y_new_;
    system_.realize(cand_, SimTK::Stage::Acceleration);
    ++evaluations_;
    k_[i] = cand_.getYDot();
    f_new_ = k_[i];
  }
  return estimateError(h);
}

double SampledIntegrator::estimateError(double h) {
  const Tableau& tb = *tableau_;
  err_ = 0.0;
  for (int i = 0; i < tb.stages; ++i)
    if (tb.e[i] != 0) addScaled(err_, h * tb.e[i], k_[i]);
  for (int i = 0; i < err_.size(); ++i)
    if (!std::isfinite(y_new_[i]) || !std::isfinite(err_[i]))
      return std::numeric_limits<double>::infinity();
  return errorNorm(err_);
}

void SampledIntegrator::accept(double t_new) {
  // cand_ holds (t_new, y_new_) realized: it becomes the current state.
  (void)t_new;
  std::swap(state_, cand_);
  y_ = y_new_;
  f_ = f_new_;
  computeScales();
}

SampledIntegrator::Status SampledIntegrator::stepTo(double t_target) {
  long attempts_here = 0;
  const Tableau& tb = *tableau_;
  while (state_.getTime() < t_target) {
    // A sample due now (the last call ended on it): take it before moving
    // on. A sample at the very end of a call waits for the next call, so
    // an output at a sample time shows the state before the new command,
    // as Simbody's TimeStepper does, and a run's end time is not sampled.
    if (nextSampleTime() <= state_.getTime()) {
      ++next_sample_;
      const bool go_on = !on_sample_ || on_sample_(state_);
      refreshAfterHandler();
      if (!go_on) return Status::kStopped;
    }
    const double t = state_.getTime();
    const double t_sample = nextSampleTime();
    const bool to_sample = t_sample < t_target;
    const double t_bound = to_sample ? t_sample : t_target;
    const double span = t_bound - t;
    // Clip to the boundary; split a span a little longer than one step into
    // two equal steps rather than leave a sliver.
    double h = h_;
    bool clipped = false;
    if (span <= h * 1.0001) {
      h = span;
      clipped = true;
    } else if (span < 2 * h) {
      h = span / 2;
      clipped = true;
    }

    double err = 0;
    while (true) {
      if (++attempts_here > kMaxAttemptsPerCall) {
        failure_ = "more than " + std::to_string(kMaxAttemptsPerCall) +
                   " step attempts in one output interval at t = " + std::to_string(t);
        return Status::kFailed;
      }
      ++attempts_;
      err = attempt(h, h == span ? t_bound : t + h);
      if (err <= accuracy_) break;
      const double shrink =
          std::isfinite(err)
              ? std::max(kMinShrink, kSafety * std::pow(accuracy_ / err, 1.0 / tb.error_order))
              : kMinShrink;
      h *= shrink;
      h_ = h;
      clipped = false;
      if (h < kMinStep) {
        failure_ = "step size fell below 1e-12 s at t = " + std::to_string(t) +
                   (std::isfinite(err) ? "" : " (non-finite derivatives)");
        return Status::kFailed;
      }
    }

    // Accepted. Propose the next step from this step's error, the usual
    // rule; the one exception is a clipped step whose growth hit the cap.
    const double grow =
        err > 0 ? std::min(kMaxGrow, kSafety * std::pow(accuracy_ / err, 1.0 / tb.error_order))
                : kMaxGrow;
    const double proposal = h * grow;
    if (grow < kMaxGrow || !clipped) {
      // The error of this step sets the next one, clipped or not.
      h_ = std::max(proposal, kMinStep);
    } else {
      // A short clipped step with a tiny error: its capped growth says
      // nothing about the free step, which it may raise but never lower.
      h_ = std::max(h_, proposal);
    }
    ++steps_;
    if (record_steps_) step_sizes_.push_back(h);
    const bool lands_on_bound = (h == span);

    // A section crossing inside the step: localize it on the cubic Hermite
    // of (y, f) at both ends, then re-step exactly to it.
    if (witness_) {
      const double g1 = witness_(cand_);
      if (witness_armed_ && g1 <= 0) {
        const SimTK::Vector y0 = y_, f0 = f_, y1 = y_new_, f1 = f_new_;
        auto at = [&](double s) {  // s in [0, 1]
          const double s2 = s * s, s3 = s2 * s;
          stage_.setTime(t + s * h);
          stage_.updY() = (2 * s3 - 3 * s2 + 1) * y0 + ((s3 - 2 * s2 + s) * h) * f0 +
                          (-2 * s3 + 3 * s2) * y1 + ((s3 - s2) * h) * f1;
          system_.realize(stage_, SimTK::Stage::Velocity);
          return witness_(stage_);
        };
        double lo = 0, hi = 1;
        for (int it = 0; it < 60 && (hi - lo) * h > 1e-12; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (at(mid) > 0) lo = mid; else hi = mid;
        }
        const double h_star = std::max(hi * h, kMinStep);
        if (h_star < h) {
          ++attempts_;
          attempt(h_star, t + h_star, /*always_end=*/true);
        }
        accept(t + h_star);
        witness_armed_ = false;
        const bool stop = on_crossing_ && on_crossing_(state_);
        refreshAfterHandler();
        if (stop) return Status::kStopped;
        continue;
      }
      if (g1 > 0) witness_armed_ = true;
    }

    accept(state_.getTime() + h);
    if (lands_on_bound && to_sample) {
      ++next_sample_;
      const bool go_on = !on_sample_ || on_sample_(state_);
      refreshAfterHandler();  // the held inputs changed: f_ is stale
      if (!go_on) return Status::kStopped;
    }
  }
  return Status::kReached;
}

}  // namespace hoptune::sim
