#include "tests/testing/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace dvr::testing {
namespace {

using solvers::Evaluator;
using solvers::SparsityEntry;

DerivativeCheckReport failure(const Evaluator& e, const std::string& what) {
  DerivativeCheckReport r;
  r.ok = false;
  r.message = "evaluator '" + e.name() + "': " + what;
  return r;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

// Tracks the worst entry of a dense analytic/numeric comparison.
class Comparison {
 public:
  explicit Comparison(const DerivativeCheckOptions& o) : o_(o) {}
  void add(int row, int col, double analytic, double numeric, bool declared) {
    ++r_.entries_checked;
    const double allowed = o_.absolute_tolerance + o_.relative_tolerance * std::max(std::abs(analytic), std::abs(numeric));
    const double diff = std::abs(analytic - numeric);
    const double ratio = std::isfinite(diff) ? diff / allowed : std::numeric_limits<double>::infinity();
    if (ratio > r_.worst_ratio || r_.worst_row < 0) {
      r_.worst_ratio = ratio;
      r_.worst_row = row;
      r_.worst_col = col;
      r_.analytic = analytic;
      r_.numeric = numeric;
      r_.outside_sparsity = !declared;
    }
  }
  DerivativeCheckReport finish(const Evaluator& e, const char* what) {
    r_.ok = r_.worst_ratio <= 1.0;
    std::ostringstream out;
    out.precision(10);
    out << "evaluator '" << e.name() << "': " << what;
    if (r_.worst_row < 0) {
      out << ": no entries";
    } else {
      out << " worst entry (" << r_.worst_row << ", " << r_.worst_col << ")"
          << (r_.outside_sparsity ? " [outside the declared sparsity]" : "") << ": analytic " << r_.analytic
          << " vs numeric " << r_.numeric << ", error " << r_.worst_ratio << " x allowed";
    }
    out << (r_.ok ? " (ok)" : " (FAILED)");
    r_.message = out.str();
    return r_;
  }

 private:
  const DerivativeCheckOptions& o_;
  DerivativeCheckReport r_;
};

std::string check_sparsity(const std::vector<SparsityEntry>& entries, int rows, int cols, bool lower_triangle) {
  std::set<SparsityEntry> seen;
  for (const auto& [r, c] : entries) {
    std::ostringstream where;
    where << "(" << r << ", " << c << ")";
    if (r < 0 || r >= rows || c < 0 || c >= cols) return "sparsity entry " + where.str() + " out of range";
    if (lower_triangle && r < c) return "Hessian entry " + where.str() + " is above the diagonal";
    if (!seen.insert({r, c}).second) return "duplicate sparsity entry " + where.str();
  }
  return "";
}

// Dense row-major Jacobian (rows x cols) of e at x from its declared sparsity.
bool analytic_jacobian(const Evaluator& e, const std::vector<SparsityEntry>& sparsity, const std::vector<double>& x,
                       std::vector<double>& dense) {
  std::vector<double> rows(static_cast<std::size_t>(e.num_rows()));
  std::vector<double> values(sparsity.size());
  e.evaluate(x.data(), rows.data(), values.data());
  const int cols = e.num_local_variables();
  dense.assign(static_cast<std::size_t>(e.num_rows() * cols), 0.0);
  for (std::size_t k = 0; k < sparsity.size(); ++k) dense[sparsity[k].first * cols + sparsity[k].second] = values[k];
  return all_finite(values) && all_finite(rows);
}

double step_for(double x, const DerivativeCheckOptions& o) { return o.step * std::max(1.0, std::abs(x)); }

}  // namespace

DerivativeCheckReport check_jacobian(const Evaluator& e, const std::vector<double>& x_local,
                                     const DerivativeCheckOptions& options) {
  const int n = e.num_local_variables(), m = e.num_rows();
  if (static_cast<int>(x_local.size()) != n) {
    return failure(e, "point has " + std::to_string(x_local.size()) + " values, evaluator has " + std::to_string(n) +
                          " variables");
  }
  const std::vector<SparsityEntry> sparsity = e.jacobian_sparsity();
  if (auto bad = check_sparsity(sparsity, m, n, false); !bad.empty()) return failure(e, bad);

  std::vector<double> dense;
  if (!analytic_jacobian(e, sparsity, x_local, dense)) return failure(e, "non-finite rows or Jacobian at the point");
  std::vector<double> rows_with(static_cast<std::size_t>(m)), rows_without(static_cast<std::size_t>(m));
  {
    std::vector<double> scratch(sparsity.size());
    e.evaluate(x_local.data(), rows_with.data(), scratch.data());
    e.evaluate(x_local.data(), rows_without.data(), nullptr);
    for (int i = 0; i < m; ++i) {
      if (rows_with[i] != rows_without[i]) {
        return failure(e, "row " + std::to_string(i) + " differs with and without the Jacobian requested");
      }
    }
  }
  std::vector<bool> declared(static_cast<std::size_t>(m * n), false);
  for (const auto& [r, c] : sparsity) declared[r * n + c] = true;

  Comparison cmp(options);
  std::vector<double> x = x_local, plus(static_cast<std::size_t>(m)), minus(static_cast<std::size_t>(m));
  for (int j = 0; j < n; ++j) {
    const double h = step_for(x_local[j], options);
    x[j] = x_local[j] + h;
    e.evaluate(x.data(), plus.data(), nullptr);
    x[j] = x_local[j] - h;
    e.evaluate(x.data(), minus.data(), nullptr);
    x[j] = x_local[j];
    for (int i = 0; i < m; ++i) {
      cmp.add(i, j, dense[i * n + j], (plus[i] - minus[i]) / (2.0 * h), declared[i * n + j]);
    }
  }
  return cmp.finish(e, "Jacobian");
}

DerivativeCheckReport check_hessian(const Evaluator& e, const std::vector<double>& x_local,
                                    const std::vector<double>& weights, const DerivativeCheckOptions& options) {
  const int n = e.num_local_variables(), m = e.num_rows();
  if (!e.has_hessian()) return failure(e, "supplies no Hessian");
  if (static_cast<int>(x_local.size()) != n || static_cast<int>(weights.size()) != m) {
    return failure(e, "point or weights of the wrong size");
  }
  const std::vector<SparsityEntry> jac_sparsity = e.jacobian_sparsity();
  const std::vector<SparsityEntry> sparsity = e.hessian_sparsity();
  if (auto bad = check_sparsity(jac_sparsity, m, n, false); !bad.empty()) return failure(e, bad);
  if (auto bad = check_sparsity(sparsity, n, n, true); !bad.empty()) return failure(e, bad);

  std::vector<double> values(sparsity.size());
  e.hessian(x_local.data(), weights.data(), values.data());
  if (!all_finite(values)) return failure(e, "non-finite Hessian at the point");
  std::vector<double> analytic(static_cast<std::size_t>(n * n), 0.0);
  std::vector<bool> declared(static_cast<std::size_t>(n * n), false);
  for (std::size_t k = 0; k < sparsity.size(); ++k) {
    analytic[sparsity[k].first * n + sparsity[k].second] = values[k];
    declared[sparsity[k].first * n + sparsity[k].second] = true;
  }

  // numeric(k, j) = d/dx_j sum_i w_i J_ik, then symmetrized.
  std::vector<double> numeric(static_cast<std::size_t>(n * n), 0.0);
  std::vector<double> x = x_local, jp, jm;
  for (int j = 0; j < n; ++j) {
    const double h = step_for(x_local[j], options);
    x[j] = x_local[j] + h;
    const bool ok_p = analytic_jacobian(e, jac_sparsity, x, jp);
    x[j] = x_local[j] - h;
    const bool ok_m = analytic_jacobian(e, jac_sparsity, x, jm);
    x[j] = x_local[j];
    if (!ok_p || !ok_m) return failure(e, "non-finite Jacobian next to the point");
    for (int k = 0; k < n; ++k) {
      double d = 0.0;
      for (int i = 0; i < m; ++i) d += weights[i] * (jp[i * n + k] - jm[i * n + k]);
      numeric[k * n + j] = d / (2.0 * h);
    }
  }
  Comparison cmp(options);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c <= r; ++c) {
      const double sym = 0.5 * (numeric[r * n + c] + numeric[c * n + r]);
      cmp.add(r, c, analytic[r * n + c], sym, declared[r * n + c]);
    }
  }
  return cmp.finish(e, "Hessian");
}

