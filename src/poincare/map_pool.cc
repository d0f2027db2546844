#include "poincare/map_pool.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "parallel/byte_codec.h"
#include "parallel/cluster.h"

namespace hoptune::poincare {

namespace {

/// One application of a map: its argument and its result.
struct TapeEntry {
  ::Eigen::VectorXd x;
  MapResult result;
};

/// A task's applications of its map, in order, as they go between ranks.
std::string encodeTape(const std::string& error, const std::vector<TapeEntry>& tape) {
  parallel::ByteWriter w;
  w.str(error);
  w.u64(tape.size());
  for (const TapeEntry& e : tape) {
    w.f64s(std::vector<double>(e.x.data(), e.x.data() + e.x.size()));
    w.boolean(e.result.ok);
    w.str(e.result.failure);
    w.f64s(std::vector<double>(e.result.next.data(), e.result.next.data() + e.result.next.size()));
    w.f64(e.result.period);
  }
  return w.take();
}

::Eigen::VectorXd toVector(const std::vector<double>& v) {
  return ::Eigen::Map<const ::Eigen::VectorXd>(v.data(), static_cast<::Eigen::Index>(v.size()));
}

/// The inverse of encodeTape; throws parallel::ByteCodecError.
std::vector<TapeEntry> decodeTape(const std::string& bytes, std::string& error) {
  parallel::ByteReader r(bytes);
  error = r.str();
  const std::uint64_t n = r.u64();
  if (n > bytes.size()) throw parallel::ByteCodecError("tape of " + std::to_string(n) + " entries");
  std::vector<TapeEntry> tape(static_cast<std::size_t>(n));
  for (TapeEntry& e : tape) {
    e.x = toVector(r.f64s());
    e.result.ok = r.boolean();
    e.result.failure = r.str();
    e.result.next = toVector(r.f64s());
    e.result.period = r.f64();
  }
  r.finish();
  return tape;
}

/// A task's map on its rank (recording every application of `inner`), or
/// on every other rank (answering from the recorded tape). The task, given
/// the same answers, makes the same calls and writes the same outputs, so
/// replaying it reproduces what it computed where it ran: the distribution
/// needs to know nothing of what a task writes.
class TapeMap : public ReturnMap {
 public:
  /// Records the applications of `inner`.
  explicit TapeMap(ReturnMap& inner)
      : inner_(&inner), dimension_(inner.dimension()), names_(inner.stateNames()),
        scales_(inner.stateScales()) {}
  /// Replays `tape` for a map with these metadata.
  TapeMap(std::vector<TapeEntry> tape, int dimension, std::vector<std::string> names,
          ::Eigen::VectorXd scales)
      : tape_(std::move(tape)), dimension_(dimension), names_(std::move(names)),
        scales_(std::move(scales)) {}

  int dimension() const override { return dimension_; }
  std::vector<std::string> stateNames() const override { return names_; }
  ::Eigen::VectorXd stateScales() const override { return scales_; }

  MapResult apply(const ::Eigen::VectorXd& x) override {
    if (inner_) {
      MapResult r = inner_->apply(x);
      tape_.push_back({x, r});
      return r;
    }
    // Bitwise: a replayed task must ask for exactly the recorded points.
    if (next_ >= tape_.size() || tape_[next_].x.size() != x.size() ||
        std::memcmp(tape_[next_].x.data(), x.data(), sizeof(double) * x.size()) != 0) {
      diverged_ = true;
      return MapResult::failed("replay diverged");
    }
    return tape_[next_++].result;
  }

  const std::vector<TapeEntry>& tape() const { return tape_; }
  /// Whether the replay asked for another point, or not for every recorded one.
  bool diverged() const { return diverged_ || (!inner_ && next_ != tape_.size()); }

