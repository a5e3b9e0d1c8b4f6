// A nonlinear program: named, bounded decision variables and evaluators bound to subsets of them.
// Each evaluator produces a block of rows of one type and their sparse Jacobian over its own
// variables (sparsity declared once, at construction). Solvers see programs only through this
// interface and through ProgramAssembly (solvers/assembly.h), which stacks all evaluators.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dvr::solvers {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How the rows of an evaluator enter the program.
//   kCost:         objective += sum of rows (each row a scalar cost term)
//   kSumOfSquares: objective += sum of rows^2 (Gauss-Newton structure; residuals for Ceres)
//   kEquality:     row == 0
//   kInequality:   row <= 0
enum class RowType { kCost, kSumOfSquares, kEquality, kInequality };
const char* to_string(RowType type);

// (row, local column) of one structural non-zero.
using SparsityEntry = std::pair<int, int>;

class Evaluator {
 public:
  // `variables`: global indices of the program variables this evaluator reads, in local order.
  Evaluator(std::string name, RowType type, int num_rows, std::vector<int> variables);
  virtual ~Evaluator() = default;

  const std::string& name() const { return name_; }
  RowType row_type() const { return type_; }
  int num_rows() const { return num_rows_; }
  const std::vector<int>& variables() const { return variables_; }
  int num_local_variables() const { return static_cast<int>(variables_.size()); }

  // Structural non-zeros of the Jacobian (row, local column). Called once by the assembly;
  // the default is dense, row-major. Entries must be unique.
  virtual std::vector<SparsityEntry> jacobian_sparsity() const;

  // Evaluates at `x_local` (num_local_variables() values): writes num_rows() values to `rows` and,
  // when `jacobian` is not null, one value per sparsity entry in jacobian_sparsity() order.
  // Must not allocate: it runs inside every solver iteration.
  virtual void evaluate(const double* x_local, double* rows, double* jacobian) const = 0;

  // A human-readable name of one row, for violation reports ("touch(gripper,box)@t=12").
  virtual std::string row_label(int row) const;

  // Optional exact second derivatives: values of sum_i weights[i] * d^2 row_i / dx^2 at the
  // entries of hessian_sparsity() (local (r, c) pairs with r >= c, lower triangle, unique).
  // Sum-of-squares evaluators need not provide one: the Gauss-Newton term 2 J^T J is built from
  // their Jacobian; if they do, it is used for the residual curvature term 2 r_i d^2 r_i.
  virtual bool has_hessian() const { return false; }
  virtual std::vector<SparsityEntry> hessian_sparsity() const { return {}; }
  virtual void hessian(const double* x_local, const double* weights, double* values) const {}

 private:
  std::string name_;
  RowType type_;
  int num_rows_;
  std::vector<int> variables_;
};

struct Variable {
  std::string name;
  double lower = -kInf;
  double upper = kInf;
};

class Program {
 public:
  explicit Program(std::string name = "program") : name_(std::move(name)) {}

  // Adds one variable; returns its index. Requires lower <= upper (InternalError otherwise).
  int add_variable(std::string name, double lower = -kInf, double upper = kInf);
  // Adds `count` variables named prefix[0..count-1]; returns the first index.
  int add_variables(const std::string& prefix, int count, double lower = -kInf, double upper = kInf);
  void set_bounds(int index, double lower, double upper);

  // Takes ownership. Every variable index must exist (InternalError otherwise).
  Evaluator& add(std::unique_ptr<Evaluator> evaluator);
  template <typename T, typename... Args>
  T& emplace(Args&&... args) {
    auto owned = std::make_unique<T>(std::forward<Args>(args)...);
    T& ref = *owned;
    add(std::move(owned));
    return ref;
  }

  const std::string& name() const { return name_; }
  int num_variables() const { return static_cast<int>(variables_.size()); }
  const Variable& variable(int index) const { return variables_[static_cast<std::size_t>(index)]; }
  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<std::unique_ptr<Evaluator>>& evaluators() const { return evaluators_; }
  int num_rows(RowType type) const;
  bool has_rows(RowType type) const { return num_rows(type) > 0; }
  bool has_bounds() const;  // any finite variable bound
  // Structural Jacobian non-zeros of the constraint and sum-of-squares rows (the entries a
  // ProgramAssembly stacks), without building an assembly.
  int jacobian_nonzeros() const;

 private:
  std::string name_;
  std::vector<Variable> variables_;
  std::vector<std::unique_ptr<Evaluator>> evaluators_;
};

}  // namespace dvr::solvers
