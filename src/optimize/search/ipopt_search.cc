/// @file
/// Constrained refinement with Ipopt 3.11 through its C++ TNLP interface:
/// minimize f(u) subject to g(u) <= 0 and u ∈ [0,1]^n, with first
/// derivatives by finite differences (finite_difference.h) and an L-BFGS
/// Hessian (hessian_approximation = limited-memory).
///
/// - Each gradient is ONE batch: the stencil around u, plus u itself when it
///   was not the last point evaluated. The objective gradient and the
///   constraint Jacobian come from the same batch; a one-entry cache for
///   points and one for derivatives make Ipopt's separate callbacks at the
///   same u cost nothing more.
/// - Budget: intermediate_callback stops Ipopt (User_Requested_Stop) when
///   the rest of the budget cannot pay for one more iteration (a trial point
///   plus a gradient batch). A callback that would still exceed it returns
///   false without evaluating, so the budget is never exceeded.
/// - bound_relax_factor = 0 keeps every iterate inside the box, so the
///   evaluator sees the points Ipopt asked for.
/// - Ipopt reads no options file (it is initialized from an empty stream) and
///   prints nothing (print_level 0, banner off).
/// - One global mutex serializes solves: MUMPS in Ipopt 3.11 is not
///   thread-safe. SimTK::Optimizer(InteriorPoint), which carries its own copy
///   of Ipopt's C API, must not be used in the same binary.
/// - Exceptions thrown by the evaluator are kept, the callback returns false,
///   intermediate_callback stops Ipopt, and runIpopt rethrows them.

#include <algorithm>
#include <cstring>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "optimize/search/algorithms.h"
#include "optimize/search/finite_difference.h"

namespace hoptune::optimize::search {

namespace {

/// Serializes every Ipopt solve in the process.
std::mutex& ipoptMutex() {
  static std::mutex mutex;
  return mutex;
}

/// Ipopt's constraints are g_L <= g(u) <= g_U; values <= −1e19 mean "no bound"
/// (nlp_lower_bound_inf). Ours are g(u) <= 0.
constexpr double kNoLowerBound = -1e20;

const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown status";
}

class FiniteDifferenceNlp : public Ipopt::TNLP {
 public:
  FiniteDifferenceNlp(const Problem& problem, const Settings& settings, EvaluationLedger& ledger)
      : problem_(problem),
        ledger_(ledger),
        n_(problem.dimension),
        m_(problem.num_constraints),
        fd_(problem.dimension, settings.ipopt.fd_step, settings.ipopt.central_differences),
        // The widest gradient batch: the full stencil plus the base point.
        max_gradient_batch_(settings.ipopt.central_differences ? 2 * n_ + 1 : n_ + 1) {}

  bool budgetStop() const { return budget_stop_; }
  std::exception_ptr error() const { return error_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;  // dense
    nnz_h_lag = 0;        // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::fill(x_l, x_l + n, 0.0);
    std::fill(x_u, x_u + n, 1.0);
    std::fill(g_l, g_l + m, kNoLowerBound);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* /*z_L*/, Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/,
                          bool init_lambda, Ipopt::Number* /*lambda*/) override {
    if (!init_x || init_z || init_lambda) return false;  // no warm start offered
    std::copy(problem_.initial.begin(), problem_.initial.end(), x);
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Number& obj_value) override {
    const Evaluation* e = pointAt(n, x);
    if (!e) return false;
    obj_value = e->objective;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
              Ipopt::Number* g) override {
    const Evaluation* e = pointAt(n, x);
    if (!e) return false;
    std::copy(e->constraints.begin(), e->constraints.begin() + m, g);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
                   Ipopt::Number* grad_f) override {
    if (!derivativesAt(n, x)) return false;
    std::copy(gradient_.begin(), gradient_.end(), grad_f);
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
                  Ipopt::Index /*nele_jac*/, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (!values) {
      // Dense structure, row-major: entry i·n + j is ∂g_i/∂u_j.
      for (Ipopt::Index i = 0; i < m; ++i) {
        for (Ipopt::Index j = 0; j < n; ++j) {
          iRow[i * n + j] = i;
          jCol[i * n + j] = j;
        }
      }
      return true;
    }
    if (!derivativesAt(n, x)) return false;
    std::copy(jacobian_.begin(), jacobian_.end(), values);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Ipopt::Index /*iter*/,
                             Ipopt::Number /*obj_value*/, Ipopt::Number /*inf_pr*/,
                             Ipopt::Number /*inf_du*/, Ipopt::Number /*mu*/,
                             Ipopt::Number /*d_norm*/, Ipopt::Number /*regularization_size*/,
                             Ipopt::Number /*alpha_du*/, Ipopt::Number /*alpha_pr*/,
                             Ipopt::Index /*ls_trials*/, const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    if (error_) return false;
    if (ledger_.remaining() < 1 + max_gradient_batch_) budget_stop_ = true;
    return !budget_stop_;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Ipopt::Index /*n*/,
                         const Ipopt::Number* /*x*/, const Ipopt::Number* /*z_L*/,
                         const Ipopt::Number* /*z_U*/, Ipopt::Index /*m*/,
                         const Ipopt::Number* /*g*/, const Ipopt::Number* /*lambda*/,
                         Ipopt::Number /*obj_value*/, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    // The ledger already holds the best point evaluated.
  }

