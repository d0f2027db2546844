#pragma once
/// @file
/// Basin-of-attraction estimate of a fixed point on a grid of perturbations.
///
/// Up to three axes, each a named state with an offset range [min, max] (in
/// the state's unit) and a point count, span a Cartesian grid of starts
/// x* + offsets. From each start the map is iterated up to `max_strides`
/// times; the start has recovered at the first stride k (k = 0 allowed) at
/// which the scaled distance max_i |x_k,i − x*_i| / scale_i over the distance
/// states is at or below `tolerance`. A map failure (a fall) ends that start.
/// Starts are independent and run in parallel, one per task, and the table is
/// assembled in grid order (the last axis varies fastest).
///
/// For a conservative map (one neutral multiplier) a perturbation that
/// changes the energy converges, if at all, to another member of the family
/// of fixed points, never back to x*: choose axes that keep the energy, or
/// leave the energy-like state out of `distance_states` and read the result
/// as "converges to some gait".

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct BasinAxis {
  std::string state;  ///< Name of the perturbed state.
  double min = 0;     ///< Smallest offset from x* [unit of the state].
  double max = 0;     ///< Largest offset [unit of the state], ≥ min.
  int count = 1;      ///< Grid points, ≥ 1 (1: the offset is min).
};

struct BasinOptions {
  std::vector<BasinAxis> axes;  ///< 1 to 3 axes, distinct states.
  int max_strides = 20;         ///< ≥ 1.
  /// Recovery threshold, scaled ∞-norm. Chosen default: 1e-3 of the scales,
  /// well inside the linear regime of a map whose scales are sensible.
  double tolerance = 1e-3;
  /// States the distance is measured over; empty: all.
  std::vector<std::string> distance_states;
};

struct BasinPoint {
  std::vector<double> offsets;  ///< One per axis [unit of the axis state].
  bool recovered = false;
  int strides = 0;              ///< Strides to recover, or done before stopping.
  double final_distance = 0;    ///< Scaled distance at the last state reached.
  std::string failure;          ///< Map failure (or exception) that ended it; empty if none.
};

struct BasinTable {
  std::vector<std::string> axes;  ///< Axis state names.
  std::vector<BasinPoint> points;  ///< Grid order, last axis fastest.
  ::Eigen::VectorXd fixed_point;
  double tolerance = 0;
  int max_strides = 0;
  int recovered = 0;  ///< Starts that recovered.
  int failed = 0;     ///< Starts that ended in a map failure.
};

/// Throws std::invalid_argument for bad axes (0 or more than 3, an unknown or
/// repeated state, count < 1, max < min) or bad distance states.
BasinTable estimateBasin(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                         const BasinOptions& options);

/// CSV text: one column per axis (offset), then recovered (0/1), strides,
/// final_distance, failure (quoted).
/// Sets `recovered` and `failed` from the points (after a table is built or
/// its points filtered, for example to a slice).
void countOutcomes(BasinTable& table);

std::string basinCsv(const BasinTable& table);

/// Writes basinCsv atomically; throws std::runtime_error naming the path.
void writeBasinCsv(const BasinTable& table, const std::string& path);

}  // namespace hoptune::poincare
