#include "optimize/search/search.h"

#include <cmath>
#include <stdexcept>

#include "optimize/search/algorithms.h"
#include "optimize/search/evaluation_ledger.h"

namespace hoptune::optimize::search {

std::vector<AlgorithmInfo> supportedAlgorithms() {
  return {
      {"bobyqa", "NLopt BOBYQA: local, quadratic trust-region model (Powell)", false},
      {"neldermead", "NLopt Nelder-Mead simplex: local", false},
      {"sbplx", "NLopt Sbplx: local, Nelder-Mead on a sequence of subspaces (Rowan)", false},
      {"cobyla", "NLopt COBYLA: local, linear approximations, inequality constraints", true},
      {"crs2", "NLopt CRS2-LM: global, controlled random search with local mutation", false},
      {"direct_l", "NLopt DIRECT-L: global, deterministic, locally biased DIRECT", false},
      {"isres", "NLopt ISRES: global evolution strategy, inequality constraints", true},
      {"esch", "NLopt ESCH: global evolutionary algorithm (da Silva Santos)", false},
      {"cmaes", "SimTK CMA-ES (c-cmaes): global, one batch per generation", false},
      {"ipopt", "Ipopt interior point, finite-difference gradients, L-BFGS: local, "
                "inequality constraints",
       true},
  };
}

namespace {

void validate(const Problem& problem, const Settings& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("runSearch: " + what); };
  if (problem.dimension < 1) fail("dimension must be >= 1");
  if (problem.num_constraints < 0) fail("num_constraints must be >= 0");
  if (static_cast<int>(problem.initial.size()) != problem.dimension) {
    fail("initial has " + std::to_string(problem.initial.size()) + " values, dimension is " +
         std::to_string(problem.dimension));
  }
  for (double u : problem.initial) {
    if (!(u >= 0.0 && u <= 1.0)) fail("initial point must lie in [0,1]^n");
  }
  if (!problem.evaluate) fail("evaluate is not set");
  if (s.max_evaluations < 1) fail("max_evaluations must be >= 1");
  if (!(s.initial_step > 0 && s.initial_step <= 1)) fail("initial_step must be in (0, 1]");
  if (s.population < 0) fail("population must be >= 0");
  if (!(s.x_tolerance >= 0)) fail("x_tolerance must be >= 0");
  if (!(s.f_tolerance >= 0)) fail("f_tolerance must be >= 0");
  if (!(s.constraint_tolerance >= 0)) fail("constraint_tolerance must be >= 0");
  if (!(s.penalty_weight >= 0) || !std::isfinite(s.penalty_weight)) {
    fail("penalty_weight must be finite and >= 0");
  }
  if (!(s.ipopt.fd_step > 0 && s.ipopt.fd_step < 0.5)) fail("ipopt.fd_step must be in (0, 0.5)");
  if (s.ipopt.max_iterations < 0) fail("ipopt.max_iterations must be >= 0");
  if (!(s.ipopt.tolerance > 0)) fail("ipopt.tolerance must be > 0");
}

}  // namespace

Result runSearch(const Problem& problem, const Settings& settings, const BatchObserver& on_batch) {
  validate(problem, settings);
  EvaluationLedger ledger(problem, settings, on_batch);
  const std::string& a = settings.algorithm;
  if (a == "cmaes") return runCmaes(problem, settings, ledger);
  if (a == "ipopt") return runIpopt(problem, settings, ledger);
  for (const auto& info : supportedAlgorithms()) {
    if (info.name == a) return runNlopt(problem, settings, ledger);
  }
  std::string names;
  for (const auto& info : supportedAlgorithms()) names += " " + info.name;
  throw std::invalid_argument("runSearch: unknown algorithm '" + a + "'; supported:" + names);
}

}  // namespace hoptune::optimize::search
