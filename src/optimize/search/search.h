#pragma once
/// @file
/// A simulator-independent search layer: one entry point, runSearch(), over
/// derivative-free local and global NLopt algorithms, CMA-ES (SimTK) and a
/// finite-difference Ipopt refinement. It knows nothing about Kenken.
///
/// Conventions shared by every algorithm:
/// - The search space is the normalized box u ∈ [0,1]^n. The caller maps u to
///   physical values (linear or logarithmic scales) inside its evaluator.
///   Every candidate handed to the evaluator lies in the box.
/// - Inequality constraints g_i(u) <= 0 mean feasible. Algorithms without
///   native constraint support minimize the penalized objective
///   f(u) + w·Σ_i max(0, g_i(u))² (w = Settings::penalty_weight).
/// - The evaluation budget is counted exactly, candidate by candidate, and is
///   never exceeded.
/// - A run is deterministic: the same Problem, Settings and a deterministic
///   evaluator give a bitwise identical Result and the same sequence of
///   batches, whatever the evaluator does inside a batch (serial or OpenMP).
///   Stochastic algorithms draw only from Settings::seed.
/// - The evaluator and the observer are always called on the thread that
///   called runSearch(), one batch at a time.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hoptune::optimize::search {

/// The outcome of evaluating one candidate.
struct Evaluation {
  /// Objective to minimize. Must be finite: the caller gives a failed
  /// candidate a large finite penalty rather than NaN or infinity.
  double objective = 0;
  /// Constraint values, g_i(u) <= 0 feasible; exactly Problem::num_constraints
  /// entries, each finite.
  std::vector<double> constraints;
  /// True if the candidate's simulation failed (reported, not interpreted:
  /// the penalty is already in `objective` and `constraints`).
  bool failed = false;
};

/// Evaluates a batch of candidates (each of size Problem::dimension, in
/// [0,1]^n) and returns one Evaluation per candidate, in the same order. It may
/// evaluate the candidates in parallel, but each result must depend only on
/// its candidate. Exceptions it throws end the search and propagate out of
/// runSearch().
using BatchEvaluator =
    std::function<std::vector<Evaluation>(const std::vector<std::vector<double>>& candidates)>;

/// Called after every evaluated batch with the candidates and their results
/// (progress lines, checkpoints). Exceptions it throws end the search.
using BatchObserver = std::function<void(const std::vector<std::vector<double>>& candidates,
                                         const std::vector<Evaluation>& results)>;

/// What to minimize.
struct Problem {
  /// Number of normalized variables n, >= 1 (CMA-ES needs >= 2).
  int dimension = 0;
  /// Number of inequality constraints m, >= 0.
  int num_constraints = 0;
  /// Starting point, n values in [0,1]. DIRECT-L ignores it; the global
  /// NLopt methods use it as one member of their initial population.
  std::vector<double> initial;
  /// The evaluator; must be set.
  BatchEvaluator evaluate;
};

/// Options of the Ipopt refinement ("ipopt").
struct IpoptSettings {
  /// Finite-difference step in normalized units, in (0, 0.5). Our choice; a
  /// simulation objective with integrator noise may need a larger one.
  double fd_step = 1e-4;
  /// Central differences (2 evaluations per interior coordinate, error O(h²));
  /// false selects forward differences (1 per coordinate, error O(h)), half
  /// the cost but too inaccurate for curved valleys such as Rosenbrock's.
  bool central_differences = true;
  /// Ipopt's max_iter, >= 0; 0 derives it from the evaluation budget (one
  /// trial point plus one gradient batch per iteration).
  int max_iterations = 0;
  /// Ipopt's convergence tolerance `tol` (scaled NLP error), > 0.
  double tolerance = 1e-6;
};

