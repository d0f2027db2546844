#pragma once
/// @file
/// Monte-Carlo basin of a gait with attractor classification: where do
/// random starts around the section point x* end up?
///
/// N starts x0 = x* + δ, with δ drawn independently per state from the
/// stated spread (uniform on [−w, w] for each spread state, zero for the
/// others). Start i draws from its own engine, seeded from (seed, i) only,
/// so start i is the same whatever N, the thread count or the schedule, and
/// the first n starts of a larger run are those of a run with N = n.
///
/// Each start is iterated up to K = `strides` times and classified by the
/// tail of its trajectory x_0 … x_K. Distances are scaled ∞-norms over the
/// distance states, |a − b| = max_i |a_i − b_i| / scale_i:
/// - fell: a stride failed (the map's reason is kept);
/// - returned: the last state is within `return_tolerance` of x*. A start
///   that is within it at two consecutive strides stops there early (a
///   periodic orbit other than x* cannot pass within the tolerance of x*
///   twice in a row unless it is x* to that tolerance);
/// - periodic: the smallest k ≤ `period_max` for which the last two periods
///   repeat, |x_j − x_{j−k}| ≤ `recurrence_tolerance` for every
///   j = K − k … K (this needs K ≥ 2k, so K ≥ 2·period_max is required).
///   The orbit is the last k states, its mean their mean (which does not
///   depend on where on the orbit the start ended);
/// - wandering: none of these after K strides.
/// A slowly converging start can meet the recurrence test with k = 1 before
/// it is within the return tolerance (per-stride step (1 − ρ)·d at distance
/// d); keep `recurrence_tolerance` well below (1 − ρ)·`return_tolerance`,
/// or such starts are reported as a period-1 orbit next to x* (the report
/// gives each orbit's distance from x*, which shows it).
///
/// Periodic outcomes are grouped into orbits: two starts are on the same
/// orbit when they have the same k and their last k states match, up to a
/// cyclic shift, within 2 × `recurrence_tolerance` (each start's tail is
/// within the tolerance of the orbit, so two tails of one orbit are within
/// twice of each other). Groups are formed in start order, so they do not
/// depend on threads either.
///
/// Fractions come with Wilson score intervals (wilsonInterval). Analysis
/// only; markdown, JSON, CSV and the plot are separate functions below.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "poincare/map_pool.h"

