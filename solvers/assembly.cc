#include "solvers/assembly.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "core/error.h"

namespace dvr::solvers {
namespace {

long hessian_key(int r, int c) { return (static_cast<long>(std::max(r, c)) << 32) | std::min(r, c); }

// How a bound holds a variable in the first-order check.
enum class Held : signed char { kFree, kLower, kUpper, kConstant };

// Multiplier estimation passes of stationarity(): each releases the wrong-sign rows and bounds.
constexpr int kMaxSignPasses = 8;

}  // namespace

ProgramAssembly::ProgramAssembly(const Program& program) : program_(program), n_(program.num_variables()) {
  lower_.resize(static_cast<std::size_t>(n_));
  upper_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    lower_[i] = program.variable(i).lower;
    upper_[i] = program.variable(i).upper;
  }
  m_eq_ = program.num_rows(RowType::kEquality);
  m_ineq_ = program.num_rows(RowType::kInequality);
  m_sos_ = program.num_rows(RowType::kSumOfSquares);

  std::map<long, int> hess_slots;  // set-up only
  auto hess_slot = [&](int r, int c) {
    auto [it, inserted] = hess_slots.emplace(hessian_key(r, c), static_cast<int>(h_rows_.size()));
    if (inserted) {
      h_rows_.push_back(std::max(r, c));
      h_cols_.push_back(std::min(r, c));
    }
    return it->second;
  };

  int eq_row = 0, ineq_row = m_eq_, sos_row = 0;
  blocks_.reserve(program.evaluators().size());
  for (const auto& owned : program.evaluators()) {
    const Evaluator& e = *owned;
    Block b;
    b.evaluator = &e;
    b.type = e.row_type();
    b.vars = e.variables();
    b.sparsity = e.jacobian_sparsity();
    for (const auto& [r, c] : b.sparsity) {
      DVR_DEMAND(r >= 0 && r < e.num_rows() && c >= 0 && c < e.num_local_variables(),
                 "evaluator " << e.name() << ": sparsity entry (" << r << ", " << c << ") out of range");
    }
    b.x_local.resize(b.vars.size());
    b.rows.resize(static_cast<std::size_t>(e.num_rows()));
    b.jac.resize(b.sparsity.size());
    b.jac_offset = -1;
    switch (b.type) {
      case RowType::kCost:
        has_cost_ = true;
        b.row_offset = 0;
        break;
      case RowType::kSumOfSquares:
        b.row_offset = sos_row;
        b.jac_offset = static_cast<int>(rj_rows_.size());
        for (const auto& [r, c] : b.sparsity) {
          rj_rows_.push_back(sos_row + r);
          rj_cols_.push_back(b.vars[c]);
        }
        sos_row += e.num_rows();
        break;
      case RowType::kEquality:
      case RowType::kInequality: {
        int& next = b.type == RowType::kEquality ? eq_row : ineq_row;
        b.row_offset = next;
        b.jac_offset = static_cast<int>(cj_rows_.size());
        for (const auto& [r, c] : b.sparsity) {
          cj_rows_.push_back(next + r);
          cj_cols_.push_back(b.vars[c]);
        }
        next += e.num_rows();
        break;
      }
    }
    if (b.type == RowType::kSumOfSquares) {
      // Gauss-Newton 2 J^T J: every pair of entries that share a row.
      std::vector<std::vector<int>> entries_of_row(static_cast<std::size_t>(e.num_rows()));
      for (int k = 0; k < static_cast<int>(b.sparsity.size()); ++k) entries_of_row[b.sparsity[k].first].push_back(k);
      for (const auto& entries : entries_of_row) {
        for (std::size_t i = 0; i < entries.size(); ++i) {
          for (std::size_t j = 0; j <= i; ++j) {
            int gi = b.vars[b.sparsity[entries[i]].second], gj = b.vars[b.sparsity[entries[j]].second];
            b.gn_pairs.push_back({entries[i], entries[j], hess_slot(gi, gj)});
          }
        }
      }
    }
    if (e.has_hessian()) {
      for (const auto& [r, c] : e.hessian_sparsity()) {
        DVR_DEMAND(r >= 0 && c >= 0 && r < e.num_local_variables() && c < e.num_local_variables(),
                   "evaluator " << e.name() << ": Hessian entry out of range");
        b.hess_index.push_back(hess_slot(b.vars[r], b.vars[c]));
      }
      b.hess_values.resize(b.hess_index.size());
      b.hess_weights.resize(static_cast<std::size_t>(e.num_rows()));
    } else if (b.type != RowType::kSumOfSquares) {
      hessian_complete_ = false;
    }
    blocks_.push_back(std::move(b));
  }
  cached_x_.resize(static_cast<std::size_t>(n_));
}

