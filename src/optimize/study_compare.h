#pragma once
/// @file
/// Comparisons across study results folders (`hoptune compare`):
/// - best cost against evaluations for several runs of the same problem
///   (different algorithms), as a Markdown table and a PNG;
/// - the best sets of several folders scored on a study's held-out ensemble
///   (models and starts the searches never saw), as a Markdown table.

#include <functional>
#include <string>
#include <vector>

namespace hoptune::optimize {

/// Best penalized cost so far after each of `marks` evaluations, per folder
/// (read from history.csv), plus final best and failure counts. Writes
/// `out_stem`.md, .dat, .png. Returns the Markdown.
std::string compareConvergence(const std::vector<std::string>& dirs, const std::vector<int>& marks,
                               const std::string& out_stem);

/// Scores each folder's best_params.yaml on the held-out ensemble of the
/// study file `held_out_study` (its objective, scenario and `held_out`
/// ensemble), in parallel. Writes `out_md` and returns its text.
std::string compareHeldOut(const std::string& held_out_study, const std::vector<std::string>& dirs,
                           const std::string& out_md,
                           const std::function<std::string(const std::string&)>& resolve);

}  // namespace hoptune::optimize
