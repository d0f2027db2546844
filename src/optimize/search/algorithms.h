#pragma once
/// @file
/// The per-library entry points behind runSearch() (search.cc dispatches).
/// Each takes a validated Problem and Settings and evaluates only through the
/// ledger, which owns the budget and the best candidate. Internal.

#include "optimize/search/evaluation_ledger.h"
#include "optimize/search/search.h"

namespace hoptune::optimize::search {

/// bobyqa, neldermead, sbplx, cobyla, crs2, direct_l, isres, esch
/// (nlopt_search.cc).
Result runNlopt(const Problem& problem, const Settings& settings, EvaluationLedger& ledger);

/// cmaes (cmaes_search.cc).
Result runCmaes(const Problem& problem, const Settings& settings, EvaluationLedger& ledger);

/// ipopt (ipopt_search.cc).
Result runIpopt(const Problem& problem, const Settings& settings, EvaluationLedger& ledger);

}  // namespace hoptune::optimize::search