bool ProgramAssembly::evaluate(const double* x, bool with_jacobian) {
  if (cache_valid_ && (cache_has_jacobian_ || !with_jacobian) &&
      (n_ == 0 || std::memcmp(x, cached_x_.data(), sizeof(double) * static_cast<std::size_t>(n_)) == 0)) {
    return false;
  }
  for (Block& b : blocks_) {
    for (std::size_t i = 0; i < b.vars.size(); ++i) b.x_local[i] = x[b.vars[i]];
    b.evaluator->evaluate(b.x_local.data(), b.rows.data(), with_jacobian ? b.jac.data() : nullptr);
  }
  if (n_ > 0) std::memcpy(cached_x_.data(), x, sizeof(double) * static_cast<std::size_t>(n_));
  cache_valid_ = true;
  cache_has_jacobian_ = with_jacobian;
  ++evaluations_;
  return true;
}

double ProgramAssembly::objective() const {
  double f = 0.0;
  for (const Block& b : blocks_) {
    if (b.type == RowType::kCost) {
      for (double r : b.rows) f += r;
    } else if (b.type == RowType::kSumOfSquares) {
      for (double r : b.rows) f += r * r;
    }
  }
  return f;
}

void ProgramAssembly::gradient(double* grad) const {
  DVR_DEMAND(cache_has_jacobian_, "gradient() needs evaluate(x, true)");
  std::fill(grad, grad + n_, 0.0);
  for (const Block& b : blocks_) {
    if (b.type == RowType::kCost) {
      for (std::size_t k = 0; k < b.sparsity.size(); ++k) grad[b.vars[b.sparsity[k].second]] += b.jac[k];
    } else if (b.type == RowType::kSumOfSquares) {
      for (std::size_t k = 0; k < b.sparsity.size(); ++k) {
        grad[b.vars[b.sparsity[k].second]] += 2.0 * b.rows[b.sparsity[k].first] * b.jac[k];
      }
    }
  }
}

void ProgramAssembly::constraints(double* g) const {
  for (const Block& b : blocks_) {
    if (b.type == RowType::kEquality || b.type == RowType::kInequality) {
      std::copy(b.rows.begin(), b.rows.end(), g + b.row_offset);
    }
  }
}

void ProgramAssembly::constraint_jacobian(double* values) const {
  DVR_DEMAND(cache_has_jacobian_, "constraint_jacobian() needs evaluate(x, true)");
  for (const Block& b : blocks_) {
    if (b.type == RowType::kEquality || b.type == RowType::kInequality) {
      std::copy(b.jac.begin(), b.jac.end(), values + b.jac_offset);
    }
  }
}

void ProgramAssembly::residuals(double* r) const {
  for (const Block& b : blocks_) {
    if (b.type == RowType::kSumOfSquares) std::copy(b.rows.begin(), b.rows.end(), r + b.row_offset);
  }
}

