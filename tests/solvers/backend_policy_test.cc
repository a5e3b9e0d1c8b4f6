// Policies every backend shares, checked on each backend of the build: what an evaluator's
// exception does to a solve, and that a result carries the solver's id.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/error.h"
#include "solvers/solver.h"

namespace dvr::solvers {
namespace {

// One residual row (x - 1) that throws `kind` on its third evaluation.
class FailingRow : public Evaluator {
 public:
  enum class Kind { kRuntime, kInternal };
  explicit FailingRow(Kind kind) : Evaluator("failing", RowType::kSumOfSquares, 1, {0}), kind_(kind) {}
  void evaluate(const double* x, double* rows, double* jac) const override {
    if (++calls_ >= 3) {
      if (kind_ == Kind::kRuntime) throw std::runtime_error("model file vanished");
      DVR_DEMAND(false, "broken invariant");
    }
    rows[0] = x[0] - 1.0;
    if (jac) jac[0] = 1.0;
  }

 private:
  Kind kind_;
  mutable int calls_ = 0;
};

class BackendPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(BackendPolicy, EvaluatorRuntimeErrorEndsTheSolveAsSolverError) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  Program p("failing");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kRuntime);
  Result r = make_solver(GetParam())->solve(p, {5.0}, Options{});
  EXPECT_EQ(r.status, Status::kSolverError) << r.message;
  EXPECT_NE(r.message.find("model file vanished"), std::string::npos) << r.message;
}

TEST_P(BackendPolicy, EvaluatorInternalErrorPropagates) {
  if (!solver_available(GetParam())) GTEST_SKIP() << GetParam() << ": not available in this build";
  Program p("broken");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kInternal);
  EXPECT_THROW(make_solver(GetParam())->solve(p, {5.0}, Options{}), core::InternalError);
}

TEST_P(BackendPolicy, ResultNamesTheSolver) {
  Program p("one");
  p.add_variable("x", -10, 10);
  p.emplace<FailingRow>(FailingRow::Kind::kRuntime);  // throws only from the third call on
  Result r = make_solver(GetParam())->solve(p, {1.0}, Options{});
  EXPECT_EQ(r.solver_id, GetParam());
}

std::string name_of(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n) {
    if (c == '/') c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, BackendPolicy, ::testing::ValuesIn(solver_registry().names()), name_of);

}  // namespace
}  // namespace dvr::solvers
