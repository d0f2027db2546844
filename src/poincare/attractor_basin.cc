#include "poincare/attractor_basin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/gnuplot.h"
#include "common/json_number.h"
#include "common/text.h"
#include "poincare/poincare.h"

namespace hoptune::poincare {

namespace {

// SplitMix64's finalizer (S. Vigna, public domain; the seeding generator of
// the xoshiro family): spreads neighbouring seeds and indices over the whole
// 64-bit range before they seed an engine.
std::uint64_t splitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A double uniform on [0, 1) from the top 53 bits of one draw. Written out
// because std::uniform_real_distribution is not specified bit for bit (its
// results differ between standard libraries); mt19937_64 itself is.
double unitUniform(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

double scaledDistance(const ::Eigen::VectorXd& a, const ::Eigen::VectorXd& b,
                      const ::Eigen::VectorXd& inv_scale, const std::vector<int>& index) {
  double d = 0;
  for (int i : index) d = std::max(d, std::abs(a[i] - b[i]) * inv_scale[i]);
  return d;
}


std::string number(double v, const char* format = "%.4g") { return common::tableNumber(v, format); }

std::string signedNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.3g", v);
  return buf;
}

// The kind of a failure: its text up to the first ':' or '(', trimmed.
std::string fallKind(const std::string& reason) {
  std::string kind = reason.substr(0, reason.find_first_of(":("));
  while (!kind.empty() && kind.back() == ' ') kind.pop_back();
  return kind.empty() ? reason : kind;
}

// Smallest ∞-distance between two tails of one period over the cyclic
// shifts of the second.
double tailDistance(const std::vector<::Eigen::VectorXd>& a, const std::vector<::Eigen::VectorXd>& b,
                    const ::Eigen::VectorXd& inv_scale, const std::vector<int>& index) {
  const std::size_t k = a.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < k; ++s) {
    double worst = 0;
    for (std::size_t j = 0; j < k; ++j)
      worst = std::max(worst, scaledDistance(a[j], b[(j + s) % k], inv_scale, index));
    best = std::min(best, worst);
  }
  return best;
}

struct Indices {
  std::vector<int> spread;
  std::vector<int> distance;
};

Indices checkOptions(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                     const AttractorBasinOptions& o) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("estimateAttractorBasin: " + what);
  };
  if (fixed_point.size() != pool.dimension()) bad("fixed point of the wrong size");
  if (o.starts < 1) bad("starts must be >= 1");
  if (o.period_max < 1) bad("period_max must be >= 1");
  if (o.strides < 2 * o.period_max)
    bad("strides (" + std::to_string(o.strides) + ") must be at least 2 x period_max (" +
        std::to_string(o.period_max) + "): a period k is confirmed over the last 2k strides");
  if (!(o.return_tolerance > 0) || !std::isfinite(o.return_tolerance))
    bad("return_tolerance must be positive and finite");
  if (!(o.recurrence_tolerance > 0) || !std::isfinite(o.recurrence_tolerance))
    bad("recurrence_tolerance must be positive and finite");
  if (o.spread.empty()) bad("give at least one spread state");
  Indices ix;
  std::set<int> seen;
  for (const StartSpread& s : o.spread) {
    const int i = pool.indexOf(s.state);
    if (!seen.insert(i).second) bad("state '" + s.state + "' is spread twice");
    if (!(s.half_width > 0) || !std::isfinite(s.half_width))
      bad("the spread of '" + s.state + "' must be positive and finite");
    ix.spread.push_back(i);
  }
  for (const auto& name : o.distance_states) ix.distance.push_back(pool.indexOf(name));
  if (ix.distance.empty())
    for (int i = 0; i < pool.dimension(); ++i) ix.distance.push_back(i);
  return ix;
}

// What one start leaves for the serial grouping step.
struct Tail {
  std::vector<::Eigen::VectorXd> states;  // the last k states, for kPeriodic
  std::vector<double> periods;            // the k strides that ended at them
};