/// How to search.
struct Settings {
  /// Algorithm name, one of supportedAlgorithms().
  std::string algorithm = "bobyqa";
  /// Hard budget of candidate evaluations, >= 1; counted exactly and never
  /// exceeded. CMA-ES evaluates whole generations, so it uses
  /// floor(max_evaluations / population) · population of it and needs at
  /// least one generation.
  int max_evaluations = 1000;
  /// Seed of every stochastic choice (NLopt's CRS2, ISRES, ESCH; CMA-ES).
  std::uint64_t seed = 1;
  /// Initial step in normalized units, in (0, 1]: NLopt's initial simplex or
  /// trust-region size for the local methods, σ0 for CMA-ES.
  double initial_step = 0.1;
  /// Population size for cmaes, isres, esch, crs2; 0 selects the algorithm's
  /// default (CMA-ES: 4 + floor(3 ln n)). CMA-ES needs >= 2.
  int population = 0;
  /// Absolute tolerance on the variables in normalized units, >= 0 (0 off):
  /// NLopt xtol_abs, CMA-ES stopTolX.
  double x_tolerance = 1e-4;
  /// Tolerance on the objective, >= 0 (0 off): NLopt ftol_rel (relative),
  /// CMA-ES stopTolFun (absolute range of recent objective values).
  double f_tolerance = 1e-6;
  /// A candidate is feasible when every g_i <= constraint_tolerance, >= 0.
  /// Also NLopt's constraint tolerance and Ipopt's constr_viol_tol.
  double constraint_tolerance = 1e-6;
  /// Penalty weight w >= 0 for algorithms without constraint support.
  double penalty_weight = 1e3;
  /// Options used only by "ipopt".
  IpoptSettings ipopt;
};

/// The outcome of a search.
struct Result {
  /// Best candidate evaluated, in [0,1]^n: a feasible candidate beats an
  /// infeasible one; among feasible ones the lower objective wins, among
  /// infeasible ones the lower Σ max(0, g_i)²; the first evaluated wins ties.
  /// The initial point if nothing was evaluated.
  std::vector<double> best;
  /// Objective of `best` (not penalized); +infinity if nothing was evaluated.
  double best_objective = 0;
  /// Constraint values at `best`.
  std::vector<double> best_constraints;
  /// Whether `best` is feasible (every g_i <= Settings::constraint_tolerance).
  bool feasible = false;
  /// Candidates evaluated, <= Settings::max_evaluations.
  int evaluations = 0;
  /// Batches evaluated (calls of the evaluator).
  int batches = 0;
  /// Evaluations whose `failed` flag was set.
  int failed_evaluations = 0;
  /// True if the search stopped because the budget was used up.
  bool budget_exhausted = false;
  /// Why the search stopped, as "<library>: <reason>", e.g.
  /// "nlopt: XTOL_REACHED" or "ipopt: Solve_Succeeded".
  std::string stop_reason;
};

/// One entry of supportedAlgorithms().
struct AlgorithmInfo {
  /// The name to put in Settings::algorithm.
  std::string name;
  /// One-line description.
  std::string description;
  /// True if the algorithm handles constraints natively (else: penalty).
  bool native_constraints = false;
};

/// Runs the search. Throws std::invalid_argument for an invalid Problem or
/// Settings, std::runtime_error if the evaluator breaks its contract (wrong
/// sizes, non-finite values), and rethrows what the evaluator or the observer
/// throws; nothing is evaluated after such an exception.
///
/// Threads: runs may go on in several threads at once, each deterministic.
/// Runs of "ipopt" are serialized by a global mutex (MUMPS in Ipopt 3.11 is
/// not thread-safe); a binary that links this library must not also use
/// SimTK::Optimizer(InteriorPoint). "cmaes" starts λ helper threads of its
/// own that only wait (see cmaes_search.cc), needs a writable working
/// directory, and removes the c-cmaes files actparcmaes.par and errcmaes.err
/// from it if the run created them.
Result runSearch(const Problem& problem, const Settings& settings,
                 const BatchObserver& on_batch = {});

/// The algorithms runSearch() accepts, in a fixed order.
std::vector<AlgorithmInfo> supportedAlgorithms();

}  // namespace hoptune::optimize::search
