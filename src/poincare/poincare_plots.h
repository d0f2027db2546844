#pragma once
/// @file
/// Gnuplot figures of a limit-cycle analysis (common/gnuplot.h). Each writer
/// puts four files into `dir` (created if needed): `<stem>.dat` (the data),
/// `<stem>.gp` (the script, kept so the figure can be re-made or restyled
/// with `gnuplot <stem>.gp` from `dir`), `<stem>.png` (pngcairo) and
/// `<stem>.svg` (svg). The `...Figure` functions build the figure without
/// drawing it (pure, testable without gnuplot); the `write...` functions
/// draw it.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/gnuplot.h"
#include "poincare/basin.h"
#include "poincare/decay_check.h"
#include "poincare/floquet.h"

namespace hoptune::poincare {

struct PlotResult {
  bool ok = false;
  std::string png;      ///< Path of the PNG when ok (the SVG is beside it).
  std::string message;  ///< Why not, when !ok.
};

/// Two panels: the multipliers in the complex plane with the unit circle,
/// coloured by class (stable, unstable, marginal, neutral), the view clipped
/// to |Re|, |Im| ≤ 2.5 with the moduli of those outside it written in the
/// panel; and every non-zero |λ| by rank against the line |λ| = 1, on a log
/// axis when the non-zero moduli span more than two decades.
common::Figure multiplierFigure(const FloquetResult& floquet, const std::string& stem,
                                const std::string& title);
PlotResult writeMultiplierPlot(const FloquetResult& floquet, const std::string& dir,
                               const std::string& stem = "multipliers",
                               const std::string& title = "Floquet multipliers");

/// Deviation against stride (log scale), modal and state norms of each
/// trajectory, with the predicted d_0·|λ_max|^k.
common::Figure decayFigure(const DecayCheck& decay, const std::string& stem,
                           const std::string& title);
PlotResult writeDecayPlot(const DecayCheck& decay, const std::string& dir,
                          const std::string& stem = "decay",
                          const std::string& title = "Perturbation decay");

/// A basin table with one or two axes: starts marked recovered, not
/// recovered or failed.
common::Figure basinFigure(const BasinTable& table, const std::string& stem,
                           const std::string& title);
PlotResult writeBasinPlot(const BasinTable& table, const std::string& dir,
                          const std::string& stem = "basin",
                          const std::string& title = "Basin of attraction");

/// The coordinate whose return map shows the decay best: the largest entry
/// of the decay check's perturbation in scaled units, |direction_i| /
/// scale_i (0 without a direction).
/// With `names` and `among`, only the coordinates named in `among` are
/// candidates (all of them when none is present).
int returnMapCoordinate(const DecayCheck& decay, const ::Eigen::VectorXd& scales,
                        const std::vector<std::string>& names = {},
                        const std::vector<std::string>& among = {});

/// The return map of coordinate `i`: x_{k+1,i} against x_{k,i} for the
/// iterates of each decay trajectory (DecayTrajectory::points), with the
/// identity line x_{k+1} = x_k across the range of the data, the fixed point
/// x*_i on it, and for a real dominant multiplier the line of slope λ through
/// the fixed point (the linearization along the perturbed mode). `.dat`
/// indexes: 0 the iterate pairs (one block per trajectory), 1 the identity
/// line, 2 the fixed point, 3 the slope-λ line (absent for a complex λ).
/// `name` and `unit` label the axes. An empty body when no trajectory has two
/// iterates.
common::Figure returnMapFigure(const DecayCheck& decay, const ::Eigen::VectorXd& fixed_point,
                               int i, const std::string& name, const std::string& unit,
                               const std::string& stem, const std::string& title);
PlotResult writeReturnMapPlot(const DecayCheck& decay, const ::Eigen::VectorXd& fixed_point, int i,
                              const std::string& name, const std::string& unit,
                              const std::string& dir, const std::string& stem = "return_map",
                              const std::string& title = "Return map");

/// A spectral radius per desired speed (a `hoptune poincare --sweep`): the
/// radius against ẋ_d with the line ρ = 1 always inside the y range, on a
/// log axis when the radii span more than two decades (common::spansDecades).
/// `cycle[k]` false marks a speed without a period-one cycle, whose radius is
/// only that of the linearization at the last point: drawn as an open mark
/// (empty `cycle`: every speed has one). `.dat` rows: speed, radius, cycle
/// (1/0); non-finite radii (no analysis) are left out.
common::Figure sweepFigure(const std::vector<double>& speeds, const std::vector<double>& radii,
                           const std::vector<bool>& cycle, const std::string& stem,
                           const std::string& title);
PlotResult writeSweepPlot(const std::vector<double>& speeds, const std::vector<double>& radii,
                          const std::vector<bool>& cycle, const std::string& dir,
                          const std::string& stem = "sweep",
                          const std::string& title = "Spectral radius against desired speed");

}  // namespace hoptune::poincare
