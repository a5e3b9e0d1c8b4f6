#include "solvers/program.h"

#include <cmath>

#include "core/error.h"

namespace dvr::solvers {

const char* to_string(RowType type) {
  switch (type) {
    case RowType::kCost: return "cost";
    case RowType::kSumOfSquares: return "sum_of_squares";
    case RowType::kEquality: return "equality";
    case RowType::kInequality: return "inequality";
  }
  return "?";
}

Evaluator::Evaluator(std::string name, RowType type, int num_rows, std::vector<int> variables)
    : name_(std::move(name)), type_(type), num_rows_(num_rows), variables_(std::move(variables)) {
  DVR_DEMAND(num_rows_ >= 0, "evaluator " << name_ << ": negative row count");
}

std::vector<SparsityEntry> Evaluator::jacobian_sparsity() const {
  std::vector<SparsityEntry> dense;
  dense.reserve(static_cast<std::size_t>(num_rows_) * variables_.size());
  for (int r = 0; r < num_rows_; ++r) {
    for (int c = 0; c < num_local_variables(); ++c) dense.emplace_back(r, c);
  }
  return dense;
}

std::string Evaluator::row_label(int row) const {
  return num_rows_ == 1 ? name_ : name_ + "[" + std::to_string(row) + "]";
}

int Program::add_variable(std::string name, double lower, double upper) {
  DVR_DEMAND(!(lower > upper), "variable " << name << ": lower bound " << lower << " > upper " << upper);
  DVR_DEMAND(!std::isnan(lower) && !std::isnan(upper), "variable " << name << ": NaN bound");
  variables_.push_back(Variable{std::move(name), lower, upper});
  return num_variables() - 1;
}

int Program::add_variables(const std::string& prefix, int count, double lower, double upper) {
  DVR_DEMAND(count >= 0, "negative variable count " << count);
  const int first = num_variables();
  for (int i = 0; i < count; ++i) add_variable(prefix + "[" + std::to_string(i) + "]", lower, upper);
  return first;
}

void Program::set_bounds(int index, double lower, double upper) {
  DVR_DEMAND(index >= 0 && index < num_variables(), "variable index " << index << " out of range");
  DVR_DEMAND(!(lower > upper), "variable " << variables_[index].name << ": lower > upper");
  variables_[static_cast<std::size_t>(index)].lower = lower;
  variables_[static_cast<std::size_t>(index)].upper = upper;
}

Evaluator& Program::add(std::unique_ptr<Evaluator> evaluator) {
  DVR_DEMAND(evaluator != nullptr, "null evaluator");
  for (int v : evaluator->variables()) {
    DVR_DEMAND(v >= 0 && v < num_variables(),
               "evaluator " << evaluator->name() << " reads variable " << v << " of " << num_variables());
  }
  evaluators_.push_back(std::move(evaluator));
  return *evaluators_.back();
}

int Program::num_rows(RowType type) const {
  int n = 0;
  for (const auto& e : evaluators_) {
    if (e->row_type() == type) n += e->num_rows();
  }
  return n;
}

bool Program::has_bounds() const {
  for (const auto& v : variables_) {
    if (std::isfinite(v.lower) || std::isfinite(v.upper)) return true;
  }
  return false;
}

int Program::jacobian_nonzeros() const {
  std::size_t n = 0;
  for (const auto& e : evaluators_) {
    if (e->row_type() != RowType::kCost) n += e->jacobian_sparsity().size();
  }
  return static_cast<int>(n);
}

}  // namespace dvr::solvers