namespace {
::testing::AssertionResult as_assertion(const DerivativeCheckReport& report) {
  if (report.ok) return ::testing::AssertionSuccess() << report.message;
  return ::testing::AssertionFailure() << report.message;
}
}  // namespace

::testing::AssertionResult jacobian_matches_finite_differences(const Evaluator& e, const std::vector<double>& x_local,
                                                               const DerivativeCheckOptions& options) {
  return as_assertion(check_jacobian(e, x_local, options));
}

::testing::AssertionResult hessian_matches_finite_differences(const Evaluator& e, const std::vector<double>& x_local,
                                                              const std::vector<double>& weights,
                                                              const DerivativeCheckOptions& options) {
  return as_assertion(check_hessian(e, x_local, weights, options));
}

::testing::AssertionResult derivatives_match_finite_differences(const solvers::Program& program,
                                                                const std::vector<double>& x,
                                                                const DerivativeCheckOptions& options) {
  if (static_cast<int>(x.size()) != program.num_variables()) {
    return ::testing::AssertionFailure() << "point has " << x.size() << " values, program has "
                                         << program.num_variables() << " variables";
  }
  std::string failures;
  int checked = 0;
  for (const auto& owned : program.evaluators()) {
    const Evaluator& e = *owned;
    std::vector<double> local;
    for (int v : e.variables()) local.push_back(x[static_cast<std::size_t>(v)]);
    std::vector<DerivativeCheckReport> reports{check_jacobian(e, local, options)};
    if (e.has_hessian()) {
      std::vector<double> w(static_cast<std::size_t>(e.num_rows()));
      for (std::size_t i = 0; i < w.size(); ++i) w[i] = 1.0 + 0.25 * static_cast<double>(i);
      reports.push_back(check_hessian(e, local, w, options));
    }
    for (const auto& r : reports) {
      ++checked;
      if (!r.ok) failures += (failures.empty() ? "" : "; ") + r.message;
    }
  }
  if (!failures.empty()) return ::testing::AssertionFailure() << failures;
  return ::testing::AssertionSuccess() << checked << " derivative checks passed";
}

}  // namespace dvr::testing
