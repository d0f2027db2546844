/// @file
/// The NLopt algorithms: BOBYQA, Nelder–Mead, Sbplx, COBYLA (local) and
/// CRS2-LM, DIRECT-L, ISRES, ESCH (global), from NLopt 2.7's C++ API.
///
/// NLopt evaluates one point at a time, so every evaluation is a batch of one
/// (the caller parallelizes inside a candidate). The objective and constraint
/// callbacks of COBYLA and ISRES ask for the same point in turn; a one-entry
/// cache makes that one evaluation. The budget is enforced twice: NLopt's
/// maxeval, and a forced stop before any evaluation beyond it. NLopt turns
/// every exception thrown in a callback into a forced stop, so the callback
/// keeps the caller's exception itself and runNlopt rethrows it.

#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "optimize/search/algorithms.h"

namespace hoptune::optimize::search {

namespace {

struct NloptAlgorithm {
  const char* name;
  nlopt::algorithm id;
  bool constraints;  // passes the constraints to NLopt (else: penalty)
  bool local;        // uses the initial step
  bool population;   // accepts set_population
};

constexpr NloptAlgorithm kAlgorithms[] = {
    {"bobyqa", nlopt::LN_BOBYQA, false, true, false},
    {"neldermead", nlopt::LN_NELDERMEAD, false, true, false},
    {"sbplx", nlopt::LN_SBPLX, false, true, false},
    {"cobyla", nlopt::LN_COBYLA, true, true, false},
    {"crs2", nlopt::GN_CRS2_LM, false, false, true},
    {"direct_l", nlopt::GN_DIRECT_L, false, false, false},
    {"isres", nlopt::GN_ISRES, true, false, true},
    {"esch", nlopt::GN_ESCH, false, false, true},
};

const char* resultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "UNKNOWN";
  }
}

/// What the callbacks share.
struct Context {
  EvaluationLedger* ledger = nullptr;
  bool penalize = false;  // objective is the penalized one
  bool have_cached = false;
  std::vector<double> cached_x;
  Evaluation cached;
  bool budget_stop = false;
  std::exception_ptr error;  // the caller's exception, rethrown after optimize()

  /// The evaluation at x, from the cache or as a batch of one.
  const Evaluation& at(unsigned n, const double* x) {
    if (have_cached && std::memcmp(cached_x.data(), x, n * sizeof(double)) == 0) return cached;
    // After a forced stop some algorithms (CRS2 filling its population) call
    // again before they look at the stop flag: evaluate nothing more.
    if (error || budget_stop) throw nlopt::forced_stop();
    if (ledger->remaining() < 1) {
      budget_stop = true;
      throw nlopt::forced_stop();
    }
    std::vector<double> point(x, x + n);
    try {
      std::vector<Evaluation> r = ledger->evaluate({point});
      cached = std::move(r.front());
    } catch (...) {
      error = std::current_exception();
      have_cached = false;
      throw nlopt::forced_stop();
    }
    cached_x = std::move(point);
    have_cached = true;
    return cached;
  }
};

double objective(unsigned n, const double* x, double* /*grad: derivative-free*/, void* data) {
  auto& c = *static_cast<Context*>(data);
  const Evaluation& e = c.at(n, x);
  return c.penalize ? c.ledger->penalized(e) : e.objective;
}

void constraints(unsigned m, double* result, unsigned n, const double* x, double* /*grad*/,
                 void* data) {
  auto& c = *static_cast<Context*>(data);
  const Evaluation& e = c.at(n, x);
  for (unsigned i = 0; i < m; ++i) result[i] = e.constraints[i];
}

}  // namespace

Result runNlopt(const Problem& problem, const Settings& settings, EvaluationLedger& ledger) {
  const NloptAlgorithm* algorithm = nullptr;
  for (const auto& a : kAlgorithms) {
    if (settings.algorithm == a.name) algorithm = &a;
  }
  if (!algorithm) {
    throw std::invalid_argument("runNlopt: not an NLopt algorithm: " + settings.algorithm);
  }

  const unsigned n = static_cast<unsigned>(problem.dimension);
  nlopt::opt opt(algorithm->id, n);
  opt.set_lower_bounds(0.0);
  opt.set_upper_bounds(1.0);

  Context context;
  context.ledger = &ledger;
  const bool constrained = problem.num_constraints > 0;
  context.penalize = constrained && !algorithm->constraints;
  opt.set_min_objective(objective, &context);
  if (constrained && algorithm->constraints) {
    opt.add_inequality_mconstraint(
        constraints, &context,
        std::vector<double>(problem.num_constraints, settings.constraint_tolerance));
  }

  opt.set_maxeval(settings.max_evaluations);
  if (settings.x_tolerance > 0) opt.set_xtol_abs(settings.x_tolerance);
  if (settings.f_tolerance > 0) opt.set_ftol_rel(settings.f_tolerance);
  if (algorithm->local) opt.set_initial_step(settings.initial_step);
  if (algorithm->population && settings.population > 0) {
    opt.set_population(static_cast<unsigned>(settings.population));
  }

  std::vector<double> x = problem.initial;
  double f = 0;
  std::string reason;
  // NLopt's random state is per thread; seeding it right before optimize()
  // on this thread makes CRS2, ISRES and ESCH reproducible.
  nlopt::srand(static_cast<unsigned long>(settings.seed));
  try {
    reason = resultName(opt.optimize(x, f));
  } catch (const nlopt::roundoff_limited&) {
    reason = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    reason = "FORCED_STOP";
  } catch (const std::runtime_error& e) {
    // NLOPT_FAILURE; still reported with the best point seen.
    if (!context.error) reason = std::string("FAILURE (") + e.what() + ")";
  }
  if (context.error) std::rethrow_exception(context.error);

  const bool exhausted = context.budget_stop || ledger.remaining() == 0;
  if (context.budget_stop) reason = "budget exhausted";
  return ledger.result("nlopt: " + reason, exhausted);
}

}  // namespace hoptune::optimize::search