PeriodicOrbit makeOrbit(const BasinStart& start, Tail tail, const ::Eigen::VectorXd& fixed_point,
                        const ::Eigen::VectorXd& inv_scale, const std::vector<int>& index) {
  PeriodicOrbit o;
  o.period = start.period;
  o.representative = start.index;
  o.states = std::move(tail.states);
  o.periods = std::move(tail.periods);
  o.mean = ::Eigen::VectorXd::Zero(fixed_point.size());
  o.min = o.states.front();
  o.max = o.states.front();
  o.distance_from_fixed_point = std::numeric_limits<double>::infinity();
  for (const auto& x : o.states) {
    o.mean += x / static_cast<double>(o.states.size());
    o.min = o.min.cwiseMin(x);
    o.max = o.max.cwiseMax(x);
    o.distance_from_fixed_point =
        std::min(o.distance_from_fixed_point, scaledDistance(x, fixed_point, inv_scale, index));
  }
  return o;
}

// Groups the periodic starts into orbits in start order (file comment), then
// orders the orbits by (period, first start) and renumbers the starts' links.
void groupOrbits(AttractorBasin& b, std::vector<Tail>& tails, const ::Eigen::VectorXd& inv_scale,
                 const std::vector<int>& index) {
  const double match = 2 * b.options.recurrence_tolerance;
  for (BasinStart& s : b.starts) {
    if (s.outcome != Outcome::kPeriodic) continue;
    Tail& tail = tails[static_cast<std::size_t>(s.index)];
    for (std::size_t o = 0; o < b.orbits.size() && s.orbit < 0; ++o)
      if (b.orbits[o].period == s.period &&
          tailDistance(b.orbits[o].states, tail.states, inv_scale, index) <= match)
        s.orbit = static_cast<int>(o);
    if (s.orbit >= 0) continue;
    s.orbit = static_cast<int>(b.orbits.size());
    b.orbits.push_back(makeOrbit(s, std::move(tail), b.fixed_point, inv_scale, index));
  }
  std::vector<int> order(b.orbits.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int l, int r) {
    return b.orbits[static_cast<std::size_t>(l)].period < b.orbits[static_cast<std::size_t>(r)].period;
  });
  std::vector<int> rank(order.size());
  std::vector<PeriodicOrbit> sorted;
  for (std::size_t i = 0; i < order.size(); ++i) {
    rank[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
    sorted.push_back(std::move(b.orbits[static_cast<std::size_t>(order[i])]));
  }
  b.orbits = std::move(sorted);
  for (BasinStart& s : b.starts)
    if (s.orbit >= 0) s.orbit = rank[static_cast<std::size_t>(s.orbit)];
}

void countClasses(AttractorBasin& b) {
  const int n = static_cast<int>(b.starts.size());
  int returned = 0, periodic = 0, wandering = 0, fell = 0;
  std::vector<int> on_orbit(b.orbits.size(), 0);
  std::vector<int> in_kind;
  for (const BasinStart& s : b.starts) {
    switch (s.outcome) {
      case Outcome::kReturned:
        if (returned++ == 0) b.returned_representative = s.index;
        break;
      case Outcome::kPeriodic:
        ++periodic;
        ++on_orbit[static_cast<std::size_t>(s.orbit)];
        break;
      case Outcome::kWandering:
        if (wandering++ == 0) b.wandering_representative = s.index;
        break;
      case Outcome::kFell: {
        ++fell;
        const std::string kind = fallKind(s.failure);
        auto it = std::find_if(b.falls.begin(), b.falls.end(),
                               [&](const FallKind& f) { return f.kind == kind; });
        if (it == b.falls.end()) {
          b.falls.push_back({kind, s.failure, s.index, {}});
          in_kind.push_back(0);
          it = b.falls.end() - 1;
        }
        ++in_kind[static_cast<std::size_t>(it - b.falls.begin())];
        break;
      }
    }
  }
  b.returned = wilsonInterval(returned, n);
  b.periodic = wilsonInterval(periodic, n);
  b.wandering = wilsonInterval(wandering, n);
  b.fell = wilsonInterval(fell, n);
  for (std::size_t o = 0; o < b.orbits.size(); ++o) b.orbits[o].share = wilsonInterval(on_orbit[o], n);
  for (std::size_t f = 0; f < b.falls.size(); ++f) b.falls[f].share = wilsonInterval(in_kind[f], n);
}

}  // namespace

