/// @file
/// CMA-ES through SimTK::Optimizer(CMAES) (Hansen's c-cmaes inside
/// libSimTKmath), with each generation evaluated as ONE batch.
///
/// SimTK's CMAES asks for the objective one point at a time, through
/// OptimizerSystem::objectiveFunc. With its "parallel = multithreading"
/// option and nthreads = λ, its ParallelExecutor runs objectiveFunc for the
/// λ members of a generation concurrently, member i on worker thread i (3.7's
/// executor strides the indices: thread t runs t, t + T, …; with T = λ each
/// thread runs exactly one). That gives the rendezvous used here:
/// - optimize() runs on a driver thread. Each of the λ worker calls of
///   objectiveFunc deposits its point and blocks.
/// - The thread that called runSearch() waits until all λ points of the
///   generation are in, sorts them lexicographically (the arrival order
///   depends on the schedule, the sorted order only on the points), evaluates
///   them as one batch through the caller's BatchEvaluator, and hands each
///   worker its value. The caller can parallelize the batch with OpenMP; the
///   evaluator and the observer run on the caller's thread, never on SimTK's.
/// - The points are sampled before any of them is evaluated and every value
///   goes back to its own member, so the run is bitwise the same however the
///   batch is evaluated, and reproducible from the seed (c-cmaes is seeded
///   and its eigendecomposition timing is disabled with
///   maxTimeFractionForEigendecomposition = 1, as SimTK documents).
/// This relies on the executor running all λ calls at once, as 3.7 does; an
/// executor that ran fewer would make the rendezvous wait forever (the CMA-ES
/// tests would hang rather than pass).
/// Concurrent runs in several threads each own their cmaes_t and rendezvous;
/// c-cmaes shares only static buffers for its messages (its termination test
/// decides on a local pointer), and two concurrent runs matched a serial run
/// in the tests.
/// Alternatives rejected: c-cmaes's ask/tell functions are exported by
/// libSimTKmath but their cmaes_t struct is not in the installed headers;
/// pagmo 2.18's cmaes evaluates its population one fitness call at a time
/// and would need a record-then-replay evolve per generation.
///
/// Budget: c-cmaes evaluates whole generations, so the run is capped at
/// G = floor(max_evaluations / λ) generations (stopMaxFunEvals = G·λ and
/// stopMaxIter = G); the remaining max_evaluations − G·λ are left unused.
///
/// If the evaluator throws, the exception is kept, no further candidate is
/// evaluated, and the current generation receives values below stopFitness
/// (kAbortFitness), which ends c-cmaes at its next termination test; the
/// exception is rethrown once the driver has finished.
///
/// Files: c-cmaes writes its actual parameters to actparcmaes.par in the
/// working directory (Debian's 3.7 does so even at diagnostics level 0), and
/// appends warnings (e.g. "sigma increased due to equal function values",
/// when half a generation gets the same failure penalty) to errcmaes.err
/// there; it exits the process if it cannot open errcmaes.err, so the working
/// directory must be writable. CmaesFileCleanup removes each of the two files
/// after the run if it did not exist before the first of the CMA-ES runs
/// active in the process started; a file that existed is left alone (c-cmaes
/// may have rewritten or appended to it).

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "SimTKmath.h"
#include "optimize/search/algorithms.h"

namespace hoptune::optimize::search {

namespace {

/// Values at or below this end the run (stopFitness); objectives must stay
/// above it, which any finite penalty the caller chooses does.
constexpr double kAbortFitness = -1e300;

/// Hansen's default population size, 4 + floor(3 ln n) (c-cmaes, cmaes.c).
int defaultPopulation(int n) { return 4 + static_cast<int>(3 * std::log(static_cast<double>(n))); }

/// Collects the λ points of a generation from SimTK's worker threads and hands
/// them to the serving thread as one batch.
class PopulationRendezvous {
 public:
  explicit PopulationRendezvous(int lambda) : lambda_(lambda) {}

