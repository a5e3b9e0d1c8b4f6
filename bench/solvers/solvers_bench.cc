// Every available NLP backend of this build on scalable sparse problems (chained Rosenbrock as
// sum-of-squares rows, a banded equality-constrained problem), n = 10 ... 10000, side by side in
// one run with each backend's time as a ratio to Ipopt's; then Ipopt's Hessian choices
// (Gauss-Newton, exact, limited-memory) on the sum-of-squares problem, and Ipopt's scaling on
// the banded problem. Combinations predicted to take longer than the budget are skipped (said so).
//   dvr_solvers_bench [--max-n 10000] [--budget 10] [--solvers ipopt,nlopt/slsqp,...]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "solvers/solver.h"
#include "tests/testing/scalable_problems.h"

namespace {

using dvr::solvers::Options;
using dvr::solvers::Result;
using dvr::solvers::Status;
using dvr::testing::ScalableProblem;

struct Measurement {
  Result result;
  double seconds = 0.0;      // median wall time of the repetitions
  double cpu_seconds = 0.0;  // median process CPU time (all threads) of the repetitions
  int repetitions = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Repeats small solves so that millisecond timings are not noise; medians are reported. CPU
// time is printed next to wall time because the machine may be shared: a loaded machine
// stretches wall time but not the CPU time a solve needs.
Measurement measure(dvr::solvers::Solver& solver, const ScalableProblem& p, const Options& o) {
  Measurement m;
  std::vector<double> wall, cpu;
  dvr::core::Stopwatch total;
  do {
    const std::clock_t c0 = std::clock();
    dvr::core::Stopwatch watch;
    m.result = solver.solve(p.program, p.x0, o);
    wall.push_back(watch.seconds());
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
  } while (total.seconds() < 0.3 && wall.size() < 15 && m.result.status != Status::kUnsupported);
  m.seconds = median(wall);
  m.cpu_seconds = median(cpu);
  m.repetitions = static_cast<int>(wall.size());
  return m;
}

ScalableProblem make(const std::string& kind, int n, bool gauss_newton_only = true) {
  return kind == "chained_rosenbrock" ? dvr::testing::chained_rosenbrock(n, gauss_newton_only)
                                      : dvr::testing::banded_equality(n);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dvr solver backends on scalable sparse problems"};
  int max_n = 10000;
  double budget = 10.0;
  std::string solver_list;
  app.add_option("--max-n", max_n, "largest problem size (10, 100, ... up to this)");
  app.add_option("--budget", budget, "skip a combination predicted to exceed this many seconds; also each solve's time limit");
  app.add_option("--solvers", solver_list, "comma-separated backend ids (default: every available one)");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> ids = solver_list.empty() ? dvr::solvers::solver_registry().names() : split(solver_list);
  // Ipopt first: it is the reference of the ratios.
  std::stable_partition(ids.begin(), ids.end(), [](const std::string& id) { return id == "ipopt"; });
  std::vector<std::string> unavailable;
  ids.erase(std::remove_if(ids.begin(), ids.end(),
                           [&](const std::string& id) {
                             const bool gone = !dvr::solvers::solver_available(id);
                             if (gone) unavailable.push_back(id);
                             return gone;
                           }),
            ids.end());
  std::vector<int> sizes;
  for (int n = 10; n <= max_n; n *= 10) sizes.push_back(n);

  Options options;
  options.time_limit_seconds = budget;
  options.max_iterations = 3000;

  std::printf("# dvr solver backends on scalable sparse problems (median wall time of repeated solves)\n");
  if (!unavailable.empty()) {
    std::printf("# not available in this build:");
    for (const auto& id : unavailable) std::printf(" %s", id.c_str());
    std::printf("\n");
  }
  std::printf("%-19s %6s  %-13s %-15s %10s %10s %6s %7s %10s %10s %9s\n", "problem", "n", "backend", "status",
              "wall ms", "cpu ms", "iters", "evals", "|f-f*|", "violation", "cpu/ipopt");

  std::map<std::pair<std::string, std::string>, std::vector<double>> history;  // (problem, id) -> seconds
  std::map<std::pair<std::string, std::string>, std::string> unsupported;     // (problem, id) -> reason
  std::map<std::string, std::vector<std::pair<int, double>>> ipopt_times;      // problem -> (n, s)
  for (const std::string kind : {"chained_rosenbrock", "banded_equality"}) {
    for (int n : sizes) {
      const ScalableProblem problem = make(kind, n);
      double ipopt_seconds = 0.0;
      for (const std::string& id : ids) {
        auto& past = history[{kind, id}];
        if (auto u = unsupported.find({kind, id}); u != unsupported.end()) {
          std::printf("%-19s %6d  %-13s unsupported (as for n = %d)\n", kind.c_str(), n, id.c_str(), sizes.front());
          continue;
        }
        if (!past.empty()) {
          // Predict from the growth seen so far (at least linear); a time-limited or skipped
          // run at the previous size means this one is skipped too.
          const double last = past.back();
          // Growth capped at 100 (quadratic): overhead-dominated small sizes exaggerate it, and
          // an underestimate costs at most one time-limited run.
          const double growth = past.size() >= 2 && past[past.size() - 2] > 0
                                    ? std::clamp(last / past[past.size() - 2], 10.0, 100.0)
                                    : 10.0;
          if (last < 0 || last * growth > budget) {
            std::printf("%-19s %6d  %-13s skipped (predicted > %.0f s from %s)\n", kind.c_str(), n, id.c_str(), budget,
                        last < 0 ? "the smaller size" : "the smaller sizes");
            past.push_back(-1.0);
            continue;
          }
        }
        auto solver = dvr::solvers::make_solver(id);
        const Measurement m = measure(*solver, problem, options);
        const Result& r = m.result;
        if (r.status == Status::kUnsupported) {
          std::printf("%-19s %6d  %-13s unsupported: %s\n", kind.c_str(), n, id.c_str(), r.message.c_str());
          unsupported[{kind, id}] = r.message;
          continue;
        }
        past.push_back(r.status == Status::kTimeLimit ? -1.0 : m.seconds);
        if (id == "ipopt") {
          ipopt_seconds = m.cpu_seconds;
          ipopt_times[kind].push_back({n, m.cpu_seconds});
        }
        char ratio[32] = "-";
        if (ipopt_seconds > 0) std::snprintf(ratio, sizeof ratio, "%.3g", m.cpu_seconds / ipopt_seconds);
        std::printf("%-19s %6d  %-13s %-15s %10.2f %10.2f %6d %7d %10.2e %10.2e %9s\n", kind.c_str(), n, id.c_str(),
                    dvr::solvers::to_string(r.status), m.seconds * 1e3, m.cpu_seconds * 1e3, r.iterations, r.evaluations,
                    std::abs(r.cost - problem.f_star), r.max_violation, ratio);
        std::fflush(stdout);
      }
    }
  }

  if (dvr::solvers::solver_available("ipopt")) {
    std::printf("\n# Ipopt Hessian on chained Rosenbrock (sum of squares): Gauss-Newton 2 J^T J (default),\n"
                "# exact (Gauss-Newton + supplied residual curvature), limited-memory (L-BFGS)\n");
    std::printf("%6s  %9s %10s  %9s %10s  %9s %10s   (ms = CPU)\n", "n", "GN iters", "GN ms", "ex iters", "ex ms",
                "LM iters", "LM ms");
    auto ipopt = dvr::solvers::make_solver("ipopt");
    // L-BFGS needs many more iterations: a longer time limit, so that it finishes at n = 10000.
    Options hessian_options = options;
    hessian_options.time_limit_seconds = 6 * budget;
    for (int n : sizes) {
      const ScalableProblem gn_problem = make("chained_rosenbrock", n, true);
      const ScalableProblem exact_problem = make("chained_rosenbrock", n, false);
      Options lm = hessian_options;
      lm.backend["hessian_approximation"] = "limited-memory";
      const Measurement gn = measure(*ipopt, gn_problem, hessian_options);
      const Measurement ex = measure(*ipopt, exact_problem, hessian_options);
      const Measurement l = measure(*ipopt, gn_problem, lm);
      auto cell = [](const Measurement& m) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%9d %10.2f%s", m.result.iterations, m.cpu_seconds * 1e3,
                      m.result.status == Status::kSuccess ? " " : "*");
        return std::string(buf);
      };
      std::printf("%6d  %s %s %s\n", n, cell(gn).c_str(), cell(ex).c_str(), cell(l).c_str());
    }
    std::printf("# (* = not success: iteration or time limit)\n");

    std::printf("\n# Ipopt scaling on banded_equality (CPU time): time per variable stays flat when growth is linear\n");
    std::printf("%6s %10s %12s %14s\n", "n", "cpu ms", "us / n", "t(n)/t(n/10)");
    const auto& times = ipopt_times["banded_equality"];
    for (std::size_t i = 0; i < times.size(); ++i) {
      char growth[32] = "-";
      if (i > 0) std::snprintf(growth, sizeof growth, "%.1f", times[i].second / times[i - 1].second);
      std::printf("%6d %10.2f %12.3f %14s\n", times[i].first, times[i].second * 1e3, times[i].second * 1e6 / times[i].first,
                  growth);
    }
  }
  return 0;
}
