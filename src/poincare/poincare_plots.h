#pragma once
/// @file
/// Gnuplot PNG plots of a limit-cycle analysis. Each writer puts three files
/// into `dir` (created if needed): `<stem>.dat` (the data), `<stem>.gp` (the
/// script, kept so the plot can be re-made or restyled with
/// `gnuplot <stem>.gp` from `dir`) and `<stem>.png` (pngcairo terminal).

#include <string>

#include "poincare/basin.h"
#include "poincare/decay_check.h"
#include "poincare/floquet.h"

namespace hoptune::poincare {

struct PlotResult {
  bool ok = false;
  std::string png;      ///< Path of the PNG when ok.
  std::string message;  ///< Why not, when !ok.
};

/// Multipliers in the complex plane with the unit circle, coloured by class
/// (stable, unstable, marginal, neutral).
PlotResult writeMultiplierPlot(const FloquetResult& floquet, const std::string& dir,
                               const std::string& stem = "multipliers",
                               const std::string& title = "Floquet multipliers");

/// Deviation against stride (log scale), modal and state norms of each
/// trajectory, with the predicted d_0·|λ_max|^k.
PlotResult writeDecayPlot(const DecayCheck& decay, const std::string& dir,
                          const std::string& stem = "decay",
                          const std::string& title = "Perturbation decay");

/// A basin table with one or two axes: starts marked recovered, not
/// recovered or failed.
PlotResult writeBasinPlot(const BasinTable& table, const std::string& dir,
                          const std::string& stem = "basin",
                          const std::string& title = "Basin of attraction");

}  // namespace hoptune::poincare
