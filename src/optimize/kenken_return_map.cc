#include "optimize/kenken_return_map.h"

namespace hoptune::optimize {

::Eigen::VectorXd toEigen(const std::vector<double>& v) {
  ::Eigen::VectorXd e(static_cast<int>(v.size()));
  for (int i = 0; i < e.size(); ++i) e[i] = v[i];
  return e;
}

std::vector<double> fromEigen(const ::Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

::Eigen::VectorXd KenkenReturnMap::stateScales() const { return toEigen(map_->scales()); }

poincare::MapResult KenkenReturnMap::apply(const ::Eigen::VectorXd& x) {
  sim::SectionPoint start;
  start.x = fromEigen(x);
  start.clock_phase = clock_phase_;
  const sim::StrideResult r = map_->apply(start);
  if (!r.ok) return poincare::MapResult::failed(r.reason);
  return poincare::MapResult::success(toEigen(r.next.x), r.period);
}

}  // namespace hoptune::optimize
