// Self-test of the finite-difference derivative checker: it passes correct derivatives and
// catches a wrong Jacobian entry, a missing sparsity entry, a wrong Hessian and bad structure.
#include "tests/testing/jacobian_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvr::testing {
namespace {

using solvers::Evaluator;
using solvers::RowType;
using solvers::SparsityEntry;

// rows: r0 = sin(x0) * x1, r1 = x1^3 (local vars (x0, x1)); `mistake` selects a planted bug.
enum class Mistake { kNone, kWrongEntry, kMissingSparsity, kWrongHessian, kHessianMissingEntry, kDuplicate };

class Planted : public Evaluator {
 public:
  explicit Planted(Mistake m) : Evaluator("planted", RowType::kEquality, 2, {0, 1}), m_(m) {}
  std::vector<SparsityEntry> jacobian_sparsity() const override {
    if (m_ == Mistake::kMissingSparsity) return {{0, 0}, {1, 1}};  // drops d r0 / d x1
    if (m_ == Mistake::kDuplicate) return {{0, 0}, {0, 1}, {1, 1}, {0, 1}};
    return {{0, 0}, {0, 1}, {1, 1}};
  }
  void evaluate(const double* x, double* rows, double* jac) const override {
    rows[0] = std::sin(x[0]) * x[1];
    rows[1] = x[1] * x[1] * x[1];
    if (!jac) return;
    if (m_ == Mistake::kMissingSparsity) {
      jac[0] = std::cos(x[0]) * x[1];
      jac[1] = 3 * x[1] * x[1];
      return;
    }
    jac[0] = std::cos(x[0]) * x[1];
    jac[1] = std::sin(x[0]);
    jac[2] = m_ == Mistake::kWrongEntry ? 2 * x[1] * x[1] : 3 * x[1] * x[1];
    if (m_ == Mistake::kDuplicate) jac[3] = 0.0;
  }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override {
    if (m_ == Mistake::kHessianMissingEntry) return {{0, 0}, {1, 1}};
    return {{0, 0}, {1, 0}, {1, 1}};
  }
  void hessian(const double* x, const double* w, double* v) const override {
    // r0: [[-sin x0 * x1, cos x0], [cos x0, 0]]; r1: [[0, 0], [0, 6 x1]].
    if (m_ == Mistake::kHessianMissingEntry) {
      v[0] = -w[0] * std::sin(x[0]) * x[1];
      v[1] = w[1] * 6 * x[1];
      return;
    }
    v[0] = -w[0] * std::sin(x[0]) * x[1];
    v[1] = w[0] * std::cos(x[0]) * (m_ == Mistake::kWrongHessian ? 1.1 : 1.0);
    v[2] = w[1] * 6 * x[1];
  }

 private:
  Mistake m_;
};

const std::vector<double> kPoint = {0.7, -1.3};
const std::vector<double> kWeights = {1.5, -0.5};

TEST(JacobianCheck, AcceptsCorrectDerivatives) {
  Planted e(Mistake::kNone);
  const DerivativeCheckReport j = check_jacobian(e, kPoint);
  EXPECT_TRUE(j.ok) << j.message;
  EXPECT_EQ(j.entries_checked, 4);  // dense 2 x 2, including the structural zero (1, 0)
  EXPECT_LT(j.worst_ratio, 1.0);
  EXPECT_TRUE(jacobian_matches_finite_differences(e, kPoint));
  const DerivativeCheckReport h = check_hessian(e, kPoint, kWeights);
  EXPECT_TRUE(h.ok) << h.message;
  EXPECT_EQ(h.entries_checked, 3);  // lower triangle of 2 x 2
}

TEST(JacobianCheck, CatchesAWrongEntryAndNamesIt) {
  Planted e(Mistake::kWrongEntry);
  const DerivativeCheckReport r = check_jacobian(e, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_row, 1);
  EXPECT_EQ(r.worst_col, 1);
  EXPECT_FALSE(r.outside_sparsity);
  EXPECT_NEAR(r.analytic, 2 * 1.69, 1e-12);
  EXPECT_NEAR(r.numeric, 3 * 1.69, 1e-6);
  EXPECT_NE(r.message.find("planted"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("(1, 1)"), std::string::npos) << r.message;
  EXPECT_FALSE(jacobian_matches_finite_differences(e, kPoint));
}

TEST(JacobianCheck, CatchesANonZeroOutsideTheDeclaredSparsity) {
  Planted e(Mistake::kMissingSparsity);
  const DerivativeCheckReport r = check_jacobian(e, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.outside_sparsity);
  EXPECT_EQ(r.worst_row, 0);
  EXPECT_EQ(r.worst_col, 1);
  EXPECT_NEAR(r.numeric, std::sin(0.7), 1e-6);
  EXPECT_NE(r.message.find("outside the declared sparsity"), std::string::npos) << r.message;
}

TEST(JacobianCheck, CatchesDuplicateSparsityEntries) {
  Planted e(Mistake::kDuplicate);
  const DerivativeCheckReport r = check_jacobian(e, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("duplicate"), std::string::npos) << r.message;
}

TEST(JacobianCheck, CatchesAWrongHessianEntry) {
  Planted e(Mistake::kWrongHessian);
  const DerivativeCheckReport r = check_hessian(e, kPoint, kWeights);
  EXPECT_FALSE(r.ok) << r.message;
  EXPECT_EQ(r.worst_row, 1);
  EXPECT_EQ(r.worst_col, 0);
  EXPECT_NEAR(r.numeric, 1.5 * std::cos(0.7), 1e-5);
}

TEST(JacobianCheck, CatchesAHessianEntryOutsideTheDeclaredSparsity) {
  Planted e(Mistake::kHessianMissingEntry);
  const DerivativeCheckReport r = check_hessian(e, kPoint, kWeights);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.outside_sparsity);
  EXPECT_EQ(r.worst_row, 1);
  EXPECT_EQ(r.worst_col, 0);
}

TEST(JacobianCheck, ProgramWrapperChecksEveryEvaluator) {
  solvers::Program p("two");
  p.add_variables("x", 3);
  p.emplace<Planted>(Mistake::kNone);
  p.add(std::make_unique<Planted>(Mistake::kNone));
  EXPECT_TRUE(derivatives_match_finite_differences(p, {0.7, -1.3, 2.0}));
  solvers::Program q("bad");
  q.add_variables("x", 2);
  q.emplace<Planted>(Mistake::kNone);
  q.emplace<Planted>(Mistake::kWrongEntry);
  const auto result = derivatives_match_finite_differences(q, kPoint);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("FAILED"), std::string::npos) << result.message();
  EXPECT_FALSE(derivatives_match_finite_differences(q, {1.0}));  // wrong size
}

TEST(JacobianCheck, WrongPointSizeIsAFailureNotACrash) {
  Planted e(Mistake::kNone);
  EXPECT_FALSE(check_jacobian(e, {1.0}).ok);
  EXPECT_FALSE(check_hessian(e, kPoint, {1.0}).ok);
}

}  // namespace
}  // namespace dvr::testing
