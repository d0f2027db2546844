#pragma once
/// @file
/// Kenken's apex-to-apex stride map (sim/stride_map.h) as a ReturnMap for
/// the generic Poincaré analysis.
///
/// The section state is KenkenStrideMap's 38 named coordinates: the plant's
/// continuous states but x, the held valve currents and the controller's
/// memory. The phase of the 0.5 ms sample clock at the section is held at
/// the value it had on the converged reference orbit for every application
/// (it is a timing of the sampled system, not a smooth state); the phase a
/// stride ends with is reported by KenkenStrideMap but not fed back. This
/// makes the map smooth between sample-index changes, and the step-size
/// study shows where such a change leaks into the Jacobian.

#include <memory>

#include "poincare/return_map.h"
#include "sim/stride_map.h"

namespace hoptune::optimize {

class KenkenReturnMap : public poincare::ReturnMap {
 public:
  KenkenReturnMap(std::shared_ptr<const sim::KenkenStrideMap> map, double clock_phase)
      : map_(std::move(map)), clock_phase_(clock_phase) {}

  int dimension() const override { return map_->dimension(); }
  std::vector<std::string> stateNames() const override { return sim::KenkenStrideMap::names(); }
  ::Eigen::VectorXd stateScales() const override;
  poincare::MapResult apply(const ::Eigen::VectorXd& x) override;

 private:
  // The stride map is immutable and builds its own Simbody system per call,
  // so one instance is shared by all threads.
  std::shared_ptr<const sim::KenkenStrideMap> map_;
  double clock_phase_;
};

::Eigen::VectorXd toEigen(const std::vector<double>& v);
std::vector<double> fromEigen(const ::Eigen::VectorXd& v);

}  // namespace hoptune::optimize