Proportion wilsonInterval(int successes, int trials, double z) {
  if (trials < 0 || successes < 0 || successes > trials || !(z > 0) || !std::isfinite(z))
    throw std::invalid_argument("wilsonInterval: need 0 <= successes <= trials and z > 0");
  Proportion p;
  p.successes = successes;
  p.trials = trials;
  if (trials == 0) return p;
  const double n = trials;
  const double f = successes / n;
  const double z2 = z * z;
  const double centre = (f + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(f * (1 - f) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  p.fraction = f;
  // At k = 0 (k = n) the lower (upper) end is 0 (1) exactly; the formula
  // gives it to rounding.
  p.lower = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  p.upper = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return p;
}

std::vector<StartSpread> parseSpread(const std::string& text) {
  std::vector<StartSpread> out;
  std::set<std::string> seen;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto fail = [&](const std::string& why) {
      throw std::invalid_argument("spread item '" + item + "': " + why +
                                  " (expected STATE=HALF_WIDTH, e.g. xd=0.1)");
    };
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) fail("no '='");
    StartSpread s;
    s.state = item.substr(0, eq);
    if (s.state.empty()) fail("no state name");
    const std::string value = item.substr(eq + 1);
    std::size_t used = 0;
    try {
      s.half_width = std::stod(value, &used);
    } catch (const std::exception&) {
      fail("'" + value + "' is not a number");
    }
    if (used != value.size()) fail("'" + value + "' is not a number");
    if (!(s.half_width > 0) || !std::isfinite(s.half_width)) fail("the half-width must be positive");
    if (!seen.insert(s.state).second) fail("state given twice");
    out.push_back(s);
  }
  if (out.empty()) throw std::invalid_argument("spread '" + text + "': no STATE=HALF_WIDTH item");
  return out;
}

std::string formatSpread(const std::vector<StartSpread>& spread) {
  std::string out;
  for (const StartSpread& s : spread) {
    // The shortest printed form that reads back exactly.
    std::string value;
    for (int digits = 1; digits <= 17; ++digits) {
      std::ostringstream t;
      t << std::setprecision(digits) << s.half_width;
      value = t.str();
      if (std::stod(value) == s.half_width) break;
    }
    out += (out.empty() ? "" : ",") + s.state + "=" + value;
  }
  return out;
}

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kReturned: return "returned";
    case Outcome::kPeriodic: return "periodic";
    case Outcome::kWandering: return "wandering";
    case Outcome::kFell: return "fell";
  }
  return "unknown";
}

std::vector<double> startOffsets(std::uint64_t seed, int index,
                                 const std::vector<StartSpread>& spread) {
  std::mt19937_64 engine(splitMix64(splitMix64(seed) + static_cast<std::uint64_t>(index)));
  std::vector<double> offsets;
  for (const StartSpread& s : spread) offsets.push_back(s.half_width * (2 * unitUniform(engine) - 1));
  return offsets;
}

TailClass classifyTrajectory(const std::vector<::Eigen::VectorXd>& states,
                             const ::Eigen::VectorXd& fixed_point,
                             const ::Eigen::VectorXd& inv_scale,
                             const std::vector<int>& distance_index, int period_max,
                             double return_tolerance, double recurrence_tolerance) {
  TailClass c;
  if (states.empty()) throw std::invalid_argument("classifyTrajectory: no states");
  const int last = static_cast<int>(states.size()) - 1;  // K
  const auto at = [&](int j) -> const ::Eigen::VectorXd& { return states[static_cast<std::size_t>(j)]; };
  c.distance = scaledDistance(at(last), fixed_point, inv_scale, distance_index);
  if (c.distance <= return_tolerance) {
    c.outcome = Outcome::kReturned;
    return c;
  }
  c.outcome = Outcome::kWandering;
  c.recurrence = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= period_max && 2 * k <= last; ++k) {
    // The last two periods repeat: x_j against x_{j−k} for j = K−k … K.
    double worst = 0;
    for (int j = last - k; j <= last; ++j)
      worst = std::max(worst, scaledDistance(at(j), at(j - k), inv_scale, distance_index));
    if (worst <= recurrence_tolerance) {
      c.outcome = Outcome::kPeriodic;
      c.period = k;
      c.recurrence = worst;
      c.nearest_period = 0;
      return c;
    }
    if (worst < c.recurrence) {
      c.recurrence = worst;
      c.nearest_period = k;
    }
  }
  if (c.nearest_period == 0) c.recurrence = 0;  // no period could be tested
  return c;
}

