#include "solvers/problem_file.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "solvers/expression.h"

namespace dvr::solvers {
namespace {

using nlohmann::json;

// A short rendering of a JSON value for "got ..." messages.
std::string describe(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (value.is_string()) return "the string " + text;
  if (value.is_array()) return "an array " + text;
  if (value.is_object()) return "an object " + text;
  return text;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    std::string text = message;
    if (!problem_.empty()) text += " (problem " + problem_ + ")";
    throw core::InputError(core::InputLocation{file_, 0, 0, path}, text);
  }
  void set_problem(std::string name) { problem_ = std::move(name); }
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

  void check_keys(const json& object, const std::string& path, const std::set<std::string>& known) const {
    for (const auto& item : object.items()) {
      if (known.count(item.key()) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(path.empty() ? item.key() : path + "." + item.key(), "unknown key (known: " + list + ")");
      }
    }
  }
  const json& required(const json& object, const std::string& key, const std::string& path) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(path, "missing required key '" + key + "'");
    return *it;
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, core::expected_got("a number", describe(value)));
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(path, core::expected_got("a finite number", describe(value)));
    return v;
  }
  std::string string(const json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, core::expected_got("a string", describe(value)));
    return value.get<std::string>();
  }
  std::vector<double> numbers(const json& value, const std::string& path, int n) const {
    if (!value.is_array() || static_cast<int>(value.size()) != n) {
      fail(path, core::expected_got("an array of " + std::to_string(n) + " numbers (n = " + std::to_string(n) + ")",
                                    describe(value)));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < value.size(); ++i) out.push_back(number(value[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  std::string file_;
  std::string problem_;
};

TestProblem read_problem(Reader& reader, const json& p, const std::string& path, const ProblemFileOptions& options) {
  if (!p.is_object()) reader.fail(path, core::expected_got("an object", describe(p)));
  TestProblem out;
  out.name = reader.string(reader.required(p, "name", path), path + ".name");
  if (out.name.empty()) reader.fail(path + ".name", "expected a non-empty name");
  reader.set_problem(out.name);
  reader.check_keys(p, path, {"name", "n", "x0", "bounds", "objective", "constraints", "f_star", "x_star",
                              "feasible", "source", "comment"});

  const json& n_json = reader.required(p, "n", path);
  if (!n_json.is_number_integer() || n_json.get<long long>() < 1 || n_json.get<long long>() > 1000000) {
    reader.fail(path + ".n", core::expected_got("a positive integer", describe(n_json)));
  }
  const int n = n_json.get<int>();
  out.program = Program(out.name);
  out.program.add_variables("x", n);

  out.x0 = reader.numbers(reader.required(p, "x0", path), path + ".x0", n);

  if (const auto it = p.find("bounds"); it != p.end() && !it->is_null()) {
    const std::string bpath = path + ".bounds";
    if (!it->is_array() || static_cast<int>(it->size()) != n) {
      reader.fail(bpath, core::expected_got("an array of " + std::to_string(n) + " [lower, upper] pairs", describe(*it)));
    }
    for (int i = 0; i < n; ++i) {
      const json& b = (*it)[static_cast<std::size_t>(i)];
      const std::string ipath = bpath + "[" + std::to_string(i) + "]";
      if (!b.is_array() || b.size() != 2) {
        reader.fail(ipath, core::expected_got("[lower, upper] (numbers or null)", describe(b)));
      }
      const double lo = b[0].is_null() ? -kInf : reader.number(b[0], ipath + "[0]");
      const double hi = b[1].is_null() ? kInf : reader.number(b[1], ipath + "[1]");
      if (lo > hi) {
        reader.fail(ipath, "lower bound " + b[0].dump() + " is greater than upper bound " + b[1].dump());
      }
      out.program.set_bounds(i, lo, hi);
    }
  }

  const std::string where_prefix = "problem " + out.name + ": ";
  {
    const std::string text = reader.string(reader.required(p, "objective", path), path + ".objective");
    const core::InputLocation where{reader.file(), 0, 0, where_prefix + "objective"};
    std::optional<std::vector<Expression>> residuals;
    if (options.detect_sum_of_squares) residuals = Expression::parse_sum_of_squares(text, n, where);
    if (residuals && !residuals->empty()) {
      out.objective_is_sum_of_squares = true;
      for (std::size_t k = 0; k < residuals->size(); ++k) {
        out.program.emplace<ExpressionEvaluator>("objective.residual[" + std::to_string(k) + "]", RowType::kSumOfSquares,
                                                 std::move((*residuals)[k]));
      }
    } else {
      out.program.emplace<ExpressionEvaluator>("objective", RowType::kCost, Expression::parse(text, n, where));
    }
  }

  if (const auto it = p.find("constraints"); it != p.end() && !it->is_null()) {
    const std::string cpath = path + ".constraints";
    if (!it->is_array()) reader.fail(cpath, core::expected_got("an array of constraints", describe(*it)));
    std::set<std::string> labels;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& c = (*it)[i];
      const std::string field = "constraints[" + std::to_string(i) + "]";
      const std::string ipath = path + "." + field;
      if (!c.is_object()) reader.fail(ipath, core::expected_got("an object {expr, type}", describe(c)));
      reader.check_keys(c, ipath, {"expr", "type", "name", "comment"});
      const std::string type = reader.string(reader.required(c, "type", ipath), ipath + ".type");
      RowType row_type;
      if (type == "eq") {
        row_type = RowType::kEquality;
      } else if (type == "ineq_le0") {
        row_type = RowType::kInequality;
      } else {
        reader.fail(ipath + ".type", core::expected_got("\"eq\" or \"ineq_le0\"", describe(c["type"])));
      }
      std::string label = field;
      if (const auto name = c.find("name"); name != c.end()) {
        label = reader.string(*name, ipath + ".name");
        if (label.empty()) reader.fail(ipath + ".name", "expected a non-empty name");
      }
      if (!labels.insert(label).second) reader.fail(ipath + ".name", "duplicate constraint name '" + label + "'");
      const std::string text = reader.string(reader.required(c, "expr", ipath), ipath + ".expr");
      Expression e = Expression::parse(text, n, core::InputLocation{reader.file(), 0, 0, where_prefix + field + ".expr"});
      out.program.emplace<ExpressionEvaluator>(label, row_type, std::move(e));
    }
  }

  if (const auto it = p.find("feasible"); it != p.end()) {
    if (!it->is_boolean()) reader.fail(path + ".feasible", core::expected_got("true or false", describe(*it)));
    out.feasible = it->get<bool>();
  }
  if (const auto it = p.find("f_star"); it != p.end() && !it->is_null()) {
    if (!out.feasible) reader.fail(path + ".f_star", "an infeasible problem (feasible: false) has no optimum: expected null");
    out.f_star = reader.number(*it, path + ".f_star");
  }
  if (const auto it = p.find("x_star"); it != p.end() && !it->is_null()) {
    if (!out.feasible) reader.fail(path + ".x_star", "an infeasible problem (feasible: false) has no optimum: expected null");
    out.x_star = reader.numbers(*it, path + ".x_star", n);
  }
  if (const auto it = p.find("source"); it != p.end() && !it->is_null()) {
    out.source = reader.string(*it, path + ".source");
  }
  reader.set_problem("");
  return out;
}

// nlohmann's parse_error::what() is "[json.exception.parse_error.101] parse error at line L,
// column C: <reason>"; the location goes into InputLocation, the reason into the message.
[[noreturn]] void rethrow_syntax_error(const json::parse_error& e, const std::string& text, const std::string& file) {
  core::InputLocation loc{file, 0, 0, ""};
  if (e.byte > 0) {
    const std::size_t end = std::min<std::size_t>(e.byte, text.size() + 1);
    loc.line = 1;
    loc.column = 0;
    for (std::size_t i = 0; i + 1 < end; ++i) {
      if (text[i] == '\n') {
        ++loc.line;
        loc.column = 0;
      } else {
        ++loc.column;
      }
    }
    loc.column += 1;
  }
  std::string reason = e.what();
  const std::size_t at = reason.find("parse error");
  if (at != std::string::npos) {
    const std::size_t colon = reason.find(": ", at);
    if (colon != std::string::npos) reason = reason.substr(colon + 2);
  }
  throw core::InputError(loc, "invalid JSON: " + reason);
}

}  // namespace

std::vector<TestProblem> parse_problem_file(const std::string& json_text, const std::string& file_label,
                                            const ProblemFileOptions& options) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    rethrow_syntax_error(e, json_text, file_label);
  } catch (const json::exception& e) {
    // The parser's other error: out_of_range 406, a number that overflows a double ("1e400"),
    // which carries no position. what() is "[json.exception.out_of_range.406] <reason>".
    std::string reason = e.what();
    const std::size_t bracket = reason.find("] ");
    if (reason.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) reason = reason.substr(bracket + 2);
    throw core::InputError({file_label, 0, 0, ""}, "invalid JSON: " + reason);
  }
  Reader reader(file_label);
  if (!root.is_object()) reader.fail("", core::expected_got("a JSON object with a \"problems\" array", describe(root)));
  reader.check_keys(root, "", {"format", "comment", "problems"});
  const json& problems = reader.required(root, "problems", "");
  if (!problems.is_array()) reader.fail("problems", core::expected_got("an array", describe(problems)));
  std::vector<TestProblem> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const std::string path = "problems[" + std::to_string(i) + "]";
    TestProblem problem = read_problem(reader, problems[i], path, options);
    if (!names.insert(problem.name).second) reader.fail(path + ".name", "duplicate problem name '" + problem.name + "'");
    out.push_back(std::move(problem));
  }
  return out;
}

std::vector<TestProblem> load_problem_file(const std::string& path, const ProblemFileOptions& options) {
  return parse_problem_file(core::read_file(path), path, options);
}

}  // namespace dvr::solvers
