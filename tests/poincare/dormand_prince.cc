#include "dormand_prince.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hoptune::poincare::testing {

namespace {

// Dormand–Prince 5(4) tableau.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                 b6 = 11.0 / 84;
// b − b̂ (fifth minus fourth order weights).
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

struct Step {
  State y;    // y(t + h)
  State k7;   // f(t + h, y(t + h)) (first stage of the next step)
  State err;  // local error estimate
};

Step dopriStep(const Rhs& f, double t, const State& y, const State& k1, double h) {
  const int n = static_cast<int>(y.size());
  State k2(n), k3(n), k4(n), k5(n), k6(n);
  Step s;
  s.k7.resize(n);
  f(t + c2 * h, y + h * (a21 * k1), k2);
  f(t + c3 * h, y + h * (a31 * k1 + a32 * k2), k3);
  f(t + c4 * h, y + h * (a41 * k1 + a42 * k2 + a43 * k3), k4);
  f(t + c5 * h, y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), k5);
  f(t + h, y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), k6);
  s.y = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  f(t + h, s.y, s.k7);
  s.err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * s.k7);
  return s;
}

bool crossed(int direction, double g0, double g1) {
  const bool rising = g0 < 0 && g1 >= 0;
  const bool falling = g0 > 0 && g1 <= 0;
  return (direction >= 0 && rising) || (direction <= 0 && falling);
}

}  // namespace

EventResult integrateToEvent(const Rhs& f, double t0, const State& y0, double t_max,
                             const std::vector<Guard>& guards,
                             const IntegratorOptions& options) {
  EventResult out;
  const int n = static_cast<int>(y0.size());
  double t = t0;
  State y = y0;
  State k1(n);
  f(t, y, k1);
  std::vector<double> g(guards.size());
  for (std::size_t i = 0; i < guards.size(); ++i) g[i] = guards[i].value(t, y);
  double h = std::min(options.h_initial, options.h_max);

  while (out.steps < options.max_steps) {
    if (t >= t_max) {
      out.failure = "no event before t = " + std::to_string(t_max);
      out.t = t;
      out.y = y;
      return out;
    }
    h = std::min({h, options.h_max, t_max - t});
    const Step s = dopriStep(f, t, y, k1, h);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double sc = options.atol + options.rtol * std::max(std::abs(y[i]), std::abs(s.y[i]));
      sum += (s.err[i] / sc) * (s.err[i] / sc);
    }
    const double err = std::sqrt(sum / n);
    if (!std::isfinite(err) || !s.y.allFinite()) {
      h *= 0.2;
      if (h < 1e-14 * std::max(1.0, std::abs(t))) {
        out.failure = "non-finite state at t = " + std::to_string(t);
        return out;
      }
      continue;
    }
    if (err > 1.0) {
      h *= std::max(0.2, 0.9 * std::pow(err, -0.2));
      continue;
    }
    ++out.steps;

    // Events in (t, t + h].
    struct Hit {
      double tau;
      int guard;
      State y;
    };
    std::vector<Hit> hits;
    std::vector<double> g_new(guards.size());
    for (std::size_t i = 0; i < guards.size(); ++i) {
      g_new[i] = guards[i].value(t + h, s.y);
      if (!crossed(guards[i].direction, g[i], g_new[i])) continue;
      double a = 0, fa = g[i], b = h, fb = g_new[i];
      State yb = s.y;
      int side = 0;
      for (int it = 0; it < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() *
                                                 std::max(1.0, std::abs(t + h));
           ++it) {
        double c = b - fb * (b - a) / (fb - fa);
        if (!(c > a && c < b)) c = 0.5 * (a + b);
        const State yc = dopriStep(f, t, y, k1, c).y;
        const double fc = guards[i].value(t + c, yc);
        if (fc == 0) {
          b = c;
          yb = yc;
          break;
        }
        if ((fc > 0) == (fb > 0)) {  // c replaces b; the root is in [a, c].
          b = c;
          fb = fc;
          yb = yc;
          if (side == 1) fa *= 0.5;  // Illinois: halve the stale end.
          side = 1;
        } else {  // the root is in [c, b].
          a = c;
          fa = fc;
          if (side == -1) fb *= 0.5;
          side = -1;
        }
      }
      hits.push_back({b, static_cast<int>(i), yb});
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& p, const Hit& q) {
      return p.tau != q.tau ? p.tau < q.tau : p.guard < q.guard;
    });
    for (const Hit& hit : hits) {
      const Guard& guard = guards[static_cast<std::size_t>(hit.guard)];
      if (!guard.accept || guard.accept(t + hit.tau, hit.y)) {
        out.ok = true;
        out.guard = hit.guard;
        out.t = t + hit.tau;
        out.y = hit.y;
        return out;
      }
    }
    t += h;
    y = s.y;
    k1 = s.k7;
    g = g_new;
    const double factor = err == 0 ? 5.0 : std::min(5.0, std::max(0.2, 0.9 * std::pow(err, -0.2)));
    h *= factor;
  }
  out.failure = "step limit reached";
  out.t = t;
  out.y = y;
  return out;
}

}  // namespace hoptune::poincare::testing
