// solvers::Expression::parse and parse_sum_of_squares: the arithmetic expressions of NLP problem
// files, then one evaluation of value and gradient of what parsed (the compiled bytecode). The
// first byte is the number of variables (0..15), the rest the expression text.
#include <vector>

#include "fuzz/fuzz_input.h"
#include "solvers/expression.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int num_variables = data[0] % 16;
  const std::string text = dvr::fuzz::as_text(data + 1, size - 1);
  dvr::fuzz::run_parser([&] {
    const auto e = dvr::solvers::Expression::parse(text, num_variables, {"fuzz", 1, 0, "expr"});
    std::vector<double> x(static_cast<std::size_t>(e.num_local_variables()), 0.5);
    std::vector<double> g(x.size());
    e.value(x.data());
    e.gradient(x.data(), g.data());
  });
  dvr::fuzz::run_parser([&] { dvr::solvers::Expression::parse_sum_of_squares(text, num_variables); });
  return 0;
}