  /// Worker side: deposits x and blocks until its value is published.
  double submit(std::vector<double> x) {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::size_t slot = arrivals_.size();
    arrivals_.push_back(std::move(x));
    const long generation = generation_;
    if (static_cast<int>(arrivals_.size()) == lambda_) server_.notify_one();
    workers_.wait(lock, [&] { return generation_ != generation; });
    return values_[slot];
  }

  /// Server side: waits for a full generation and returns its points in
  /// arrival order, or returns false once the driver has finished.
  bool waitForGeneration(std::vector<std::vector<double>>& points) {
    std::unique_lock<std::mutex> lock(mutex_);
    server_.wait(lock, [&] { return static_cast<int>(arrivals_.size()) == lambda_ || finished_; });
    if (static_cast<int>(arrivals_.size()) != lambda_) return false;
    points = arrivals_;
    return true;
  }

  /// Server side: publishes one value per arrival and releases the workers.
  void publish(std::vector<double> values_by_arrival) {
    std::lock_guard<std::mutex> lock(mutex_);
    values_ = std::move(values_by_arrival);
    arrivals_.clear();
    ++generation_;
    workers_.notify_all();
  }

  /// Driver side: optimize() has returned (or thrown).
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    server_.notify_one();
  }

 private:
  const int lambda_;
  std::mutex mutex_;
  std::condition_variable server_;
  std::condition_variable workers_;
  std::vector<std::vector<double>> arrivals_;
  std::vector<double> values_;
  long generation_ = 0;
  bool finished_ = false;
};

/// The objective as SimTK sees it: every call goes through the rendezvous.
class RendezvousSystem : public SimTK::OptimizerSystem {
 public:
  RendezvousSystem(int n, PopulationRendezvous& rendezvous)
      : SimTK::OptimizerSystem(n), rendezvous_(rendezvous) {
    setParameterLimits(SimTK::Vector(n, 0.0), SimTK::Vector(n, 1.0));
  }

  int objectiveFunc(const SimTK::Vector& parameters, bool /*new_parameters*/,
                    SimTK::Real& f) const override {
    std::vector<double> x(parameters.size());
    for (int i = 0; i < parameters.size(); ++i) x[i] = parameters[i];
    f = rendezvous_.submit(std::move(x));
    return 0;
  }

 private:
  PopulationRendezvous& rendezvous_;
};

/// Removes the files c-cmaes leaves in the working directory (see the file
/// comment). Runs in several threads share one record: the first to start
/// notes which files exist, the last to finish removes the others.
class CmaesFileCleanup {
 public:
  CmaesFileCleanup() {
    std::lock_guard<std::mutex> lock(mutex());
    State& s = state();
    if (s.active++ == 0) {
      for (std::size_t i = 0; i < kFiles.size(); ++i) {
        std::error_code ec;
        s.existed[i] = std::filesystem::exists(kFiles[i], ec);
      }
    }
  }
  ~CmaesFileCleanup() {
    std::lock_guard<std::mutex> lock(mutex());
    State& s = state();
    if (--s.active == 0) {
      for (std::size_t i = 0; i < kFiles.size(); ++i) {
        std::error_code ec;  // best effort: a failure to remove is not an error
        if (!s.existed[i]) std::filesystem::remove(kFiles[i], ec);
      }
    }
  }
  CmaesFileCleanup(const CmaesFileCleanup&) = delete;
  CmaesFileCleanup& operator=(const CmaesFileCleanup&) = delete;

 private:
  static constexpr std::array<const char*, 2> kFiles = {"actparcmaes.par", "errcmaes.err"};
  struct State {
    int active = 0;
    std::array<bool, 2> existed = {false, false};
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static State& state() {
    static State s;
    return s;
  }
};

/// Indices of `points` in lexicographic order of the points.
std::vector<int> lexicographicOrder(const std::vector<std::vector<double>>& points) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return points[a] < points[b]; });
  return order;
}

}  // namespace