AttractorBasin estimateAttractorBasin(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                                      const AttractorBasinOptions& options) {
  const Indices ix = checkOptions(pool, fixed_point, options);
  AttractorBasin b;
  b.options = options;
  b.names = pool.names();
  b.scales = pool.scales();
  b.fixed_point = fixed_point;
  const ::Eigen::VectorXd inv_scale = pool.scales().cwiseInverse();
  b.starts.resize(static_cast<std::size_t>(options.starts));
  std::vector<Tail> tails(b.starts.size());
  for (int i = 0; i < options.starts; ++i) {
    BasinStart& s = b.starts[static_cast<std::size_t>(i)];
    s.index = i;
    s.offsets = startOffsets(options.seed, i, options.spread);
    s.x0 = fixed_point;
    for (std::size_t a = 0; a < ix.spread.size(); ++a) s.x0[ix.spread[a]] += s.offsets[a];
  }
  const double rt = options.return_tolerance;
  pool.setPhase("basin starts");
  const std::vector<std::string> errors = pool.parallelFor(options.starts, [&](ReturnMap& map, int i) {
    BasinStart& s = b.starts[static_cast<std::size_t>(i)];
    // Early stop: within the return tolerance at two consecutive states.
    bool near = scaledDistance(s.x0, fixed_point, inv_scale, ix.distance) <= rt;
    const Orbit orbit = iterateMap(map, s.x0, options.strides, [&](int, const ::Eigen::VectorXd& x) {
      const bool now = scaledDistance(x, fixed_point, inv_scale, ix.distance) <= rt;
      const bool twice = near && now;
      near = now;
      return twice;
    });
    s.strides = orbit.strides();
    for (const auto& x : orbit.states)
      s.distances.push_back(scaledDistance(x, fixed_point, inv_scale, ix.distance));
    if (!orbit.ok) {
      s.outcome = Outcome::kFell;
      s.failure = orbit.failure;
      s.distance = scaledDistance(orbit.states.back(), fixed_point, inv_scale, ix.distance);
      return;
    }
    const TailClass c = classifyTrajectory(orbit.states, fixed_point, inv_scale, ix.distance,
                                           options.period_max, rt, options.recurrence_tolerance);
    s.outcome = c.outcome;
    s.period = c.period;
    s.distance = c.distance;
    s.recurrence = c.recurrence;
    s.nearest_period = c.nearest_period;
    if (c.outcome != Outcome::kPeriodic) return;
    Tail& tail = tails[static_cast<std::size_t>(i)];
    const int last = orbit.strides();
    tail.states.assign(orbit.states.end() - c.period, orbit.states.end());
    tail.periods.assign(orbit.periods.begin() + (last - c.period), orbit.periods.end());
  });
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (errors[i].empty()) continue;
    BasinStart& s = b.starts[i];
    s.outcome = Outcome::kFell;
    s.period = 0;
    s.failure = errors[i] == kStoppedMessage ? errors[i] : "exception: " + errors[i];
  }
  b.stopped = pool.stopped();
  groupOrbits(b, tails, inv_scale, ix.distance);
  countClasses(b);
  return b;
}

// ---------------------------------------------------------------- reports