void ProgramAssembly::residual_jacobian(double* values) const {
  DVR_DEMAND(cache_has_jacobian_, "residual_jacobian() needs evaluate(x, true)");
  for (const Block& b : blocks_) {
    if (b.type == RowType::kSumOfSquares) std::copy(b.jac.begin(), b.jac.end(), values + b.jac_offset);
  }
}

void ProgramAssembly::hessian(double objective_factor, const double* multipliers, double* values) {
  DVR_DEMAND(cache_has_jacobian_, "hessian() needs evaluate(x, true)");
  std::fill(values, values + h_rows_.size(), 0.0);
  for (Block& b : blocks_) {
    if (b.type == RowType::kSumOfSquares) {
      for (const auto& [a, c, slot] : b.gn_pairs) {
        // d^2/dxi dxj sum r^2 ~ 2 sum_r J_ri J_rj; a diagonal pair appears once, an off-diagonal
        // pair once per ordered (i > j) entry pair of the row.
        values[slot] += 2.0 * objective_factor * b.jac[a] * b.jac[c];
      }
    }
    if (b.hess_index.empty()) continue;
    const int rows = static_cast<int>(b.rows.size());
    for (int r = 0; r < rows; ++r) {
      switch (b.type) {
        case RowType::kCost: b.hess_weights[r] = objective_factor; break;
        case RowType::kSumOfSquares: b.hess_weights[r] = 2.0 * objective_factor * b.rows[r]; break;
        default: b.hess_weights[r] = multipliers ? multipliers[b.row_offset + r] : 0.0; break;
      }
    }
    b.evaluator->hessian(b.x_local.data(), b.hess_weights.data(), b.hess_values.data());
    for (std::size_t k = 0; k < b.hess_index.size(); ++k) values[b.hess_index[k]] += b.hess_values[k];
  }
}

double ProgramAssembly::max_violation(const double* x) {
  evaluate(x, false);
  double worst = 0.0;
  for (const Block& b : blocks_) {
    if (b.type == RowType::kEquality) {
      for (double r : b.rows) worst = std::max(worst, std::isnan(r) ? kInf : std::abs(r));
    } else if (b.type == RowType::kInequality) {
      for (double r : b.rows) worst = std::max(worst, std::isnan(r) ? kInf : std::max(r, 0.0));
    }
  }
  for (int i = 0; i < n_; ++i) {
    if (std::isnan(x[i])) return kInf;
    worst = std::max({worst, lower_[i] - x[i], x[i] - upper_[i]});
  }
  return worst;
}

std::vector<Violation> ProgramAssembly::violations(const double* x, double tolerance) {
  evaluate(x, false);
  std::vector<Violation> out;
  for (const Block& b : blocks_) {
    if (b.type != RowType::kEquality && b.type != RowType::kInequality) continue;
    for (int r = 0; r < static_cast<int>(b.rows.size()); ++r) {
      const double v = b.rows[r];
      const bool bad = std::isnan(v) || (b.type == RowType::kEquality ? std::abs(v) > tolerance : v > tolerance);
      if (bad) out.push_back(Violation{b.evaluator->row_label(r), b.type, v});
    }
  }
  for (int i = 0; i < n_; ++i) {
    if (std::isnan(x[i]) || x[i] < lower_[i] - tolerance || x[i] > upper_[i] + tolerance) {
      out.push_back(Violation{"bounds(" + program_.variable(i).name + ")", RowType::kInequality,
                              std::max(lower_[i] - x[i], x[i] - upper_[i])});
    }
  }
  return out;
}

double ProgramAssembly::cost_at(const double* x) {
  evaluate(x, false);
  return objective();
}

