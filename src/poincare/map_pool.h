#pragma once
/// @file
/// One return map per OpenMP thread, made by a factory, and the parallel loop
/// that every analysis in this folder uses.
///
/// Threads and determinism (a result depends only on its inputs, never on
/// the thread count or the schedule):
/// - The pool calls the factory serially, on the calling thread, so the
///   factory need not be thread-safe. It makes as many maps as the largest
///   thread count used so far; map t is used only by OpenMP thread t.
/// - `parallelFor` runs independent tasks i = 0 … count−1 with a dynamic
///   schedule. Each task writes only its own output slot, and callers
///   assemble results in index order, so a result does not depend on the
///   number of threads or on the schedule, provided the maps are pure
///   functions (return_map.h).
/// - Exceptions are caught inside the parallel region (SimTK exceptions
///   derive from std::exception) and returned per task.
/// - Called from inside an active parallel region (an optimizer evaluating
///   candidates in parallel, each with its own pool), the loop runs serially
///   on map 0.
/// - A MapPool itself is not thread-safe: use one pool per calling thread.
/// - Under mpirun (parallel/cluster.h) a loop's tasks are shared among the
///   ranks; each task is then replayed on every other rank from the map
///   results it got, so that its outputs are written on every rank, the
///   same bits as in one process. Tasks must therefore reach their map only
///   through apply() (guardedApply, iterateMap), as every task here does.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "poincare/return_map.h"

namespace hoptune::poincare {

/// Watches a pool's loops. `progress(phase, done, total)` is told after
/// each completed task of a parallel loop (calls are serialized; `done`
/// counts this loop's tasks). `stop()` is asked before each task and each
/// single apply(); once it answers true the remaining tasks do not run and
/// fail with kStoppedMessage, so an analysis ends promptly with what it has
/// (MapPool::stopped() then says so). Either may be empty.
struct PoolMonitor {
  std::function<void(const std::string& phase, int done, int total)> progress;
  std::function<bool()> stop;
};

/// The failure of a task or apply() skipped because a stop was requested.
inline constexpr const char* kStoppedMessage = "stopped: a stop was requested";

class MapPool {
 public:
  /// Makes the first map to read the metadata. Throws std::invalid_argument
  /// if the factory returns null, or the names are not unique and one per
  /// coordinate, or a scale is not positive and finite.
  explicit MapPool(MapFactory factory);

  int dimension() const { return dimension_; }
  const std::vector<std::string>& names() const { return names_; }
  const ::Eigen::VectorXd& scales() const { return scales_; }
  /// Index of a named coordinate; throws std::invalid_argument naming the
  /// unknown name and the valid ones.
  int indexOf(const std::string& name) const;

  /// guardedApply on map 0, on the calling thread.
  MapResult apply(const ::Eigen::VectorXd& x);

  /// guardedApply at each point, in parallel; results in the order of `points`.
  std::vector<MapResult> applyAll(const std::vector<::Eigen::VectorXd>& points);

  /// Runs task(map, i) for i in [0, count) in parallel, each on the calling
  /// thread's own map. Returns one message per task: empty, or the text of
  /// the exception the task threw.
  std::vector<std::string> parallelFor(int count,
                                       const std::function<void(ReturnMap&, int)>& task);

  /// The monitor of the loops that follow (PoolMonitor).
  void setMonitor(PoolMonitor monitor) { monitor_ = std::move(monitor); }
  /// Names the loops that follow in progress reports ("Jacobian columns").
  void setPhase(std::string phase) { phase_ = std::move(phase); }
  const std::string& phase() const { return phase_; }
  /// Whether a task or apply() was skipped because a stop was requested,
  /// and the phase it was in.
  bool stopped() const { return stopped_; }
  const std::string& stoppedPhase() const { return stopped_phase_; }

  /// Threads used by the last parallelFor (1 when it ran serially).
  int lastThreadCount() const { return last_threads_; }
  /// Maps made so far (for tests).
  int mapCount() const { return static_cast<int>(maps_.size()); }

 private:
  void ensureMaps(int count);
  /// Asks the monitor whether to stop; records the first stop.
  bool stopNow();
  /// parallelFor over every MPI rank (parallel/cluster.h): each task runs on
  /// one rank, recording its map's results, and is replayed from them on
  /// every other rank, so that every rank ends with every task's outputs.
  std::vector<std::string> parallelForOnRanks(int count,
                                              const std::function<void(ReturnMap&, int)>& task);

  MapFactory factory_;
  std::vector<std::unique_ptr<ReturnMap>> maps_;
  int dimension_ = 0;
  std::vector<std::string> names_;
  ::Eigen::VectorXd scales_;
  int last_threads_ = 1;
  PoolMonitor monitor_;
  std::string phase_;
  bool stopped_ = false;
  std::string stopped_phase_;
};

}  // namespace hoptune::poincare
