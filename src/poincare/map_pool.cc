#include "poincare/map_pool.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hoptune::poincare {

namespace {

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