double ProgramAssembly::stationarity(const double* x, double active_tolerance) {
  evaluate(x, true);
  const int m = num_constraints();
  const std::size_t nnz = cj_rows_.size();
  std::vector<double> grad(static_cast<std::size_t>(n_)), g(static_cast<std::size_t>(m)), jac(nnz);
  gradient(grad.data());
  constraints(g.data());
  constraint_jacobian(jac.data());

  std::vector<Held> held(static_cast<std::size_t>(n_), Held::kFree);
  for (int i = 0; i < n_; ++i) {
    const bool at_lower = x[i] <= lower_[i] + active_tolerance;
    const bool at_upper = x[i] >= upper_[i] - active_tolerance;
    if (lower_[i] == upper_[i] || (at_lower && at_upper)) {
      held[i] = Held::kConstant;
    } else if (at_lower) {
      held[i] = Held::kLower;
    } else if (at_upper) {
      held[i] = Held::kUpper;
    }
  }
  // Active rows, numbered into the unknowns of the estimate (-1: inactive).
  std::vector<int> slot(static_cast<std::size_t>(m), -1);
  std::vector<char> active(static_cast<std::size_t>(m), 0);
  for (int k = 0; k < m; ++k) active[k] = k < m_eq_ || g[k] >= -active_tolerance;

  std::vector<double> lambda(static_cast<std::size_t>(m), 0.0), r(grad);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(nnz);
  auto lagrangian_gradient = [&] {
    r = grad;
    for (std::size_t e = 0; e < nnz; ++e) r[cj_cols_[e]] += lambda[cj_rows_[e]] * jac[e];
  };
  for (int pass = 0; pass < kMaxSignPasses; ++pass) {
    int a = 0;
    for (int k = 0; k < m; ++k) slot[k] = active[k] ? a++ : -1;
    std::fill(lambda.begin(), lambda.end(), 0.0);
    if (a > 0) {
      // min over lambda of |(grad f + J_A^T lambda)_F|^2 on the free variables F: the normal
      // equations (J_AF J_AF^T + delta I) lambda = -J_AF grad_F, delta against rank deficiency
      // (duplicate or constant rows).
      triplets.clear();
      for (std::size_t e = 0; e < nnz; ++e) {
        if (slot[cj_rows_[e]] >= 0 && held[cj_cols_[e]] == Held::kFree) {
          triplets.emplace_back(slot[cj_rows_[e]], cj_cols_[e], jac[e]);
        }
      }
      Eigen::SparseMatrix<double> j_af(a, n_);
      j_af.setFromTriplets(triplets.begin(), triplets.end());
      Eigen::VectorXd grad_f = Eigen::Map<const Eigen::VectorXd>(grad.data(), n_);
      for (int i = 0; i < n_; ++i) {
        if (held[i] != Held::kFree) grad_f[i] = 0.0;
      }
      Eigen::SparseMatrix<double> normal = j_af * j_af.transpose();
      double diagonal = 0.0;
      for (int k = 0; k < a; ++k) diagonal = std::max(diagonal, normal.coeff(k, k));
      Eigen::SparseMatrix<double> identity(a, a);
      identity.setIdentity();
      normal += (1e-12 * std::max(diagonal, 1e-300)) * identity;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
      if (ldlt.info() != Eigen::Success) break;  // lambda = 0: the measure is the plain gradient
      const Eigen::VectorXd estimate = ldlt.solve(-(j_af * grad_f));
      for (int k = 0; k < m; ++k) {
        if (slot[k] >= 0 && std::isfinite(estimate[slot[k]])) lambda[k] = estimate[slot[k]];
      }
    }
    lagrangian_gradient();
    bool released = false;
    for (int k = m_eq_; k < m; ++k) {
      if (active[k] && lambda[k] < 0.0) {
        active[k] = 0;
        released = true;
      }
    }
    for (int i = 0; i < n_; ++i) {
      if ((held[i] == Held::kLower && r[i] < 0.0) || (held[i] == Held::kUpper && r[i] > 0.0)) {
        held[i] = Held::kFree;  // released for the estimate; still projected below
        released = true;
      }
    }
    if (!released) break;
  }
  for (int k = m_eq_; k < m; ++k) lambda[k] = std::max(lambda[k], 0.0);
  lagrangian_gradient();

  double scale = 1.0, worst = 0.0;
  for (int i = 0; i < n_; ++i) scale = std::max(scale, std::abs(grad[i]));
  std::vector<double> row_size(static_cast<std::size_t>(m), 0.0);
  for (std::size_t e = 0; e < nnz; ++e) row_size[cj_rows_[e]] = std::max(row_size[cj_rows_[e]], std::abs(jac[e]));
  for (int k = 0; k < m; ++k) scale = std::max(scale, std::abs(lambda[k]) * row_size[k]);
  for (int i = 0; i < n_; ++i) {
    if (lower_[i] == upper_[i]) continue;
    double part = r[i];
    if (x[i] <= lower_[i] + active_tolerance) part = std::min(part, 0.0);
    if (x[i] >= upper_[i] - active_tolerance) part = std::max(part, 0.0);
    worst = std::max(worst, std::isnan(part) ? kInf : std::abs(part));
  }
  return worst / scale;
}

