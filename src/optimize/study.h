#pragma once
/// @file
/// An optimization study: which FSM parameters to tune and within which
/// bounds, the scenario each candidate is simulated in, the objective terms
/// and their weights, the constraints, the search algorithm with its seed
/// and budget, and the acceptance criteria `hoptune check` keeps verifying.
///
/// A study is data: one YAML file under studies/ (format in
/// docs/studies.md). Loading is strict, like the parameter and model files:
/// unknown, missing or duplicate keys and out-of-range values are refused
/// with a StudyError that names the file, the key, the value and the valid
/// values. Every field below has its default in-class (the one source of
/// truth), and `toYaml` writes the resolved study with every default filled
/// in, which is what a results folder records.
///
/// All values SI (docs/conventions.md).

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "sim/disturbance.h"
#include "poincare/attractor_basin.h"
#include "optimize/library_transition.h"
#include "sim/kenken_model.h"
#include "sim/model_params.h"

namespace hoptune::optimize {

class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One tuned controller parameter.
struct TunedParameter {
  std::string key;        ///< An FsmParams key (kFsmParamFields), not a 0/1 switch.
  double lower = 0;       ///< Bound, inside the key's valid range.
  double upper = 0;       ///< Bound, > lower, inside the key's valid range.
  double initial = 0;     ///< Start value in [lower, upper]; default: the start set's value.
  bool log_scale = false; ///< Search log(value) (needs lower > 0).
};

/// Random perturbations of the model and the initial condition: an ensemble
/// member draws each perturbed quantity uniformly within ±its half-width.
struct EnsembleSpec {
  int members = 0;                 ///< 0: nominal model only; [0, 64].
  std::uint64_t seed = 1;          ///< Seed of the member draws.
  bool include_nominal = true;     ///< Member 0 is the unperturbed model.
  enum class Reduce { kMean, kWorst } reduce = Reduce::kMean;  ///< Over members.
  /// Relative half-widths by model field "section.key" (e.g. 0.1 = ±10 %).
  std::map<std::string, double> relative;
  double drop_height = 0;          ///< Absolute half-width of the drop height [m].
  double forward_speed = 0;        ///< Absolute half-width of the initial ẋ [m/s].
};

/// The objective: a weighted sum of terms, each in the unit given (weights
/// convert them to a dimensionless cost). A weight of 0 switches a term off.
struct ObjectiveSpec {
  /// RMS over the scored hops of (per-hop speed − ẋ_d) [m/s].
  double speed_error = 10.0;
  /// |mean period − period_target| [s].
  double period = 0.0;
  double period_target = 0.5;
  /// |mean apex hip height − apex_target| [m].
  double apex_height = 0.0;
  double apex_target = 0.55;
  /// Pitch excursion over the scored hops, max φ − min φ [rad].
  double pitch = 1.0;
  /// Hop-to-hop variation over the scored hops: RMS of the change of the
  /// per-hop speed [m/s] plus RMS of the change of the per-hop pitch peak
  /// [rad]; zero for a period-one gait, so it rewards a limit cycle the
  /// Poincaré analysis can find.
  double hop_variation = 0.0;
  /// Cost of transport over the scored hops [-] (sim/gait_metrics.h).
  double cost_of_transport = 0.0;
  /// Supply energy per hop over the scored hops [kJ] (for vertical hopping,
  /// where the cost of transport is meaningless).
  double energy_per_hop = 0.0;
  /// Spectral radius of the apex return map at the gait (Poincaré library),
  /// computed for candidates that did not fall. Expensive: about 40 strides.
  double stability = 0.0;
  /// Cost of a candidate that fell at t: fall_penalty·(2 − t/duration), so
  /// that surviving longer is always better and any fall is worse than any
  /// gait whose cost is below fall_penalty.
  double fall_penalty = 100.0;
};

/// Settings of the stability term and of the best set's stability report.
struct StabilitySpec {
  double accuracy = 1e-9;   ///< Integrator accuracy of the map, [1e-12, 1e-6].
  int settle = 12;          ///< Apexes simulated before the Jacobian, [1, 200].
  double epsilon = 1e-5;    ///< Relative finite-difference step, [1e-8, 1e-2].
  int newton = 2;           ///< Newton iterations of the report (the term uses 0), [0, 20].
  /// Spectral radius charged when the gait has no period-one cycle (the
  /// settled apex state still moves by more than `residual_max`) [-].
  double no_cycle_radius = 2.0;
  double residual_max = 1e-3;  ///< Scaled ∞-norm of P(x) − x, (0, 1].
  /// How the best set's report and `hoptune check` get the multipliers:
  /// kNewton or kRegression (gait_stability.h). With kRegression the
  /// recorded radius has a bootstrap interval, and acceptance's
  /// spectral_radius_max is applied to its upper end.
  StabilityMethod method = StabilityMethod::kNewton;
  int orbit = 8;  ///< Strides averaged for the regression's centre, [2, 200].
  poincare::RegressionOptions regression = GaitStabilityOptions::kenkenRegressionDefaults();
  /// `amplitude` given as an ascending list: the ladder of
  /// GaitStabilityOptions::amplitudes (empty: regression.amplitude alone).
  std::vector<double> amplitudes;
  /// GaitStabilityOptions::pairs_undecided: pairs of a second cloud when the
  /// first leaves the interval around 1 (0: off; else above `pairs`).
  int pairs_undecided = 0;
  /// GaitStabilityOptions::stop_without_cycle of the report and the check:
  /// end an analysis that finds no period-one cycle there, saying so.
  bool stop_without_cycle = true;
};

/// The Monte-Carlo basin of each speed's best set, run in the report phase
/// after its stability report and written beside it (optimize/gait_basin.h:
/// basin_mc.csv, the basin_mc figure, replayable starts, a section of
/// stability.md, "basin_monte_carlo" in stability.json). Off unless
/// `starts` > 0. The starts are seeded per index, so the first n of them are
/// those of a run with n starts: `hoptune check` re-runs the first
/// `check_starts` and compares them start by start with the record.
struct BasinSpec {
  int starts = 0;             ///< Random starts per speed; 0: no basin, [0, 100000].
  std::uint64_t seed = 1;     ///< Seed of the starts.
  /// Uniform half-widths of the start offsets around the section point
  /// [unit of the state] ("z=0.01,xd=0.1,phi=0.05,phid=0.5" in the file).
  std::vector<poincare::StartSpread> spread = poincare::parseSpread("z=0.01,xd=0.1,phi=0.05,phid=0.5");
  int strides = 16;           ///< Strides per start, ≥ 2·period_max, [2, 400].
  int period_max = 8;         ///< Longest other periodic orbit looked for, [1, 50].
  /// Returned: every distance state within this fraction of its scale of
  /// the section point (the command's --basin-tolerance) (0, 1].
  double return_tolerance = 0.01;
  /// Periodic: the recurrence residual at or below this (--basin-recurrence) (0, 1].
  double recurrence = 0.01;
  /// With M > 0 the returned tolerance is raised to M × the gait's own
  /// excursion over 8 unperturbed strides when that is larger
  /// (optimize::runGaitBasin); 0: return_tolerance as given, [0, 100].
  double envelope_margin = 0;
  std::vector<std::string> plot_axes{"xd", "z"};  ///< Spread states of the figure's axes.
  /// Section states the distances (returned, recurrence) are measured over;
  /// empty: the plant's positions and rates (kenkenBasinDistanceStates()).
  std::vector<std::string> states;
  /// Starts `hoptune check` re-runs (the first ones); 0: all, [0, starts].
  int check_starts = 0;
  /// The options of poincare::estimateAttractorBasin with `starts` starts.
  poincare::AttractorBasinOptions options(int starts) const;
};

/// Inequality constraints on each scenario's result (a fallen candidate
/// violates all of them). Infinite = not constrained. Units of g: 0.1 rad
/// for angles, 1 mA for currents, 0.1 m/s for speeds, 0.1 for the radius.
struct ConstraintSpec {
  double pitch_max = 1e300;      ///< Max pitch over the scored hops ≤ [rad].
  double pitch_min = -1e300;     ///< Min pitch over the scored hops ≥ [rad].
  double leg_angle_max = 1e300;  ///< |θ_f| of every commanded touchdown ≤ [rad].
  double current_max = 1e300;    ///< i_c, i1_max and i2_max ≤ [A].
  double speed_rms_max = 1e300;  ///< RMS per-hop speed error ≤ [m/s] (tracking).
  /// Spectral radius of the apex map ≤ (computed as for the stability term,
  /// on the first scenario of each speed; expensive) [-].
  double spectral_radius_max = 1e300;
  int count() const;             ///< Number of active (finite) constraints.
};

struct AlgorithmSpec {
  std::string name = "cmaes";   ///< See search::supportedAlgorithms().
  int max_evaluations = 48;     ///< Candidate evaluations, [1, 100000].
  std::uint64_t seed = 1;
  double initial_step = 0.15;   ///< In normalized units (bounds → [0, 1]), (0, 1].
  int population = 0;           ///< 0: the algorithm's default.
  double x_tolerance = 1e-4;
  double f_tolerance = 1e-6;
  double penalty_weight = 1e3;  ///< Constraint penalty for unconstrained algorithms.
  double fd_step = 0.02;        ///< Ipopt finite-difference step (normalized), (0, 0.5).
};

/// A push-recovery criterion of `hoptune check` (docs/studies.md): at each
/// speed the best set, run for the acceptance duration with `push`, must not
/// fall, and from `recovery_hops` hops after the push on, every hop's speed
/// must be within `speed_tolerance` of ẋ_d, over at least `judged_hops` hops.
struct PushRecoverySpec {
  sim::Push push = sim::standardPush();  ///< Default: the standard push.
  int recovery_hops = 8;         ///< Hops allowed to recover, [0, 100].
  double speed_tolerance = 0.1;  ///< |hop speed − ẋ_d| ≤ on every judged hop [m/s], [1e-6, 3].
  int judged_hops = 4;           ///< Fewest hops judged after the recovery, [1, 100].
};

/// What `hoptune check` verifies on the committed best set.
struct AcceptanceSpec {
  double duration = 20.0;             ///< Re-simulated duration [s].
  /// Speeds up to this one must not fall within `duration` (a gait library
  /// states the highest speed it reaches); above it a fall is reported but
  /// accepted, and the other criteria are not applied [m/s].
  double no_fall_up_to = 1e300;
  double speed_error_max = 1e300;     ///< |mean speed − ẋ_d| over the scored hops ≤ [m/s].
  double speed_rms_max = 1e300;       ///< RMS per-hop speed error ≤ [m/s].
  double pitch_max = 1e300;           ///< [rad]
  double pitch_min = -1e300;          ///< [rad]
  double period_min = 0, period_max = 1e300;  ///< Mean hop period band [s].
  double spectral_radius_max = 1e300; ///< Checked only if finite.
  /// Speeds of the study at which spectral_radius_max is not required: the
  /// radius is still reported and must still reproduce, but the study makes
  /// no stability claim there (a library speed whose interval contains 1).
  std::vector<double> spectral_radius_except;
  bool radiusRequiredAt(double speed) const;
  /// Push-recovery criteria, each checked at every speed (empty: none).
  std::vector<PushRecoverySpec> push_recovery;
  /// Measures of the acceptance run on which the best set must do better
  /// (lower) than the study's start set, at every speed where neither is
  /// excused by no_fall_up_to: "speed_rms" (tracking), "hop_variation"
  /// (steadiness), "pitch" (excursion). A start set that falls is beaten by
  /// a best set that does not. Empty: not required.
  std::vector<std::string> beat_start;
  /// A criterion a speed of a library is known not to meet, with what
  /// limits it: `hoptune check` still computes its row, but shows a failing
  /// row as a warning ("known shortfall") instead of a failure, and
  /// library.md lists every stated shortfall with its reason. Reproduction
  /// rows are never excused.
  struct Shortfall {
    double speed = 0;
    /// Of "speed_error", "push_recovery", "basin", "spectral_radius".
    std::vector<std::string> criteria;
    std::string reason;
  };
  std::vector<Shortfall> shortfall;
  /// The shortfall stated at `speed`, or nullptr.
  const Shortfall* shortfallAt(double speed) const;
  /// Fraction of the recorded basin's starts (basin.starts) that must have
  /// returned to the gait; 0: not required, [0, 1].
  double basin_returned_min = 0;
  /// The same for the first basin.check_starts starts that `hoptune check`
  /// re-runs (a smaller sample may state a lower bound); 0: not required.
  double basin_check_returned_min = 0;
  /// A recorded number reproduces if |now − recorded| ≤ abs + rel·|recorded|.
  double reproduce_abs = 1e-6;
  double reproduce_rel = 1e-6;
  /// A gait library's speed-transition run (library_transition.h).
  TransitionSpec transition;
};

struct Study {
  std::string file;           ///< Where it was read from (for messages).
  std::string name;           ///< [a-z0-9_-]+; results go to results/<name>/.
  std::string description;
  std::string model_file = "studies/models/kenken.yaml";
  std::string start_file = "studies/fsm_baseline.yaml";  ///< Untuned keys and initial values.
  std::vector<TunedParameter> parameters;
  std::vector<double> speeds{1.0};  ///< Desired speeds; one tuned set per speed (gait library).
  bool warm_start = true;     ///< Each speed of a library starts from the previous speed's best.
  /// A gait library's results folder: each speed's search starts from the
  /// tuned values of its best set there (DIR/v_<speed>/best_params.yaml),
  /// instead of warm_start's or the start set's (empty: off). Every speed
  /// must have a set there whose tuned values lie within the bounds.
  std::string start_library;
  double duration = 10.0;     ///< Simulated per scenario [s], [1, 120].
  sim::InitialCondition initial;  ///< Drop from initial.drop_height.
  int window = 8;             ///< Scored hops (the last `window` of a run), [2, 100].
  EnsembleSpec ensemble;
  ObjectiveSpec objective;
  StabilitySpec stability;
  BasinSpec basin;
  ConstraintSpec constraints;
  AlgorithmSpec algorithm;
  AcceptanceSpec acceptance;
  /// Ensemble used only by the robustness comparison (held-out models).
  EnsembleSpec held_out;
  /// Disturbed scenarios: each adds, at every speed, one scenario on the
  /// nominal model with that push or ground step, scored and reduced with
  /// the ensemble's (candidate_evaluator.h; docs/studies.md).
  std::vector<sim::Disturbance> disturbances;

  /// Whether the candidate evaluator computes a spectral radius: a stability
  /// weight or a radius constraint. Otherwise `stability` only shapes the
  /// best set's report and `hoptune check`.
  bool evaluatorUsesStability() const;
};

/// Reads and validates a study file (the start set and model must load too;
/// their paths are resolved by `resolve`). Throws StudyError.
Study loadStudy(const std::string& path,
                const std::function<std::string(const std::string&)>& resolve = {});
/// Parses a study from YAML text; `origin` names it in messages.
Study parseStudy(const std::string& yaml_text, const std::string& origin,
                 const std::function<std::string(const std::string&)>& resolve = {});
/// The resolved study, every field written.
std::string toYaml(const Study& study);

/// The entry of `study.speeds` within 1e-9 m/s of `v` (a speed named on a
/// command line, or read back from a results folder), or nullptr.
const double* findStudySpeed(const Study& study, double v);
/// `study.speeds` as "0, 0.25, 0.5" (%g), for messages naming the valid speeds.
std::string studySpeedList(const Study& study);

}  // namespace hoptune::optimize