std::vector<OutcomeClass> outcomeClasses(const AttractorBasin& b, const std::string& speed_state) {
  int speed = -1;
  for (std::size_t i = 0; i < b.names.size(); ++i)
    if (b.names[i] == speed_state) speed = static_cast<int>(i);
  std::vector<OutcomeClass> out;
  if (b.returned.successes > 0)
    out.push_back({"returned", "returned to the gait (within " + number(b.options.return_tolerance) +
                                   " of x*)",
                   b.returned, b.returned_representative, -1});
  std::vector<int> same_period(static_cast<std::size_t>(b.options.period_max) + 1, 0);
  for (std::size_t o = 0; o < b.orbits.size(); ++o) {
    const PeriodicOrbit& orbit = b.orbits[o];
    const int nth = ++same_period[static_cast<std::size_t>(orbit.period)];
    OutcomeClass c;
    c.name = "period" + std::to_string(orbit.period) + (nth > 1 ? "_" + std::to_string(nth) : "");
    c.description = "period " + std::to_string(orbit.period) + " orbit";
    if (speed >= 0)
      c.description += ", mean " + speed_state + " " + number(orbit.mean[speed]) + " (" +
                       number(orbit.min[speed]) + " … " + number(orbit.max[speed]) + ")";
    c.description += ", " + number(orbit.distance_from_fixed_point, "%.3g") + " from x*";
    c.share = orbit.share;
    c.representative = orbit.representative;
    c.orbit = static_cast<int>(o);
    out.push_back(c);
  }
  if (b.wandering.successes > 0) {
    // The wandering start closest to periodic, to tell a noisy orbit just
    // above the recurrence tolerance from a drift.
    const BasinStart* nearest = nullptr;
    for (const BasinStart& s : b.starts)
      if (s.outcome == Outcome::kWandering && s.nearest_period > 0 &&
          (!nearest || s.recurrence < nearest->recurrence))
        nearest = &s;
    std::string d = "neither returned nor periodic (k ≤ " + std::to_string(b.options.period_max) +
                    ") after " + std::to_string(b.options.strides) + " strides";
    if (nearest)
      d += "; closest to periodic: #" + std::to_string(nearest->index) + ", k = " +
           std::to_string(nearest->nearest_period) + " within " + number(nearest->recurrence, "%.3g");
    out.push_back({"wandering", d, b.wandering, b.wandering_representative, -1});
  }
  if (b.fell.successes > 0) {
    std::string kinds;
    for (const FallKind& f : b.falls) kinds += (kinds.empty() ? "" : "; ") + f.kind + " " + std::to_string(f.share.successes);
    out.push_back({"fell", "fell (" + kinds + ")", b.fell, b.falls.front().representative, -1});
  }
  return out;
}

namespace {

// The class name of each start (outcomeClasses' names).
std::vector<std::string> startClassNames(const AttractorBasin& b, const std::vector<OutcomeClass>& classes) {
  std::vector<std::string> orbit_name(b.orbits.size());
  for (const OutcomeClass& c : classes)
    if (c.orbit >= 0) orbit_name[static_cast<std::size_t>(c.orbit)] = c.name;
  std::vector<std::string> out;
  for (const BasinStart& s : b.starts)
    out.push_back(s.outcome == Outcome::kPeriodic ? orbit_name[static_cast<std::size_t>(s.orbit)]
                                                  : toString(s.outcome));
  return out;
}

nlohmann::json proportionJson(const Proportion& p) {
  return {{"count", p.successes}, {"of", p.trials}, {"fraction", common::jsonNumber(p.fraction)},
          {"lower", common::jsonNumber(p.lower)}, {"upper", common::jsonNumber(p.upper)}};
}

nlohmann::json doubles(const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : v) j.push_back(common::jsonNumber(x));
  return j;
}

std::string offsetsText(const AttractorBasin& b, int index) {
  const BasinStart& s = b.starts[static_cast<std::size_t>(index)];
  std::string t;
  for (std::size_t a = 0; a < s.offsets.size(); ++a)
    t += (a ? ", " : "") + b.options.spread[a].state + " " + signedNumber(s.offsets[a]);
  return t;
}

}  // namespace