namespace hoptune::poincare {

/// A proportion k/n and its two-sided Wilson score interval (E. B. Wilson,
/// J. Am. Stat. Assoc. 22 (1927) 209–212; R. G. Newcombe, Stat. Med. 17
/// (1998) 857–872, method 3). n = 0 gives p = 0 and the interval [0, 1].
struct Proportion {
  int successes = 0;
  int trials = 0;
  double fraction = 0;  ///< k/n.
  double lower = 0;     ///< Lower end of the interval, in [0, 1].
  double upper = 1;     ///< Upper end, in [0, 1].
};

/// The 95 % two-sided normal quantile, Φ⁻¹(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval of k successes in n trials at quantile z:
/// (p + z²/2n ± z √(p(1−p)/n + z²/4n²)) / (1 + z²/n). Throws
/// std::invalid_argument unless 0 ≤ k ≤ n and z > 0.
Proportion wilsonInterval(int successes, int trials, double z = kZ95);

/// Starts of one state are drawn uniformly on [−half_width, half_width]
/// around x*.
struct StartSpread {
  std::string state;
  double half_width = 0;  ///< [unit of the state], > 0 and finite.
};

/// Parses "z=0.01,xd=0.1,phi=0.05" into spreads (order kept). Throws
/// std::invalid_argument naming the bad item (no '=', an empty name, a value
/// that is not a positive finite number, a repeated state).
std::vector<StartSpread> parseSpread(const std::string& text);
/// The inverse of parseSpread (shortest round-trip numbers).
std::string formatSpread(const std::vector<StartSpread>& spread);

struct AttractorBasinOptions {
  int starts = 64;                  ///< N, ≥ 1.
  std::uint64_t seed = 1;           ///< Seed of the starts.
  std::vector<StartSpread> spread;  ///< ≥ 1 state, each once.
  int strides = 16;                 ///< K, ≥ 2·period_max.
  int period_max = 8;               ///< Longest period looked for, ≥ 1.
  /// Returned: scaled distance from x* at or below this. Chosen default:
  /// 5 % of the scales, the grid basin's record setting for Kenken.
  double return_tolerance = 0.05;
  /// Periodic: scaled recurrence residual at or below this. Chosen default:
  /// a fifth of the return tolerance (see the note on slow convergence).
  double recurrence_tolerance = 0.01;
  /// States the distances are measured over; empty: all.
  std::vector<std::string> distance_states;
};

enum class Outcome { kReturned, kPeriodic, kWandering, kFell };
/// "returned", "periodic", "wandering", "fell".
const char* toString(Outcome outcome);

/// What the tail of one trajectory says (classifyTrajectory).
struct TailClass {
  Outcome outcome = Outcome::kWandering;
  int period = 0;           ///< k, for kPeriodic.
  double distance = 0;      ///< Scaled distance of the last state from x*.
  /// kPeriodic: the residual of the period-k test. kWandering: the smallest
  /// residual over k ≤ period_max, at k = nearest_period (how far from
  /// periodic it is, e.g. a noisy period-4 orbit just above the tolerance).
  double recurrence = 0;
  int nearest_period = 0;
};

/// Classifies x_0 … x_K of a trajectory that did not fail (the rules in the
/// file comment, without the early stop). `distance_index` lists the
/// coordinates measured; `inv_scale` is 1/scale per coordinate.
TailClass classifyTrajectory(const std::vector<::Eigen::VectorXd>& states,
                             const ::Eigen::VectorXd& fixed_point,
                             const ::Eigen::VectorXd& inv_scale,
                             const std::vector<int>& distance_index, int period_max,
                             double return_tolerance, double recurrence_tolerance);

struct BasinStart {
  int index = 0;
  std::vector<double> offsets;  ///< One per spread state [unit of the state].
  ::Eigen::VectorXd x0;         ///< x* + offsets.
  Outcome outcome = Outcome::kWandering;
  int period = 0;               ///< k, for kPeriodic.
  int orbit = -1;               ///< Index into AttractorBasin::orbits, for kPeriodic.
  int strides = 0;              ///< Strides simulated (up to the failed one).
  double distance = 0;          ///< Scaled distance of the last state reached from x*.
  std::vector<double> distances;  ///< Scaled distance from x* of x_0 … x_last (a slow approach or a drift shows here).
  double recurrence = 0;        ///< Residual of the period test (TailClass::recurrence).
  int nearest_period = 0;       ///< For kWandering: TailClass::nearest_period.
  std::string failure;          ///< The map's reason, for kFell.
};

/// One periodic orbit other than the gait, as its first start found it.
struct PeriodicOrbit {
  int period = 0;                           ///< k.
  std::vector<::Eigen::VectorXd> states;    ///< The representative's last k states.
  std::vector<double> periods;              ///< Their k stride periods [s].
  ::Eigen::VectorXd mean;                   ///< Mean of `states`.
  ::Eigen::VectorXd min, max;               ///< Per coordinate over `states`.
  double distance_from_fixed_point = 0;     ///< Smallest scaled distance of a state from x*.
  int representative = -1;                  ///< Index of its first start.
  Proportion share;                         ///< Starts on it out of N.
};

/// A group of falls with the same kind of reason (the reason up to its
/// first ':' or '('), e.g. "fell" or "controller not in SWING at the apex".
struct FallKind {
  std::string kind;
  std::string example;     ///< The representative's full reason.
  int representative = -1;
  Proportion share;
};

struct AttractorBasin {
  AttractorBasinOptions options;
  std::vector<std::string> names;  ///< Coordinate names of the map.
  ::Eigen::VectorXd scales;
  ::Eigen::VectorXd fixed_point;
  std::vector<BasinStart> starts;  ///< In index order.
  std::vector<PeriodicOrbit> orbits;  ///< In order of (period, first start).
  std::vector<FallKind> falls;        ///< In order of first start.
  Proportion returned, periodic, wandering, fell;  ///< Each out of N.
  int returned_representative = -1, wandering_representative = -1;
  bool stopped = false;  ///< A stop request ended it: starts not run count as fell ("stopped: …").
};

/// Runs the starts in parallel on the pool (phase "basin starts") and
/// classifies them. Throws std::invalid_argument for bad options (an
/// unknown or repeated spread state, N < 1, period_max < 1, K < 2·period_max,
/// a tolerance that is not positive and finite, an unknown distance state) or
/// a fixed point of the wrong size.
AttractorBasin estimateAttractorBasin(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                                      const AttractorBasinOptions& options);

/// The offsets of start `index` (uniform draws from its own engine).
std::vector<double> startOffsets(std::uint64_t seed, int index,
                                 const std::vector<StartSpread>& spread);

/// One outcome class of a basin for reports and replay files: "returned",
/// "period<k>" (a second orbit of the same k: "period<k>_2", …),
/// "wandering", "fell"; each with its share and representative start.
struct OutcomeClass {
  std::string name;
  std::string description;  ///< e.g. "period 4, mean xd 0.97, xd 0.78 … 1.16".
  Proportion share;
  int representative = -1;
  int orbit = -1;  ///< Index into orbits, or −1.
};
/// Classes with at least one start, in report order. `speed_state` names the
/// coordinate whose orbit mean and range the descriptions give ("" : none).
std::vector<OutcomeClass> outcomeClasses(const AttractorBasin& basin,
                                         const std::string& speed_state = "");

/// JSON of the options, counts with intervals, orbits, fall kinds, classes
/// and every start (offsets, outcome, period, orbit, strides, distance and
/// its trajectory, recurrence, failure).
nlohmann::json toJson(const AttractorBasin& basin, const std::string& speed_state = "");

/// A markdown section ("## Basin of attraction (Monte Carlo)"): the
/// distribution, the rules, a table of classes with counts, fractions and
/// 95 % intervals and representative starts, the fall kinds. `replay`
/// (optional) gives the command that replays a class's representative, from
/// the class name.
std::string attractorBasinMarkdown(const AttractorBasin& basin, const std::string& speed_state,
                                   const std::string& plot_png,
                                   const std::function<std::string(const OutcomeClass&)>& replay = {});

/// CSV: index, one column per spread state (offset), outcome, class, period,
/// strides, distance, recurrence, nearest_period, failure (quoted).
std::string attractorBasinCsv(const AttractorBasin& basin, const std::string& speed_state = "");

/// Plots the starts on two spread states (offsets; one when `y_state` is
/// empty), one colour per class, as a figure of common/gnuplot.h:
/// <dir>/<stem>.png and .svg beside its .gp and .dat. Returns "" or why no
/// plot was made (gnuplot missing, an axis not among the spread states).
std::string writeAttractorBasinPlot(const AttractorBasin& basin, const std::string& x_state,
                                    const std::string& y_state, const std::string& dir,
                                    const std::string& stem, const std::string& title,
                                    const std::string& speed_state = "");

}  // namespace hoptune::poincare