void apply_evaluator_exception(const std::exception_ptr& error, const std::string& solver_id, Result& result) {
  if (!error) return;
  try {
    std::rethrow_exception(error);
  } catch (const core::InternalError&) {
    throw;
  } catch (...) {
    result.status = Status::kSolverError;
    result.message = solver_id + ": evaluation failed: " + core::current_exception_message();
  }
}

void ProgramAssembly::clamp_to_bounds(std::vector<double>& x) const {
  DVR_DEMAND(x.size() == lower_.size(), "clamp_to_bounds: " << x.size() << " values for " << lower_.size() << " variables");
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lower_[i], upper_[i]);
}

void finalize_result(ProgramAssembly& assembly, const std::vector<double>& x, const Options& options,
                     Result& result) {
  result.x = x;
  if (static_cast<int>(x.size()) != assembly.num_variables()) {
    result.status = Status::kSolverError;
    result.message += " (backend returned a point of the wrong size)";
    return;
  }
  // Evaluations at the final point: an InternalError propagates, any other exception ends the
  // result as kSolverError.
  auto evaluated = [&result](auto&& evaluate) {
    try {
      evaluate();
      return true;
    } catch (const core::InternalError&) {
      throw;
    } catch (...) {
      result.status = Status::kSolverError;
      result.message += "; evaluation at the final point failed: " + core::current_exception_message();
      return false;
    }
  };
  const bool evaluated_all = evaluated([&] {
    // One evaluation serves all checks: the first-order check of a success needs the Jacobians.
    if (result.status == Status::kSuccess) assembly.evaluate(x.data(), true);
    result.cost = assembly.cost_at(x.data());
    result.max_violation = assembly.max_violation(x.data());
    result.violations = assembly.violations(x.data(), options.feasibility_tolerance);
  });
  if (!evaluated_all || result.status != Status::kSuccess) return;
  bool finite = std::isfinite(result.cost);
  for (double v : x) finite = finite && std::isfinite(v);
  if (!finite) {
    result.status = Status::kSolverError;
    result.message += " (non-finite solution)";
    return;
  }
  if (result.max_violation > options.feasibility_tolerance) {
    result.status = Status::kInfeasible;
    result.message += " (re-check: max violation " + std::to_string(result.max_violation) + " > tolerance " +
                      std::to_string(options.feasibility_tolerance) + ")";
    return;
  }
  if (!evaluated([&] { result.stationarity = assembly.stationarity(x.data(), options.feasibility_tolerance); })) return;
  if (!(result.stationarity <= options.stationarity_tolerance)) {
    result.status = Status::kNotStationary;
    result.message += " (first-order check: projected Lagrangian gradient " + std::to_string(result.stationarity) +
                      " relative > stationarity_tolerance " + std::to_string(options.stationarity_tolerance) +
                      "; a feasible point, not an optimum)";
  }
}

}  // namespace dvr::solvers