 private:
  static bool same(const std::vector<double>& a, const Ipopt::Number* x, int n) {
    return static_cast<int>(a.size()) == n && std::memcmp(a.data(), x, n * sizeof(double)) == 0;
  }

  /// Evaluates a batch through the ledger unless the budget or an earlier
  /// error forbids it; returns false then.
  bool evaluate(std::vector<std::vector<double>> batch, std::vector<Evaluation>& out) {
    if (error_) return false;
    if (static_cast<int>(batch.size()) > ledger_.remaining()) {
      budget_stop_ = true;
      return false;
    }
    try {
      out = ledger_.evaluate(std::move(batch));
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
    return true;
  }

  const Evaluation* pointAt(int n, const Ipopt::Number* x) {
    if (have_point_ && same(point_x_, x, n)) return &point_;
    std::vector<Evaluation> out;
    std::vector<double> u(x, x + n);
    if (!evaluate({u}, out)) return nullptr;
    point_x_ = std::move(u);
    point_ = std::move(out.front());
    have_point_ = true;
    return &point_;
  }

  bool derivativesAt(int n, const Ipopt::Number* x) {
    if (have_derivatives_ && same(derivatives_x_, x, n)) return true;
    std::vector<double> u(x, x + n);
    std::vector<std::vector<double>> batch = fd_.stencil(u);
    const bool need_base = !(have_point_ && same(point_x_, x, n));
    if (need_base) batch.insert(batch.begin(), u);
    std::vector<Evaluation> out;
    if (!evaluate(std::move(batch), out)) return false;
    if (need_base) {
      point_x_ = u;
      point_ = out.front();
      have_point_ = true;
      out.erase(out.begin());
    }
    fd_.assemble(u, point_, out, gradient_, jacobian_);
    derivatives_x_ = std::move(u);
    have_derivatives_ = true;
    return true;
  }

  const Problem& problem_;
  EvaluationLedger& ledger_;
  const int n_;
  const int m_;
  const FiniteDifference fd_;
  const int max_gradient_batch_;

  bool have_point_ = false;
  std::vector<double> point_x_;
  Evaluation point_;
  bool have_derivatives_ = false;
  std::vector<double> derivatives_x_;
  std::vector<double> gradient_;
  std::vector<double> jacobian_;

  bool budget_stop_ = false;
  std::exception_ptr error_;
};

}  // namespace

Result runIpopt(const Problem& problem, const Settings& settings, EvaluationLedger& ledger) {
  const std::lock_guard<std::mutex> lock(ipoptMutex());

  Ipopt::SmartPtr<FiniteDifferenceNlp> nlp = new FiniteDifferenceNlp(problem, settings, ledger);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const int per_iteration =
      1 + (settings.ipopt.central_differences ? 2 : 1) * problem.dimension;
  const int max_iter = settings.ipopt.max_iterations > 0
                           ? settings.ipopt.max_iterations
                           : std::max(1, settings.max_evaluations / per_iteration);
  auto options = app->Options();
  options->SetIntegerValue("print_level", 0);
  options->SetStringValue("sb", "yes");  // no banner
  options->SetStringValue("hessian_approximation", "limited-memory");
  options->SetIntegerValue("max_iter", max_iter);
  options->SetNumericValue("tol", settings.ipopt.tolerance);
  // constr_viol_tol must be > 0; a zero constraint_tolerance asks for the
  // smallest violation Ipopt can reach.
  options->SetNumericValue("constr_viol_tol", std::max(settings.constraint_tolerance, 1e-12));
  options->SetNumericValue("bound_relax_factor", 0.0);

  std::istringstream no_options_file;
  Ipopt::ApplicationReturnStatus status = app->Initialize(no_options_file);
  if (status == Ipopt::Solve_Succeeded) {
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  }
  if (nlp->error()) std::rethrow_exception(nlp->error());

  const bool exhausted = nlp->budgetStop();
  const std::string name = statusName(status);
  return ledger.result(exhausted ? "ipopt: budget exhausted (" + name + ")" : "ipopt: " + name,
                       exhausted);
}

}  // namespace hoptune::optimize::search
