#include "poincare/basin.h"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/text.h"

namespace hoptune::poincare {

BasinTable estimateBasin(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                         const BasinOptions& options) {
  const int n = pool.dimension();
  if (fixed_point.size() != n) throw std::invalid_argument("estimateBasin: fixed point of the wrong size");
  if (options.axes.empty() || options.axes.size() > 3)
    throw std::invalid_argument("estimateBasin: give 1 to 3 axes");
  if (options.max_strides < 1) throw std::invalid_argument("estimateBasin: max_strides must be >= 1");
  std::vector<int> axis_index;
  std::set<int> seen;
  for (const auto& axis : options.axes) {
    const int i = pool.indexOf(axis.state);
    if (!seen.insert(i).second)
      throw std::invalid_argument("estimateBasin: state '" + axis.state + "' is on two axes");
    if (axis.count < 1 || !(axis.max >= axis.min) || !std::isfinite(axis.min) ||
        !std::isfinite(axis.max))
      throw std::invalid_argument("estimateBasin: axis '" + axis.state +
                                  "' needs count >= 1 and finite min <= max");
    axis_index.push_back(i);
  }
  std::vector<int> distance_index;
  for (const auto& name : options.distance_states) distance_index.push_back(pool.indexOf(name));
  if (distance_index.empty())
    for (int i = 0; i < n; ++i) distance_index.push_back(i);

  BasinTable table;
  for (const auto& axis : options.axes) table.axes.push_back(axis.state);
  table.fixed_point = fixed_point;
  table.tolerance = options.tolerance;
  table.max_strides = options.max_strides;

  int total = 1;
  for (const auto& axis : options.axes) total *= axis.count;
  table.points.resize(static_cast<std::size_t>(total));
  for (int p = 0; p < total; ++p) {
    int rest = p;
    std::vector<double> offsets(options.axes.size());
    for (int a = static_cast<int>(options.axes.size()) - 1; a >= 0; --a) {
      const BasinAxis& axis = options.axes[static_cast<std::size_t>(a)];
      const int i = rest % axis.count;
      rest /= axis.count;
      offsets[static_cast<std::size_t>(a)] =
          axis.count == 1 ? axis.min : axis.min + (axis.max - axis.min) * i / (axis.count - 1);
    }
    table.points[static_cast<std::size_t>(p)].offsets = offsets;
  }

  const ::Eigen::VectorXd inv_scale = pool.scales().cwiseInverse();
  auto distance = [&](const ::Eigen::VectorXd& x) {
    double d = 0;
    for (int i : distance_index) d = std::max(d, std::abs(x[i] - fixed_point[i]) * inv_scale[i]);
    return d;
  };
  pool.setPhase("basin starts");
  const std::vector<std::string> errors = pool.parallelFor(total, [&](ReturnMap& map, int p) {
    BasinPoint& point = table.points[static_cast<std::size_t>(p)];
    ::Eigen::VectorXd x0 = fixed_point;
    for (std::size_t a = 0; a < axis_index.size(); ++a) x0[axis_index[a]] += point.offsets[a];
    point.final_distance = distance(x0);
    if (point.final_distance <= options.tolerance) {
      point.recovered = true;
      return;
    }
    const Orbit orbit =
        iterateMap(map, x0, options.max_strides, [&](int k, const ::Eigen::VectorXd& x) {
          point.final_distance = distance(x);
          point.strides = k;
          return point.final_distance <= options.tolerance;
        });
    point.recovered = orbit.ok && point.final_distance <= options.tolerance;
    if (!orbit.ok) point.failure = orbit.failure;
  });
  for (int p = 0; p < total; ++p) {
    BasinPoint& point = table.points[static_cast<std::size_t>(p)];
    if (!errors[static_cast<std::size_t>(p)].empty()) {
      point.recovered = false;
      point.failure = "exception: " + errors[static_cast<std::size_t>(p)];
    }
  }
  countOutcomes(table);
  return table;
}

void countOutcomes(BasinTable& table) {
  table.recovered = 0;
  table.failed = 0;
  for (const BasinPoint& point : table.points) {
    table.recovered += point.recovered ? 1 : 0;
    table.failed += point.failure.empty() ? 0 : 1;
  }
}

std::string basinCsv(const BasinTable& table) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (const auto& name : table.axes) out << name << ",";
  out << "recovered,strides,final_distance,failure\n";
  for (const auto& p : table.points) {
    for (double o : p.offsets) out << o << ",";
    out << (p.recovered ? 1 : 0) << "," << p.strides << "," << p.final_distance << ","
        << common::csvQuoted(p.failure) << "\n";
  }
  return out.str();
}

void writeBasinCsv(const BasinTable& table, const std::string& path) {
  common::writeFileAtomic(path, basinCsv(table));
}

}  // namespace hoptune::poincare
