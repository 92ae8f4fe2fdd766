#include "compiler/qlc/coupled_gain_nlp.h"

#include <cmath>
#include <exception>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace qlcc::qlc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class GainTnlp : public Ipopt::TNLP {
 public:
  GainTnlp(const GainEquations& eq, double N0, double mu0, double lo, double hi)
      : eq_(eq), N0_(N0), mu0_(mu0), lo_(lo), hi_(hi) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2, m = 2, nnz_jac_g = 4, nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    x_l[0] = lo_, x_u[0] = hi_;
    x_l[1] = -2e19, x_u[1] = 2e19;  // mu_u free
    g_l[0] = g_u[0] = 0.0;
    g_l[1] = g_u[1] = 0.0;
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    x[0] = N0_, x[1] = mu0_;
    return true;
  }
  bool eval_f(Index, const Number*, bool, Number& obj) override {
    obj = 0.0;
    return true;
  }
  bool eval_grad_f(Index, const Number*, bool, Number* g) override {
    g[0] = g[1] = 0.0;
    return true;
  }
  bool eval_g(Index, const Number* x, bool new_x, Index, Number* g) override {
    if (!Update(x, new_x)) return false;
    g[0] = value_.residual(0), g[1] = value_.residual(1);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (int k = 0; k < 4; ++k) iRow[k] = k / 2, jCol[k] = k % 2;
      return true;
    }
    if (!Update(x, new_x)) return false;
    for (int k = 0; k < 4; ++k) values[k] = value_.jacobian(k / 2, k % 2);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    x_[0] = x[0], x_[1] = x[1];
  }

  Ipopt::SolverReturn status() const { return status_; }
  double N() const { return x_[0]; }
  double mu() const { return x_[1]; }

 private:
  // One evaluation (residual and Jacobian together) per new point.
  bool Update(const Number* x, bool new_x) {
    if (!new_x && valid_ && x[0] == xc_[0] && x[1] == xc_[1]) return true;
    valid_ = false;
    if (!(x[0] > 0.0) || !std::isfinite(x[1])) return false;
    try {
      value_ = eq_.Evaluate(x[0], x[1], true);
    } catch (const std::exception&) {
      return false;  // Ipopt backtracks on an evaluation error
    }
    xc_[0] = x[0], xc_[1] = x[1];
    valid_ = true;
    return true;
  }

  const GainEquations& eq_;
  double N0_, mu0_, lo_, hi_;
  GainEquationValue value_;
  double xc_[2] = {0, 0};
  bool valid_ = false;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  double x_[2] = {0, 0};
};

}  // namespace

std::optional<CoupledGainNlpResult> SolveCoupledGainNlp(const GainEquations& equations, double N0,
                                                        double mu0, double n_lower, double n_upper,
                                                        const CoupledGainNlpOptions& options) {
  Ipopt::SmartPtr<GainTnlp> nlp = new GainTnlp(equations, N0, mu0, n_lower, n_upper);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  // Keep the start: it comes from the mean balance and is usually close.
  app->Options()->SetNumericValue("bound_push", 1e-10);
  app->Options()->SetNumericValue("bound_frac", 1e-10);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return std::nullopt;
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  if (status == Ipopt::Invalid_Problem_Definition || status == Ipopt::Invalid_Option ||
      status == Ipopt::Internal_Error || status == Ipopt::Unrecoverable_Exception ||
      status == Ipopt::NonIpopt_Exception_Thrown || status == Ipopt::Insufficient_Memory) {
    return std::nullopt;
  }
  CoupledGainNlpResult r;
  r.N = nlp->N();
  r.mu_u = nlp->mu();
  r.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  r.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  try {
    const GainEquationValue v = equations.Evaluate(r.N, r.mu_u, false);
    r.residual = v.residual.cwiseAbs().maxCoeff();
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return r;
}

}  // namespace qlcc::qlc
