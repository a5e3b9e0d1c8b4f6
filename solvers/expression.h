// Arithmetic expressions over decision variables x[i] for problem files: a parser for the grammar
// of data/nlp/*.json (+ - * / **, unary minus, parentheses, numbers such as 1e-3, x[i], and the
// functions sin cos exp log sqrt), compiled once into postfix bytecode over the variables the
// expression references, evaluated with any scalar type (double, Eigen AutoDiffScalar, ...).
// Derivatives are exact, by forward-mode automatic differentiation (Eigen's AutoDiffScalar):
// gradients with first-order jets, Hessians with nested (forward-over-forward) jets. Both use
// fixed-capacity jets (chunks of up to kChunk variables), so evaluation allocates nothing.
// Parse errors throw core::InputError with the caller's location and "column N: ..." (1-based).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "core/error.h"
#include "solvers/program.h"

namespace dvr::solvers {

namespace expression_detail {

// x**c for a constant non-integer c. Eigen's pow(AutoDiffScalar, Scalar) does not nest (its
// exponent type is the inner jet), so the chain rule is applied level by level here.
inline double power(double a, double c) { return std::pow(a, c); }
template <typename DerType>
Eigen::AutoDiffScalar<DerType> power(const Eigen::AutoDiffScalar<DerType>& a, double c) {
  using Ad = Eigen::AutoDiffScalar<DerType>;
  // Concrete types, not `auto`: an Eigen expression would keep a reference to a temporary.
  using Scalar = typename Ad::Scalar;
  const Scalar value = power(a.value(), c);
  const Scalar slope = Scalar(power(a.value(), c - 1.0) * c);
  return Ad(value, a.derivatives() * slope);
}

}  // namespace expression_detail

class Expression {
 public:
  enum class Op : std::uint8_t {
    kConst, kVar, kAdd, kSub, kMul, kDiv, kNeg,
    kPowInt,    // integer constant exponent (repeated multiplication; exact for negative bases)
    kPowConst,  // non-integer constant exponent
    kPow,       // variable exponent: exp(b * log(a)), needs a > 0
    kSin, kCos, kExp, kLog, kSqrt
  };
  struct Instruction {
    Op op;
    int index = 0;          // kVar: local variable; kPowInt: exponent
    double constant = 0.0;  // kConst value; kPowConst exponent
  };

  // Largest number of variables one AD pass seeds; more variables take several passes.
  static constexpr int kChunk = 8;

  Expression() = default;

  // Parses `text` for a program with `num_variables` variables (x[0..num_variables-1]).
  // Throws core::InputError at `where` (file and key kept, message "column N: ...") for a syntax
  // error, an unknown function, or an index out of range.
  static Expression parse(const std::string& text, int num_variables, const core::InputLocation& where = {});

  // Recognizes an objective that is a sum of squares, sum_k w_k * e_k**(2 p_k) with constant
  // w_k >= 0 (nested sums and constant factors allowed, e.g. 10.1*((x[1]-1)**2 + x[3]**4)),
  // and returns residual expressions r_k = sqrt(w_k) * e_k**p_k with sum_k r_k^2 == the original.
  // Returns nothing when the expression has any other term (a cross product, a linear term, a
  // non-zero constant, ...).
  // Throws like parse() for malformed text.
  static std::optional<std::vector<Expression>> parse_sum_of_squares(const std::string& text, int num_variables,
                                                                     const core::InputLocation& where = {});

  const std::string& text() const { return text_; }
  // Global indices (sorted, unique) of the variables the expression references; local index k
  // of the evaluation functions below is variables()[k].
  const std::vector<int>& variables() const { return variables_; }
  int num_local_variables() const { return static_cast<int>(variables_.size()); }
  const std::vector<Instruction>& code() const { return code_; }
  int max_stack_depth() const { return max_depth_; }

  // Evaluates with scalar type T; load(k) returns the value of local variable k as a T.
  template <typename T, typename Load>
  T evaluate_with(Load&& load) const;
  // Convenience: local values in an array.
  template <typename T>
  T evaluate(const T* x_local) const {
    return evaluate_with<T>([x_local](int k) { return x_local[k]; });
  }

  double value(const double* x_local) const { return evaluate(x_local); }
  // Returns the value and writes num_local_variables() partial derivatives to `gradient`.
  double gradient(const double* x_local, double* gradient) const;

  // Structural non-zeros of the Hessian, local (r, c) with r >= c, row-major order. Found by
  // propagating nonlinear interactions through the expression: a linear term contributes none.
  const std::vector<SparsityEntry>& hessian_sparsity() const { return hessian_sparsity_; }
  // Writes weight * d2f/dx_r dx_c for every hessian_sparsity() entry.
  void hessian(const double* x_local, double weight, double* values) const;

