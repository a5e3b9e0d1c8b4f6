#include "solvers/expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

namespace dvr::solvers {
namespace {

using Op = Expression::Op;

// Abstract syntax tree, kept only during parse(): children are indices into the node vector.
struct Node {
  Op op;
  int left = -1, right = -1;  // operands (unary: left only)
  int index = 0;              // kVar: global variable index (local after renumbering)
  double constant = 0.0;      // kConst
};

constexpr int kMaxNesting = 1000;  // recursion guard (parser frames) against pathological input
constexpr int kMaxIntPower = 1024;  // larger integer exponents use pow()

bool is_unary(Op op) {
  switch (op) {
    case Op::kNeg: case Op::kPowInt: case Op::kPowConst:
    case Op::kSin: case Op::kCos: case Op::kExp: case Op::kLog: case Op::kSqrt:
      return true;
    default:
      return false;
  }
}

double fold(Op op, double a, double b) {
  switch (op) {
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kPow: return std::pow(a, b);
    case Op::kNeg: return -a;
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kSqrt: return std::sqrt(a);
    default: return 0.0;
  }
}

class Parser {
 public:
  Parser(const std::string& text, int num_variables, const core::InputLocation& where)
      : text_(text), n_(num_variables), where_(where) {}

  int parse_all(std::vector<Node>& nodes) {
    nodes_ = &nodes;
    skip_space();
    if (at_end()) fail(pos_, "empty expression");
    const int root = parse_sum(0);
    skip_space();
    if (!at_end()) {
      const char c = text_[pos_];
      if (c == ')') fail(pos_, "unmatched ')'");
      if (c == '^') fail(pos_, "'^' is not an operator; use ** for powers");
      fail(pos_, "unexpected '" + std::string(1, c) + "' after a complete expression (missing operator?)");
    }
    return root;
  }

 private:
  [[noreturn]] void fail(std::size_t pos, const std::string& message) const {
    core::InputLocation loc = where_;
    loc.column = static_cast<int>(pos) + 1;
    throw core::InputError(loc, "column " + std::to_string(pos + 1) + ": " + message);
  }