nlohmann::json toJson(const AttractorBasin& b, const std::string& speed_state) {
  using nlohmann::json;
  const std::vector<OutcomeClass> classes = outcomeClasses(b, speed_state);
  const std::vector<std::string> class_of = startClassNames(b, classes);
  json spread = json::object();
  for (const StartSpread& s : b.options.spread) spread[s.state] = common::jsonNumber(s.half_width);
  json orbits = json::array();
  for (const PeriodicOrbit& o : b.orbits) {
    json states = json::array();
    for (const auto& x : o.states) states.push_back(namedJson(x, b.names));
    orbits.push_back({{"period", o.period}, {"share", proportionJson(o.share)},
                      {"representative", o.representative},
                      {"distance_from_fixed_point", common::jsonNumber(o.distance_from_fixed_point)},
                      {"stride_periods", doubles(o.periods)},
                      {"mean", namedJson(o.mean, b.names)}, {"min", namedJson(o.min, b.names)},
                      {"max", namedJson(o.max, b.names)}, {"states", states}});
  }
  json falls = json::array();
  for (const FallKind& f : b.falls)
    falls.push_back({{"kind", f.kind}, {"example", f.example}, {"representative", f.representative},
                     {"share", proportionJson(f.share)}});
  json cls = json::array();
  for (const OutcomeClass& c : classes)
    cls.push_back({{"name", c.name}, {"description", c.description}, {"share", proportionJson(c.share)},
                   {"representative", c.representative},
                   {"offsets", doubles(b.starts[static_cast<std::size_t>(c.representative)].offsets)}});
  json points = json::array();
  for (const BasinStart& s : b.starts)
    points.push_back({{"index", s.index}, {"offsets", doubles(s.offsets)},
                      {"outcome", toString(s.outcome)}, {"class", class_of[static_cast<std::size_t>(s.index)]},
                      {"period", s.period}, {"orbit", s.orbit}, {"strides", s.strides},
                      {"distance", common::jsonNumber(s.distance)},
                      {"distances", doubles(s.distances)},
                      {"recurrence", common::jsonNumber(s.recurrence)},
                      {"nearest_period", s.nearest_period}, {"failure", s.failure}});
  std::vector<std::string> distance_states = b.options.distance_states;
  if (distance_states.empty()) distance_states = b.names;
  return {{"starts", b.options.starts}, {"seed", b.options.seed},
          {"distribution", "uniform"}, {"spread", spread},
          {"strides", b.options.strides}, {"period_max", b.options.period_max},
          {"return_tolerance", common::jsonNumber(b.options.return_tolerance)},
          {"recurrence_tolerance", common::jsonNumber(b.options.recurrence_tolerance)},
          {"distance_states", distance_states}, {"interval", "Wilson score, 95 %"},
          {"fixed_point", namedJson(b.fixed_point, b.names)},
          {"returned", proportionJson(b.returned)}, {"periodic", proportionJson(b.periodic)},
          {"wandering", proportionJson(b.wandering)}, {"fell", proportionJson(b.fell)},
          {"classes", cls}, {"orbits", orbits}, {"falls", falls}, {"points", points},
          {"stopped", b.stopped}};
}

std::string attractorBasinMarkdown(const AttractorBasin& b, const std::string& speed_state,
                                   const std::string& plot_png,
                                   const std::function<std::string(const OutcomeClass&)>& replay) {
  const AttractorBasinOptions& o = b.options;
  std::ostringstream md;
  std::string spread;
  for (const StartSpread& s : o.spread)
    spread += (spread.empty() ? "" : ", ") + s.state + " ±" + number(s.half_width);
  // The distance states with their scales, which the tolerances are in.
  std::string states;
  for (const auto& name : o.distance_states) {
    const auto it = std::find(b.names.begin(), b.names.end(), name);
    const double scale = it == b.names.end() ? NAN : b.scales[it - b.names.begin()];
    states += (states.empty() ? "" : ", ") + name + " (scale " + number(scale) + ")";
  }
  if (states.empty()) states = "every state";
  md << "\n## Basin of attraction (Monte Carlo)\n\n"
     << o.starts << " starts x* + δ, δ uniform and independent per state within " << spread
     << " (seed " << o.seed << "), each iterated up to " << o.strides
     << " strides and classified by the tail of its trajectory. Distances are scaled ∞-norms over "
     << states << ". Returned: the last state within " << number(o.return_tolerance)
     << " of x* (or at two consecutive strides, which ends the start). Periodic: the smallest "
        "period k ≤ "
     << o.period_max << " whose last two periods repeat within " << number(o.recurrence_tolerance)
     << "; starts whose last k states match (up to a shift, within twice that) are one orbit. "
        "Wandering: neither. Fell: a stride failed. Intervals: Wilson score, 95 %.\n\n"
     << "| class | starts | fraction | 95 % interval | representative start |"
     << (replay ? " replay |" : "") << "\n|---|---|---|---|---|" << (replay ? "---|" : "") << "\n";
  for (const OutcomeClass& c : outcomeClasses(b, speed_state)) {
    md << "| " << c.name << ": " << c.description << " | " << c.share.successes << " of "
       << c.share.trials << " | " << number(c.share.fraction, "%.3f") << " | ["
       << number(c.share.lower, "%.3f") << ", " << number(c.share.upper, "%.3f") << "] | #"
       << c.representative << ": " << offsetsText(b, c.representative) << " |";
    if (replay) md << " " << replay(c) << " |";
    md << "\n";
  }
  if (!b.falls.empty()) {
    md << "\n| fall kind | starts | first reason |\n|---|---|---|\n";
    for (const FallKind& f : b.falls)
      md << "| " << f.kind << " | " << f.share.successes << " | " << f.example << " |\n";
  }
  if (b.stopped) md << "\nStopped before every start ran: the starts not run count as fell (stopped).\n";
  if (!plot_png.empty()) md << "\n![basin, Monte Carlo](" << plot_png << ")\n";
  return md.str();
}