 private:
  friend struct ExpressionCompiler;
  template <int C>
  double gradient_chunked(const double* x, double* gradient) const;
  template <int C>
  void hessian_chunked(const double* x, double weight, double* values) const;

  std::string text_;
  std::vector<int> variables_;
  std::vector<Instruction> code_;
  int max_depth_ = 0;
  int chunk_ = 1;  // jet capacity: smallest power of two >= min(#variables, kChunk)
  std::vector<SparsityEntry> hessian_sparsity_;
  // Hessian entries grouped by the (row chunk, column chunk) pass that computes them.
  struct HessianPass {
    int row_chunk, col_chunk, begin, end;  // [begin, end) into hessian_entries_
  };
  struct HessianEntry {
    int out, row_offset, col_offset;  // output index, offsets inside the chunks
  };
  std::vector<HessianPass> hessian_passes_;
  std::vector<HessianEntry> hessian_entries_;
};

// One expression as an evaluator row (objective -> kCost, constraint -> kEquality/kInequality),
// with exact gradient and Hessian. Its variables are the expression's referenced variables.
class ExpressionEvaluator : public Evaluator {
 public:
  ExpressionEvaluator(std::string name, RowType type, Expression expression);
  void evaluate(const double* x_local, double* rows, double* jacobian) const override;
  std::string row_label(int row) const override { return name(); }
  bool has_hessian() const override { return true; }
  std::vector<SparsityEntry> hessian_sparsity() const override { return expression_.hessian_sparsity(); }
  void hessian(const double* x_local, const double* weights, double* values) const override;
  const Expression& expression() const { return expression_; }

 private:
  Expression expression_;
};

// ---- implementation of the templated interpreter ----

template <typename T, typename Load>
T Expression::evaluate_with(Load&& load) const {
  using std::cos;
  using std::exp;
  using std::log;
  using std::sin;
  using std::sqrt;
  // The stack lives on the C++ stack (thread-safe, no allocation) unless an expression nests
  // deeper than any realistic formula; then it falls back to the heap.
  constexpr int kInlineDepth = 32;
  T inline_stack[kInlineDepth];
  std::vector<T, Eigen::aligned_allocator<T>> heap;
  T* s = inline_stack;
  if (max_depth_ > kInlineDepth) {
    heap.resize(static_cast<std::size_t>(max_depth_));
    s = heap.data();
  }
  // Only the slots this expression uses are initialized (a handful; cheap even for nested jets).
  s[0] = T(0.0);
  for (int i = 1; i < max_depth_; ++i) s[i] = T(0.0);
  int sp = 0;
  for (const Instruction& ins : code_) {
    switch (ins.op) {
      case Op::kConst: s[sp++] = T(ins.constant); break;
      case Op::kVar: s[sp++] = T(load(ins.index)); break;
      case Op::kAdd: { const T r = s[sp - 2] + s[sp - 1]; s[sp - 2] = r; --sp; break; }
      case Op::kSub: { const T r = s[sp - 2] - s[sp - 1]; s[sp - 2] = r; --sp; break; }
      case Op::kMul: { const T r = s[sp - 2] * s[sp - 1]; s[sp - 2] = r; --sp; break; }
      case Op::kDiv: { const T r = s[sp - 2] / s[sp - 1]; s[sp - 2] = r; --sp; break; }
      case Op::kNeg: { const T r = -s[sp - 1]; s[sp - 1] = r; break; }
      case Op::kPowInt: {
        int e = ins.index < 0 ? -ins.index : ins.index;
        T base = s[sp - 1];
        T acc = T(1.0);
        while (e > 0) {
          if (e & 1) { const T r = acc * base; acc = r; }
          e >>= 1;
          if (e > 0) { const T r = base * base; base = r; }
        }
        if (ins.index < 0) { const T r = T(1.0) / acc; acc = r; }
        s[sp - 1] = acc;
        break;
      }
      case Op::kPowConst: { const T r = expression_detail::power(s[sp - 1], ins.constant); s[sp - 1] = r; break; }
      case Op::kPow: { const T r = exp(s[sp - 1] * log(s[sp - 2])); s[sp - 2] = r; --sp; break; }
      case Op::kSin: { const T r = sin(s[sp - 1]); s[sp - 1] = r; break; }
      case Op::kCos: { const T r = cos(s[sp - 1]); s[sp - 1] = r; break; }
      case Op::kExp: { const T r = exp(s[sp - 1]); s[sp - 1] = r; break; }
      case Op::kLog: { const T r = log(s[sp - 1]); s[sp - 1] = r; break; }
      case Op::kSqrt: { const T r = sqrt(s[sp - 1]); s[sp - 1] = r; break; }
    }
  }
  return s[0];
}

}  // namespace dvr::solvers
