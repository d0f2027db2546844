#include "optimize/search/finite_difference.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hoptune::optimize::search {

FiniteDifference::FiniteDifference(int dimension, double step, bool central)
    : dimension_(dimension), step_(step), central_(central) {
  if (dimension < 1) throw std::invalid_argument("FiniteDifference: dimension must be >= 1");
  if (!(step > 0 && step < 0.5)) {
    throw std::invalid_argument("FiniteDifference: step must be in (0, 0.5), got " +
                                std::to_string(step));
  }
}

FiniteDifference::Plan FiniteDifference::plan(double u) const {
  const bool up_inside = u + step_ <= 1.0;
  const bool down_inside = u - step_ >= 0.0;
  Plan p;
  if (central_ && up_inside && down_inside) {
    p.plus = step_;
    p.minus = step_;
  } else if (up_inside) {
    p.plus = step_;
  } else {
    // step_ < 0.5 and u <= 1, so u − h >= 0 here.
    p.minus = step_;
  }
  return p;
}

int FiniteDifference::stencilSize(const std::vector<double>& x) const {
  int size = 0;
  for (int j = 0; j < dimension_; ++j) {
    const Plan p = plan(x[j]);
    size += (p.plus > 0) + (p.minus > 0);
  }
  return size;
}

std::vector<std::vector<double>> FiniteDifference::stencil(const std::vector<double>& x) const {
  std::vector<std::vector<double>> points;
  points.reserve(stencilSize(x));
  for (int j = 0; j < dimension_; ++j) {
    const Plan p = plan(x[j]);
    if (p.plus > 0) {
      points.push_back(x);
      points.back()[j] = x[j] + p.plus;
    }
    if (p.minus > 0) {
      points.push_back(x);
      points.back()[j] = x[j] - p.minus;
    }
  }
  return points;
}

void FiniteDifference::assemble(const std::vector<double>& x, const Evaluation& base,
                                const std::vector<Evaluation>& stencil_values,
                                std::vector<double>& gradient,
                                std::vector<double>& jacobian) const {
  const int m = static_cast<int>(base.constraints.size());
  if (static_cast<int>(stencil_values.size()) != stencilSize(x)) {
    throw std::invalid_argument("FiniteDifference::assemble: wrong number of stencil values");
  }
  gradient.assign(dimension_, 0.0);
  jacobian.assign(static_cast<std::size_t>(m) * dimension_, 0.0);
  std::size_t k = 0;
  for (int j = 0; j < dimension_; ++j) {
    const Plan p = plan(x[j]);
    const Evaluation* hi = &base;
    const Evaluation* lo = &base;
    double u_hi = x[j];
    double u_lo = x[j];
    if (p.plus > 0) {
      hi = &stencil_values[k++];
      u_hi = x[j] + p.plus;
    }
    if (p.minus > 0) {
      lo = &stencil_values[k++];
      u_lo = x[j] - p.minus;
    }
    // The distance between the two points as represented, not the nominal h.
    const double du = u_hi - u_lo;
    gradient[j] = (hi->objective - lo->objective) / du;
    for (int i = 0; i < m; ++i) {
      jacobian[static_cast<std::size_t>(i) * dimension_ + j] =
          (hi->constraints[i] - lo->constraints[i]) / du;
    }
  }
}

}  // namespace hoptune::optimize::search