  bool at_end() const { return pos_ >= text_.size(); }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  // Consumes `token` (after whitespace) if it comes next.
  bool accept(const char* token) {
    skip_space();
    const std::size_t len = std::strlen(token);
    if (text_.compare(pos_, len, token) != 0) return false;
    // '*' must not swallow the first half of '**'.
    if (len == 1 && token[0] == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') return false;
    pos_ += len;
    return true;
  }
  void expect(const char* token) {
    if (!accept(token)) fail(pos_, std::string("expected '") + token + "', got " + describe_here());
  }
  std::string describe_here() const {
    if (at_end()) return "end of expression";
    return "'" + std::string(1, text_[pos_]) + "'";
  }

  int add(Node node) {
    nodes_->push_back(node);
    return static_cast<int>(nodes_->size()) - 1;
  }
  Node& node(int i) { return (*nodes_)[static_cast<std::size_t>(i)]; }

  // Builds a binary node, folding constants.
  int binary(Op op, int a, int b) {
    if (node(a).op == Op::kConst && node(b).op == Op::kConst) {
      Node c{Op::kConst};
      c.constant = fold(op, node(a).constant, node(b).constant);
      return add(c);
    }
    if (op == Op::kPow && node(b).op == Op::kConst) {
      const double e = node(b).constant;
      Node p{Op::kPowConst, a};
      if (e == std::floor(e) && std::fabs(e) <= kMaxIntPower) {
        p.op = Op::kPowInt;
        p.index = static_cast<int>(e);
      } else {
        p.constant = e;
      }
      return add(p);
    }
    Node n{op, a, b};
    return add(n);
  }
  int unary(Op op, int a) {
    if (node(a).op == Op::kConst) {
      Node c{Op::kConst};
      c.constant = fold(op, node(a).constant, 0.0);
      return add(c);
    }
    Node n{op, a};
    return add(n);
  }

  void enter(int depth) {
    if (depth > kMaxNesting) fail(pos_, "expression nested too deeply");
  }

  // sum := product (('+' | '-') product)*
  int parse_sum(int depth) {
    enter(depth);
    int left = parse_product(depth + 1);
    for (;;) {
      if (accept("+")) {
        left = binary(Op::kAdd, left, parse_product(depth + 1));
      } else if (accept("-")) {
        left = binary(Op::kSub, left, parse_product(depth + 1));
      } else {
        return left;
      }
    }
  }
  // product := signed (('*' | '/') signed)*
  int parse_product(int depth) {
    enter(depth);
    int left = parse_signed(depth + 1);
    for (;;) {
      if (accept("*")) {
        left = binary(Op::kMul, left, parse_signed(depth + 1));
      } else if (accept("/")) {
        left = binary(Op::kDiv, left, parse_signed(depth + 1));
      } else {
        return left;
      }
    }
  }
  // signed := ('-' | '+') signed | power        (as in Python: -x**2 == -(x**2))
  int parse_signed(int depth) {
    enter(depth);
    if (accept("-")) return unary(Op::kNeg, parse_signed(depth + 1));
    if (accept("+")) return parse_signed(depth + 1);
    return parse_power(depth + 1);
  }
  // power := primary ('**' signed)?             (right-associative: 2**3**2 == 2**9)
  int parse_power(int depth) {
    enter(depth);
    const int base = parse_primary(depth + 1);
    if (accept("**")) return binary(Op::kPow, base, parse_signed(depth + 1));
    return base;
  }
  // primary := number | 'x' '[' integer ']' | function '(' sum ')' | '(' sum ')'
  int parse_primary(int depth) {
    enter(depth);
    skip_space();
    if (at_end()) fail(pos_, "expected a number, x[i], a function call or '(', got end of expression");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      const int inner = parse_sum(depth + 1);
      expect(")");
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return parse_number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (!at_end() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
      const std::string name = text_.substr(start, pos_ - start);
      if (name == "x") return parse_variable(start);
      static const std::map<std::string, Op> kFunctions = {
          {"sin", Op::kSin}, {"cos", Op::kCos}, {"exp", Op::kExp}, {"log", Op::kLog}, {"sqrt", Op::kSqrt}};
      const auto it = kFunctions.find(name);
      if (it == kFunctions.end()) {
        fail(start, "unknown name '" + name + "' (variables are x[i]; functions: cos, exp, log, sin, sqrt)");
      }
      skip_space();
      if (at_end() || text_[pos_] != '(') fail(pos_, "expected '(' after '" + name + "', got " + describe_here());
      ++pos_;
      const int arg = parse_sum(depth + 1);
      expect(")");
      return unary(it->second, arg);
    }
    if (c == '^') fail(pos_, "'^' is not an operator; use ** for powers");
    fail(pos_, "expected a number, x[i], a function call or '(', got '" + std::string(1, c) + "'");
  }

  int parse_number() {
    const std::size_t start = pos_;
    auto digits = [&] {
      while (!at_end() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    };
    digits();
    if (!at_end() && text_[pos_] == '.') {
      ++pos_;
      digits();
    }
    if (!at_end() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (!at_end() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      const std::size_t exponent_start = pos_;
      digits();
      if (pos_ == exponent_start) fail(start, "malformed number '" + text_.substr(start, pos_ - start) + "'");
    }
    const std::string token = text_.substr(start, pos_ - start);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size()) fail(start, "malformed number '" + token + "'");
    Node n{Op::kConst};
    n.constant = value;
    return add(n);
  }

  int parse_variable(std::size_t start) {
    skip_space();
    if (at_end() || text_[pos_] != '[') fail(pos_, "expected '[' after 'x', got " + describe_here());
    ++pos_;
    skip_space();
    const std::size_t index_start = pos_;
    while (!at_end() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (pos_ == index_start) fail(pos_, "expected a non-negative integer index in x[...], got " + describe_here());
    long index = 0;
    const auto [end, ec] = std::from_chars(text_.data() + index_start, text_.data() + pos_, index);
    if (ec != std::errc() || index >= n_) {
      fail(index_start, "x[" + text_.substr(index_start, pos_ - index_start) + "] is out of range: the problem has " +
                            std::to_string(n_) + " variable" + (n_ == 1 ? "" : "s") +
                            (n_ > 0 ? " (x[0].." + std::string("x[") + std::to_string(n_ - 1) + "])" : ""));
    }
    expect("]");
    Node v{Op::kVar};
    v.index = static_cast<int>(index);
    return add(v);
  }

  const std::string& text_;
  int n_;
  const core::InputLocation& where_;
  std::size_t pos_ = 0;
  std::vector<Node>* nodes_ = nullptr;
};

// Structural Hessian analysis: which local variables a subtree depends on, and which pairs
// (r >= c) of them interact nonlinearly.
struct Dependence {
  std::set<int> vars;
  std::set<SparsityEntry> pairs;
};

void add_cross(const std::set<int>& a, const std::set<int>& b, std::set<SparsityEntry>& pairs) {
  for (int i : a) {
    for (int j : b) pairs.insert({std::max(i, j), std::min(i, j)});
  }
}

}  // namespace

// Builds the bytecode, dependence analysis and Hessian passes of the subtree at `root`.
struct ExpressionCompiler {
  static Expression compile(std::vector<Node> nodes, int root, const std::string& text);
};

Expression ExpressionCompiler::compile(std::vector<Node> nodes, int root, const std::string& text) {
  // Nodes reachable from the root, children before parents (iterative: deep trees cannot
  // overflow the C++ stack). Folding and sum-of-squares splitting leave unreachable nodes.
  std::vector<int> order;
  {
    std::vector<std::pair<int, bool>> todo{{root, false}};
    while (!todo.empty()) {
      auto [i, children_done] = todo.back();
      todo.pop_back();
      const Node& n = nodes[static_cast<std::size_t>(i)];
      if (!children_done && (n.left >= 0 || n.right >= 0)) {
        todo.push_back({i, true});
        if (n.right >= 0) todo.push_back({n.right, false});
        if (n.left >= 0) todo.push_back({n.left, false});
        continue;
      }
      order.push_back(i);
    }
  }

  // Renumber referenced variables to local indices 0..k-1 in increasing global order.
  Expression e;
  e.text_ = text;
  for (int i : order) {
    if (nodes[static_cast<std::size_t>(i)].op == Op::kVar) e.variables_.push_back(nodes[static_cast<std::size_t>(i)].index);
  }
  std::sort(e.variables_.begin(), e.variables_.end());
  e.variables_.erase(std::unique(e.variables_.begin(), e.variables_.end()), e.variables_.end());

  // Post-order emission with stack-depth and dependence tracking.
  std::vector<Dependence> dep(nodes.size());
  int depth = 0;
  for (int i : order) {
    const Node& n = nodes[static_cast<std::size_t>(i)];
    Expression::Instruction ins{n.op, n.index, n.constant};
    Dependence& d = dep[static_cast<std::size_t>(i)];
    if (n.op == Op::kConst) {
      ++depth;
    } else if (n.op == Op::kVar) {
      ++depth;
      ins.index = static_cast<int>(std::lower_bound(e.variables_.begin(), e.variables_.end(), n.index) - e.variables_.begin());
      d.vars.insert(ins.index);
    } else {
      Dependence& a = dep[static_cast<std::size_t>(n.left)];
      d.vars = a.vars;
      d.pairs = a.pairs;
      if (is_unary(n.op)) {
        const bool linear = n.op == Op::kNeg || (n.op == Op::kPowInt && (n.index == 0 || n.index == 1));
        if (!linear) add_cross(a.vars, a.vars, d.pairs);
      } else {
        --depth;
        Dependence& b = dep[static_cast<std::size_t>(n.right)];
        d.vars.insert(b.vars.begin(), b.vars.end());
        d.pairs.insert(b.pairs.begin(), b.pairs.end());
        if (n.op == Op::kMul || n.op == Op::kDiv) add_cross(a.vars, b.vars, d.pairs);
        if (n.op == Op::kDiv) add_cross(b.vars, b.vars, d.pairs);
        if (n.op == Op::kPow) add_cross(d.vars, d.vars, d.pairs);
      }
      // Children's sets are no longer needed; free them early on large expressions.
      if (n.left >= 0) dep[static_cast<std::size_t>(n.left)] = Dependence{};
      if (n.right >= 0) dep[static_cast<std::size_t>(n.right)] = Dependence{};
    }
    e.max_depth_ = std::max(e.max_depth_, depth);
    e.code_.push_back(ins);
  }
  const Dependence& top = dep[static_cast<std::size_t>(root)];
  // std::set orders pairs lexicographically by (row, col): row-major lower triangle.
  e.hessian_sparsity_.assign(top.pairs.begin(), top.pairs.end());

  const int nv = e.num_local_variables();
  e.chunk_ = 1;
  while (e.chunk_ < std::min(nv, Expression::kChunk)) e.chunk_ *= 2;

  // Group Hessian entries by (row chunk, column chunk) pass.
  std::map<std::pair<int, int>, std::vector<Expression::HessianEntry>> by_pass;
  for (std::size_t k = 0; k < e.hessian_sparsity_.size(); ++k) {
    const auto [r, c] = e.hessian_sparsity_[k];
    by_pass[{r / e.chunk_, c / e.chunk_}].push_back({static_cast<int>(k), r % e.chunk_, c % e.chunk_});
  }
  for (const auto& [chunks, entries] : by_pass) {
    const int begin = static_cast<int>(e.hessian_entries_.size());
    e.hessian_entries_.insert(e.hessian_entries_.end(), entries.begin(), entries.end());
    e.hessian_passes_.push_back({chunks.first, chunks.second, begin, static_cast<int>(e.hessian_entries_.size())});
  }
  return e;
}

Expression Expression::parse(const std::string& text, int num_variables, const core::InputLocation& where) {
  std::vector<Node> nodes;
  Parser parser(text, num_variables, where);
  const int root = parser.parse_all(nodes);
  return ExpressionCompiler::compile(std::move(nodes), root, text);
}

namespace {

// Splits `node` scaled by `factor` into residual subtrees (appended to `nodes`); false when a
// term is not a non-negatively weighted even power.
bool collect_squares(std::vector<Node>& nodes, int node, double factor, std::vector<int>& residuals) {
  const Node n = nodes[static_cast<std::size_t>(node)];
  auto constant_of = [&](int i) -> const double* {
    return nodes[static_cast<std::size_t>(i)].op == Op::kConst ? &nodes[static_cast<std::size_t>(i)].constant : nullptr;
  };
  auto add = [&](Node m) {
    nodes.push_back(m);
    return static_cast<int>(nodes.size()) - 1;
  };
  switch (n.op) {
    case Op::kAdd:
      return collect_squares(nodes, n.left, factor, residuals) && collect_squares(nodes, n.right, factor, residuals);
    case Op::kSub:
      return collect_squares(nodes, n.left, factor, residuals) && collect_squares(nodes, n.right, -factor, residuals);
    case Op::kNeg:
      return collect_squares(nodes, n.left, -factor, residuals);
    case Op::kMul:
      if (const double* c = constant_of(n.left)) return collect_squares(nodes, n.right, factor * *c, residuals);
      if (const double* c = constant_of(n.right)) return collect_squares(nodes, n.left, factor * *c, residuals);
      return false;
    case Op::kDiv:
      if (const double* c = constant_of(n.right)) return *c != 0.0 && collect_squares(nodes, n.left, factor / *c, residuals);
      return false;
    case Op::kConst:
      // Only a zero constant: a constant residual would be a row without variables.
      return factor * n.constant == 0.0;
    case Op::kPowInt: {
      if (n.index < 2 || n.index % 2 != 0 || factor < 0.0 || !std::isfinite(factor)) return false;
      if (factor == 0.0) return true;
      int r = n.left;
      if (n.index > 2) {
        Node half{Op::kPowInt, n.left};
        half.index = n.index / 2;
        r = add(half);
      }
      if (factor != 1.0) {
        Node w{Op::kConst};
        w.constant = std::sqrt(factor);
        const int wi = add(w);
        r = add(Node{Op::kMul, wi, r});
      }
      residuals.push_back(r);
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

std::optional<std::vector<Expression>> Expression::parse_sum_of_squares(const std::string& text, int num_variables,
                                                                        const core::InputLocation& where) {
  std::vector<Node> nodes;
  Parser parser(text, num_variables, where);
  const int root = parser.parse_all(nodes);
  std::vector<int> residual_roots;
  if (!collect_squares(nodes, root, 1.0, residual_roots)) return std::nullopt;
  std::vector<Expression> out;
  for (int r : residual_roots) out.push_back(ExpressionCompiler::compile(nodes, r, text));
  return out;
}

template <int C>
double Expression::gradient_chunked(const double* x, double* gradient) const {
  using Vec = Eigen::Matrix<double, C, 1>;
  using Ad = Eigen::AutoDiffScalar<Vec>;
  const int n = num_local_variables();
  double value = 0.0;
  for (int begin = 0; begin < n; begin += C) {
    const auto load = [x, begin](int k) {
      Ad a(x[k], Vec::Zero());
      const int offset = k - begin;
      if (offset >= 0 && offset < C) a.derivatives()[offset] = 1.0;
      return a;
    };
    const Ad r = evaluate_with<Ad>(load);
    value = r.value();
    for (int o = 0; o < C && begin + o < n; ++o) gradient[begin + o] = r.derivatives()[o];
  }
  return value;
}

double Expression::gradient(const double* x_local, double* gradient) const {
  if (variables_.empty()) return value(x_local);
  switch (chunk_) {
    case 1: return gradient_chunked<1>(x_local, gradient);
    case 2: return gradient_chunked<2>(x_local, gradient);
    case 4: return gradient_chunked<4>(x_local, gradient);
    default: return gradient_chunked<kChunk>(x_local, gradient);
  }
}

template <int C>
void Expression::hessian_chunked(const double* x, double weight, double* values) const {
  // Forward over forward: the inner jet carries d/dx over the column chunk, the outer jet d/dx
  // over the row chunk, so outer.derivatives()[i].derivatives()[j] = d2f / dx_row_i dx_col_j.
  using InnerVec = Eigen::Matrix<double, C, 1>;
  using Inner = Eigen::AutoDiffScalar<InnerVec>;
  using OuterVec = Eigen::Matrix<Inner, C, 1>;
  using Outer = Eigen::AutoDiffScalar<OuterVec>;
  for (const HessianPass& pass : hessian_passes_) {
    const int row_begin = pass.row_chunk * C;
    const int col_begin = pass.col_chunk * C;
    const auto load = [x, row_begin, col_begin](int k) {
      Inner v(x[k], InnerVec::Zero());
      const int col = k - col_begin;
      if (col >= 0 && col < C) v.derivatives()[col] = 1.0;
      OuterVec d;
      for (int i = 0; i < C; ++i) d[i] = Inner(0.0, InnerVec::Zero());
      const int row = k - row_begin;
      if (row >= 0 && row < C) d[row] = Inner(1.0, InnerVec::Zero());
      return Outer(v, d);
    };
    const Outer r = evaluate_with<Outer>(load);
    for (int k = pass.begin; k < pass.end; ++k) {
      const HessianEntry& entry = hessian_entries_[static_cast<std::size_t>(k)];
      values[entry.out] = weight * r.derivatives()[entry.row_offset].derivatives()[entry.col_offset];
    }
  }
}

void Expression::hessian(const double* x_local, double weight, double* values) const {
  switch (chunk_) {
    case 1: return hessian_chunked<1>(x_local, weight, values);
    case 2: return hessian_chunked<2>(x_local, weight, values);
    case 4: return hessian_chunked<4>(x_local, weight, values);
    default: return hessian_chunked<kChunk>(x_local, weight, values);
  }
}

ExpressionEvaluator::ExpressionEvaluator(std::string name, RowType type, Expression expression)
    : Evaluator(std::move(name), type, 1, expression.variables()), expression_(std::move(expression)) {}

void ExpressionEvaluator::evaluate(const double* x_local, double* rows, double* jacobian) const {
  rows[0] = jacobian != nullptr ? expression_.gradient(x_local, jacobian) : expression_.value(x_local);
}

void ExpressionEvaluator::hessian(const double* x_local, const double* weights, double* values) const {
  expression_.hessian(x_local, weights[0], values);
}

}  // namespace dvr::solvers