Result runCmaes(const Problem& problem, const Settings& settings, EvaluationLedger& ledger) {
  const int n = problem.dimension;
  if (n < 2) throw std::invalid_argument("runSearch: cmaes needs dimension >= 2 (SimTK CMAES)");
  const int lambda = settings.population > 0 ? settings.population : defaultPopulation(n);
  if (lambda < 2) throw std::invalid_argument("runSearch: cmaes needs population >= 2");
  const int generations = settings.max_evaluations / lambda;
  if (generations < 1) {
    throw std::invalid_argument("runSearch: cmaes needs max_evaluations >= population (" +
                                std::to_string(lambda) + ")");
  }
  // c-cmaes treats seed 0 as "use the clock"; map the 64-bit seed to [1, 2^31 − 1).
  const int seed = 1 + static_cast<int>(settings.seed % 2147483646ULL);

  const CmaesFileCleanup cleanup;
  PopulationRendezvous rendezvous(lambda);
  RendezvousSystem objective(n, rendezvous);
  SimTK::Optimizer optimizer(objective, SimTK::CMAES);
  optimizer.setDiagnosticsLevel(0);
  optimizer.setMaxIterations(generations);
  optimizer.setConvergenceTolerance(settings.f_tolerance);  // stopTolFun
  optimizer.setAdvancedIntOption("popsize", lambda);
  optimizer.setAdvancedRealOption("init_stepsize", settings.initial_step);
  optimizer.setAdvancedIntOption("seed", seed);
  optimizer.setAdvancedRealOption("maxTimeFractionForEigendecomposition", 1.0);
  optimizer.setAdvancedIntOption("stopMaxFunEvals", generations * lambda);
  optimizer.setAdvancedRealOption("stopTolX", settings.x_tolerance);
  optimizer.setAdvancedRealOption("stopFitness", kAbortFitness);
  optimizer.setAdvancedStrOption("parallel", "multithreading");
  optimizer.setAdvancedIntOption("nthreads", lambda);

  std::exception_ptr driver_error;
  std::thread driver([&] {
    try {
      SimTK::Vector x(n);
      for (int i = 0; i < n; ++i) x[i] = problem.initial[i];
      optimizer.optimize(x);
    } catch (...) {
      driver_error = std::current_exception();
    }
    rendezvous.finish();
  });

  std::exception_ptr evaluation_error;
  std::vector<std::vector<double>> arrivals;
  while (rendezvous.waitForGeneration(arrivals)) {
    const std::vector<int> order = lexicographicOrder(arrivals);
    std::vector<double> values(lambda);
    if (!evaluation_error) {
      std::vector<std::vector<double>> batch;
      batch.reserve(lambda);
      for (int k : order) batch.push_back(arrivals[k]);
      try {
        const std::vector<Evaluation> results = ledger.evaluate(std::move(batch));
        for (int k = 0; k < lambda; ++k) values[order[k]] = ledger.penalized(results[k]);
      } catch (...) {
        evaluation_error = std::current_exception();
      }
    }
    if (evaluation_error) {
      // Distinct values (equal ones would make c-cmaes log a flat-fitness
      // warning), all below stopFitness.
      for (int k = 0; k < lambda; ++k) values[order[k]] = kAbortFitness * (1.0 + k);
    }
    rendezvous.publish(std::move(values));
  }
  driver.join();
  if (evaluation_error) std::rethrow_exception(evaluation_error);
  if (driver_error) std::rethrow_exception(driver_error);

  const bool exhausted = ledger.evaluations() == generations * lambda;
  return ledger.result(exhausted ? "cmaes: budget exhausted (" + std::to_string(generations) +
                                       " generations of " + std::to_string(lambda) + ")"
                                 : "cmaes: converged (a c-cmaes termination criterion, "
                                   "e.g. TolFun or TolX)",
                       exhausted);
}

}  // namespace hoptune::optimize::search