std::string attractorBasinCsv(const AttractorBasin& b, const std::string& speed_state) {
  const std::vector<std::string> class_of = startClassNames(b, outcomeClasses(b, speed_state));
  std::ostringstream out;
  out << std::setprecision(17) << "index,";
  for (const StartSpread& s : b.options.spread) out << s.state << ",";
  out << "outcome,class,period,strides,distance,recurrence,nearest_period,failure\n";
  for (const BasinStart& s : b.starts) {
    out << s.index << ",";
    for (double v : s.offsets) out << v << ",";
    out << toString(s.outcome) << "," << class_of[static_cast<std::size_t>(s.index)] << ","
        << s.period << "," << s.strides << "," << s.distance << "," << s.recurrence << ","
        << s.nearest_period << "," << common::csvQuoted(s.failure) << "\n";
  }
  return out.str();
}

std::string writeAttractorBasinPlot(const AttractorBasin& b, const std::string& x_state,
                                    const std::string& y_state, const std::string& dir,
                                    const std::string& stem, const std::string& title,
                                    const std::string& speed_state) {
  const auto axis = [&](const std::string& name) {
    for (std::size_t a = 0; a < b.options.spread.size(); ++a)
      if (b.options.spread[a].state == name) return static_cast<int>(a);
    return -1;
  };
  const int ax = axis(x_state), ay = y_state.empty() ? -1 : axis(y_state);
  if (ax < 0 || (!y_state.empty() && ay < 0))
    return "plot axes '" + x_state + "', '" + y_state + "' must be spread states";
  const std::vector<OutcomeClass> classes = outcomeClasses(b, speed_state);
  const std::vector<std::string> class_of = startClassNames(b, classes);
  std::ostringstream data;
  data << std::setprecision(17) << "# offset of " << x_state << ", offset of "
       << (y_state.empty() ? "(none)" : y_state) << ", class index\n";
  for (const BasinStart& s : b.starts) {
    int c = 0;
    while (classes[static_cast<std::size_t>(c)].name != class_of[static_cast<std::size_t>(s.index)]) ++c;
    data << s.offsets[static_cast<std::size_t>(ax)] << " "
         << (ay < 0 ? 0.0 : s.offsets[static_cast<std::size_t>(ay)]) << " " << c << "\n";
  }
  // Fixed colours for the fixed classes; the orbits take a qualitative
  // palette (ColorBrewer's Dark2 without its orange and green, blue first),
  // neighbours far apart in hue.
  static const char* kOrbitColours[] = {"#4575b4", "#e7298a", "#a6761d", "#7570b3", "#66a61e", "#666666"};
  // The figure writer's conventions (common/gnuplot.h): files named without
  // a folder, keys outside, strings quoted.
  const std::string dat = common::gnuplotQuoted(stem + ".dat");
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set title " << common::gnuplotQuoted(title) << "\n"
     << "set xlabel " << common::gnuplotQuoted("offset of " + x_state) << "\n"
     << "set ylabel " << common::gnuplotQuoted(y_state.empty() ? "" : "offset of " + y_state) << "\n"
     << "set grid\nset key outside below horizontal\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\nplot ";
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const OutcomeClass& k = classes[c];
    const std::string colour = k.name == "returned"    ? "#1a9850"
                               : k.name == "wandering" ? "#fdae61"
                               : k.name == "fell"      ? "#d73027"
                                                       : kOrbitColours[k.orbit % 6];
    gp << (c ? ", \\\n  " : "") << dat << " u 1:($3==" << c << "?$2:1/0) w p pt 7 ps 1.2 lc rgb '"
       << colour << "' t " << common::gnuplotQuoted(k.name + " (" + std::to_string(k.share.successes) + ")");
  }
  gp << "\n";
  common::Figure fig;
  fig.stem = stem;
  fig.data = data.str();
  fig.body = gp.str();
  fig.width = 750;
  fig.height = 650;
  return common::writeFigure(fig, dir);
}

}  // namespace hoptune::poincare
