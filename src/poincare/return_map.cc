#include "poincare/return_map.h"

#include <cmath>
#include <exception>
#include <sstream>
#include <utility>

namespace hoptune::poincare {

MapResult MapResult::success(::Eigen::VectorXd next, double period) {
  MapResult r;
  r.ok = true;
  r.next = std::move(next);
  r.period = period;
  return r;
}

MapResult MapResult::failed(std::string reason) {
  MapResult r;
  r.ok = false;
  r.failure = reason.empty() ? std::string("unspecified failure") : std::move(reason);
  return r;
}

MapResult guardedApply(ReturnMap& map, const ::Eigen::VectorXd& x) {
  const int n = map.dimension();
  if (x.size() != n) {
    std::ostringstream msg;
    msg << "input has " << x.size() << " coordinates, the map has " << n;
    return MapResult::failed(msg.str());
  }
  if (!x.allFinite()) return MapResult::failed("non-finite input state");
  MapResult r;
  try {
    r = map.apply(x);
  } catch (const std::exception& e) {
    return MapResult::failed(std::string("exception in apply: ") + e.what());
  } catch (...) {
    return MapResult::failed("unknown exception in apply");
  }
  if (!r.ok) {
    if (r.failure.empty()) r.failure = "unspecified failure";
    return r;
  }
  if (r.next.size() != n) {
    std::ostringstream msg;
    msg << "map returned " << r.next.size() << " coordinates, expected " << n;
    return MapResult::failed(msg.str());
  }
  if (!r.next.allFinite()) return MapResult::failed("map returned a non-finite state");
  if (!std::isfinite(r.period)) return MapResult::failed("map returned a non-finite period");
  r.failure.clear();
  return r;
}

Orbit iterateMap(ReturnMap& map, const ::Eigen::VectorXd& x0, int strides,
                 const OrbitStop& stop) {
  Orbit orbit;
  orbit.states.push_back(x0);
  for (int k = 0; k < strides; ++k) {
    MapResult r = guardedApply(map, orbit.states.back());
    if (!r.ok) {
      orbit.ok = false;
      orbit.failure = r.failure;
      orbit.failed_stride = k;
      break;
    }
    orbit.states.push_back(std::move(r.next));
    orbit.periods.push_back(r.period);
    if (stop && stop(k + 1, orbit.states.back())) break;
  }
  return orbit;
}

}  // namespace hoptune::poincare