 private:
  ReturnMap* inner_ = nullptr;
  std::vector<TapeEntry> tape_;
  std::size_t next_ = 0;
  bool diverged_ = false;
  int dimension_;
  std::vector<std::string> names_;
  ::Eigen::VectorXd scales_;
};

std::unique_ptr<ReturnMap> makeMap(const MapFactory& factory) {
  if (!factory) throw std::invalid_argument("MapPool: empty map factory");
  std::unique_ptr<ReturnMap> map = factory();
  if (!map) throw std::invalid_argument("MapPool: the map factory returned null");
  return map;
}

}  // namespace

MapPool::MapPool(MapFactory factory) : factory_(std::move(factory)) {
  maps_.push_back(makeMap(factory_));
  const ReturnMap& map = *maps_.front();
  dimension_ = map.dimension();
  names_ = map.stateNames();
  scales_ = map.stateScales();
  if (dimension_ < 1) throw std::invalid_argument("MapPool: map dimension must be at least 1");
  if (static_cast<int>(names_.size()) != dimension_ || scales_.size() != dimension_) {
    std::ostringstream msg;
    msg << "MapPool: map of dimension " << dimension_ << " has " << names_.size()
        << " names and " << scales_.size() << " scales";
    throw std::invalid_argument(msg.str());
  }
  std::set<std::string> unique(names_.begin(), names_.end());
  if (static_cast<int>(unique.size()) != dimension_)
    throw std::invalid_argument("MapPool: state names are not unique");
  for (int i = 0; i < dimension_; ++i) {
    if (!(std::isfinite(scales_[i]) && scales_[i] > 0)) {
      std::ostringstream msg;
      msg << "MapPool: scale of '" << names_[i] << "' is " << scales_[i]
          << "; valid range: positive and finite";
      throw std::invalid_argument(msg.str());
    }
  }
}

int MapPool::indexOf(const std::string& name) const {
  for (int i = 0; i < dimension_; ++i)
    if (names_[i] == name) return i;
  std::ostringstream msg;
  msg << "unknown state '" << name << "'; the map's states are:";
  for (const auto& n : names_) msg << " " << n;
  throw std::invalid_argument(msg.str());
}

void MapPool::ensureMaps(int count) {
  while (static_cast<int>(maps_.size()) < count) {
    std::unique_ptr<ReturnMap> map = makeMap(factory_);
    if (map->dimension() != dimension_ || map->stateNames() != names_ ||
        map->stateScales() != scales_)
      throw std::invalid_argument(
          "MapPool: the factory made maps with different dimension, names or scales");
    maps_.push_back(std::move(map));
  }
}

bool MapPool::stopNow() {
  if (!monitor_.stop || !monitor_.stop()) return false;
#pragma omp critical(hoptune_map_pool_stop)
  {
    if (!stopped_) {
      stopped_ = true;
      stopped_phase_ = phase_;
    }
  }
  return true;
}

MapResult MapPool::apply(const ::Eigen::VectorXd& x) {
  if (stopNow()) return MapResult::failed(kStoppedMessage);
  return guardedApply(*maps_.front(), x);
}

std::vector<std::string> MapPool::parallelFor(
    int count, const std::function<void(ReturnMap&, int)>& task) {
  std::vector<std::string> errors(static_cast<std::size_t>(std::max(count, 0)));
  if (count <= 0) return errors;
  const int available = omp_in_parallel() ? 1 : omp_get_max_threads();
  const int threads = std::max(1, std::min(count, available));
  ensureMaps(threads);
  last_threads_ = threads;
  if (parallel::distributed()) {
    ensureMaps(omp_get_max_threads());
    return parallelForOnRanks(count, task);
  }
  int done = 0;
  auto run = [&](ReturnMap& map, int i) {
    if (stopNow()) {
      errors[static_cast<std::size_t>(i)] = kStoppedMessage;
      return;
    }
    try {
      task(map, i);
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(i)] = e.what();
    } catch (...) {
      errors[static_cast<std::size_t>(i)] = "unknown exception";
    }
    if (monitor_.progress) {
#pragma omp critical(hoptune_map_pool_progress)
      {
        ++done;
        try {
          monitor_.progress(phase_, done, count);
        } catch (...) {  // a report must never end the analysis
        }
      }
    }
  };
  if (threads == 1) {
    for (int i = 0; i < count; ++i) run(*maps_.front(), i);
    return errors;
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < count; ++i) run(*maps_[static_cast<std::size_t>(omp_get_thread_num())], i);
  return errors;
}

std::vector<std::string> MapPool::parallelForOnRanks(
    int count, const std::function<void(ReturnMap&, int)>& task) {
  std::vector<std::string> errors(static_cast<std::size_t>(count));
  int done = 0;
  parallel::Batch batch;
  batch.what = phase_.empty() ? "map tasks" : phase_;
  batch.describe = [&](int i) { return "task " + std::to_string(i + 1) + " of " + std::to_string(count); };
  // Runs task i on this rank's map of the calling thread, recording every
  // application; its outputs are written here as in parallelFor.
  batch.run = [&](int i) {
    if (stopNow()) return encodeTape(kStoppedMessage, {});
    TapeMap recorder(*maps_[static_cast<std::size_t>(omp_get_thread_num())]);
    std::string error;
    try {
      task(recorder, i);
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception";
    }
    return encodeTape(error, recorder.tape());
  };
  batch.arrived = [&](int, const std::string&, int) {
    if (!monitor_.progress) return;
    try {
      monitor_.progress(phase_, ++done, count);
    } catch (...) {  // a report must never end the analysis
    }
  };
  const parallel::BatchResult all = parallel::runBatch(count, batch);
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::vector<TapeEntry> tape;
    try {
      tape = decodeTape(all.results[k], errors[k]);
    } catch (const parallel::ByteCodecError& e) {
      parallel::abortRun("the " + batch.what + " task " + std::to_string(i + 1) + " from rank " +
                             std::to_string(all.ranks[k]) + " does not decode (" + e.what() + ")",
                         parallel::kFaultExitCode);
    }
    if (errors[k] == kStoppedMessage && !stopped_) {
      stopped_ = true;
      stopped_phase_ = phase_;
    }
    // The task ran here: its outputs are written already.
    if (all.ranks[k] == parallel::rank() || errors[k] == kStoppedMessage) continue;
    TapeMap replay(std::move(tape), dimension_, names_, scales_);
    try {
      task(replay, i);
    } catch (...) {  // it threw where it ran too: errors[k] says what
    }
    if (replay.diverged())
      parallel::abortRun("the replay of " + batch.what + " task " + std::to_string(i + 1) +
                             " from rank " + std::to_string(all.ranks[k]) +
                             " asked for other map points than the task did there: the task "
                             "is not a pure function of its map's results",
                         parallel::kFaultExitCode);
  }
  return errors;
}

std::vector<MapResult> MapPool::applyAll(const std::vector<::Eigen::VectorXd>& points) {
  std::vector<MapResult> results(points.size());
  const std::vector<std::string> errors =
      parallelFor(static_cast<int>(points.size()), [&](ReturnMap& map, int i) {
        results[static_cast<std::size_t>(i)] = guardedApply(map, points[static_cast<std::size_t>(i)]);
      });
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!errors[i].empty()) results[i] = MapResult::failed("exception: " + errors[i]);
  return results;
}

}  // namespace hoptune::poincare
