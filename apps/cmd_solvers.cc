// `dvr solvers list`: the NLP backends of this build and their capabilities.
// `dvr solvers compare`: every problem of one or more problem files (default: the shipped ones)
// solved by every selected backend, printed as a table and optionally written as JSON records.
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.h"
#include "apps/shipped_data.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "solvers/problem_file.h"
#include "solvers/solver.h"

namespace dvr::apps {
namespace {

using solvers::Status;

const char* const kDefaultProblemFiles[] = {"data/nlp/reference_problems.json", "data/nlp/extra_problems.json"};

struct CompareArgs {
  std::vector<std::string> problem_files;
  std::vector<std::string> solver_ids;
  std::string json_out;
  std::vector<std::string> options;
  int max_iterations = -1;
  double time_limit = -1.0;
  bool no_sum_of_squares = false;
};

core::InputLocation option_location(const std::string& entry) { return core::InputLocation{"", 0, 0, "--option " + entry}; }

double parse_double(const std::string& text, const std::string& entry) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    throw core::InputError(option_location(entry), core::expected_got("a number", "\"" + text + "\""));
  }
  return v;
}
int parse_int(const std::string& text, const std::string& entry) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw core::InputError(option_location(entry), core::expected_got("an integer", "\"" + text + "\""));
  }
  return v;
}

// Applies one common option; returns false if `key` is not a common option.
bool apply_common(solvers::Options& o, const std::string& key, const std::string& value, const std::string& entry) {
  if (key == "tolerance") {
    o.tolerance = parse_double(value, entry);
  } else if (key == "feasibility_tolerance") {
    o.feasibility_tolerance = parse_double(value, entry);
  } else if (key == "stationarity_tolerance") {
    o.stationarity_tolerance = parse_double(value, entry);
  } else if (key == "max_iterations") {
    o.max_iterations = parse_int(value, entry);
  } else if (key == "time_limit") {
    o.time_limit_seconds = parse_double(value, entry);
  } else if (key == "verbosity") {
    o.verbosity = parse_int(value, entry);
  } else {
    return false;
  }
  return true;
}

// Options per solver id from the common flags and `--option [solver:]key=value` entries.
// Unscoped entries go to every selected backend (each rejects keys it does not know).
std::map<std::string, solvers::Options> build_options(const CompareArgs& args) {
  solvers::Options base;
  if (args.max_iterations >= 0) base.max_iterations = args.max_iterations;
  if (args.time_limit >= 0) base.time_limit_seconds = args.time_limit;
  std::map<std::string, solvers::Options> per_solver;
  for (const auto& id : args.solver_ids) per_solver[id] = base;
  const auto& registry = solvers::solver_registry();
  // Unscoped entries first, so that a scoped entry overrides them for its backend.
  for (int pass = 0; pass < 2; ++pass) {
    for (const std::string& entry : args.options) {
      const std::size_t eq = entry.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw core::InputError(core::InputLocation{"", 0, 0, "--option"},
                               core::expected_got("[solver:]key=value", "\"" + entry + "\""));
      }
      std::string key = entry.substr(0, eq);
      const std::string value = entry.substr(eq + 1);
      std::string scope;
      if (const std::size_t colon = key.find(':'); colon != std::string::npos) {
        scope = key.substr(0, colon);
        key = key.substr(colon + 1);
        if (!registry.contains(scope)) {
          throw core::InputError(option_location(entry), "unknown solver backend '" + scope + "' (known: " +
                                                             registry.joined_names() + ")");
        }
        if (key.empty()) throw core::InputError(option_location(entry), "empty option name");
      }
      if ((pass == 0) != scope.empty()) continue;
      // A common key's value is checked even when no backend is selected (stub builds).
      solvers::Options probe;
      apply_common(probe, key, value, entry);
      for (auto& [id, options] : per_solver) {
        if (!scope.empty() && scope != id) continue;
        if (!apply_common(options, key, value, entry)) options.backend[key] = value;
      }
    }
  }
  return per_solver;
}

struct Record {
  std::string problem, solver;
  Status status = Status::kSolverError;
  std::string message;
  double f = NAN, f_star = NAN, abs_error = NAN, max_violation = NAN;
  int iterations = 0, evaluations = 0;
  double ms = 0.0;
};

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

void write_json(const std::string& path, const std::vector<Record>& records) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Record& r : records) {
    nlohmann::ordered_json j;
    j["problem"] = r.problem;
    j["solver"] = r.solver;
    j["status"] = solvers::to_string(r.status);
    j["f"] = number_or_null(r.f);
    j["f_star"] = number_or_null(r.f_star);
    j["abs_error"] = number_or_null(r.abs_error);
    j["max_violation"] = number_or_null(r.max_violation);
    j["iterations"] = r.iterations;
    j["evaluations"] = r.evaluations;
    j["ms"] = r.ms;
    j["message"] = r.message;
    out.push_back(std::move(j));
  }
  core::AtomicFile file(path);
  file.stream() << out.dump(1) << '\n';
  file.commit();
}

std::string fixed(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1e", v);
  return buffer;
}

void print_table(const std::vector<Record>& records, std::ostream& out) {
  std::size_t wp = 7, ws = 6;
  for (const Record& r : records) {
    wp = std::max(wp, r.problem.size());
    ws = std::max(ws, r.solver.size());
  }
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-*s  %-15s  %9s  %9s  %6s  %6s  %9s\n", static_cast<int>(wp), "problem",
                static_cast<int>(ws), "solver", "status", "|f - f*|", "max viol", "iters", "evals", "ms");
  out << line;
  std::map<std::string, int> counts;
  for (const Record& r : records) {
    const bool ran = r.status != Status::kUnsupported;
    std::snprintf(line, sizeof line, "%-*s  %-*s  %-15s  %9s  %9s  %6s  %6s  %9s\n", static_cast<int>(wp),
                  r.problem.c_str(), static_cast<int>(ws), r.solver.c_str(), solvers::to_string(r.status),
                  sci(r.abs_error).c_str(), sci(r.max_violation).c_str(), ran ? std::to_string(r.iterations).c_str() : "-",
                  ran ? std::to_string(r.evaluations).c_str() : "-", ran ? fixed(r.ms).c_str() : "-");
    out << line;
    ++counts[solvers::to_string(r.status)];
  }
  out << records.size() << " runs:";
  for (const auto& [status, count] : counts) out << ' ' << status << ' ' << count;
  out << '\n';
}

std::vector<std::string> default_solver_ids() {
  std::vector<std::string> ids;
  for (const auto& id : solvers::solver_registry().names()) {
    if (solvers::solver_available(id)) ids.push_back(id);
  }
  return ids;
}

void run_compare(CompareArgs args, CommandContext& context) {
  // Validate everything before the first solve: ids, options, files.
  if (args.solver_ids.empty()) args.solver_ids = default_solver_ids();
  std::vector<std::unique_ptr<solvers::Solver>> backends;
  for (const auto& id : args.solver_ids) {
    backends.push_back(solvers::solver_registry().create(id, core::InputLocation{"", 0, 0, "--solvers"}));
  }
  const auto options = build_options(args);
  if (args.problem_files.empty()) {
    for (const char* f : kDefaultProblemFiles) args.problem_files.push_back(shipped_path(f));
  }
  std::vector<solvers::TestProblem> problems;
  for (const auto& file : args.problem_files) {
    solvers::ProblemFileOptions load_options;
    load_options.detect_sum_of_squares = !args.no_sum_of_squares;
    for (auto& p : solvers::load_problem_file(file, load_options)) problems.push_back(std::move(p));
  }

  if (!args.json_out.empty()) core::require_writable(args.json_out);  // before the long part
  std::vector<Record> records;
  core::ProgressBar progress("solving", problems.size() * backends.size());
  for (const auto& problem : problems) {
    for (const auto& backend : backends) {
      Record r;
      r.problem = problem.name;
      r.solver = backend->id();
      r.f_star = problem.f_star.value_or(NAN);
      core::Stopwatch watch;
      try {
        const solvers::Result result = backend->solve(problem.program, problem.x0, options.at(backend->id()));
        r.ms = watch.milliseconds();
        r.status = result.status;
        r.message = result.message;
        if (result.status != Status::kUnsupported) {
          r.f = result.cost;
          r.max_violation = result.max_violation;
          r.iterations = result.iterations;
          r.evaluations = result.evaluations;
          if (problem.f_star) r.abs_error = std::fabs(result.cost - *problem.f_star);
        }
      } catch (const core::InputError&) {
        throw;  // a bad option: the whole comparison is invalid
      } catch (const core::NotAvailableError& e) {
        r.status = Status::kUnsupported;
        r.message = e.what();
      } catch (const std::exception& e) {
        // Backends promise not to throw for numerical trouble; record it rather than lose the run.
        r.ms = watch.milliseconds();
        r.status = Status::kSolverError;
        r.message = std::string("exception: ") + e.what();
      }
      records.push_back(std::move(r));
      progress.advance();
    }
  }
  progress.finish();
  if (!args.json_out.empty()) write_json(args.json_out, records);
  print_table(records, std::cout);
  context.exit_code = 0;
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

void run_list(CommandContext& context) {
  const auto& registry = solvers::solver_registry();
  struct Row {
    std::string id, version, rest;
  };
  std::vector<Row> rows;
  std::size_t wid = 2, wversion = 7;
  for (const auto& id : registry.names()) {
    const auto solver = registry.create(id);
    Row row{id, "", ""};
    if (!solvers::solver_available(id)) {
      row.version = "-";
      row.rest = "not available in this build";
    } else {
      const solvers::Capabilities c = solver->capabilities();
      row.version = solver->version();
      char rest[1024];
      std::snprintf(rest, sizeof rest, "%-4s  %-4s  %-6s  %-9s  %-14s  %s", yes_no(c.equalities).c_str(),
                    yes_no(c.inequalities).c_str(), yes_no(c.bounds).c_str(), c.needs_gradients ? "needed" : "unused",
                    c.exploits_sum_of_squares ? "exploited" : "-", c.notes.c_str());
      row.rest = rest;
    }
    wid = std::max(wid, row.id.size());
    wversion = std::max(wversion, row.version.size());
    rows.push_back(std::move(row));
  }
  char line[1400];
  std::snprintf(line, sizeof line, "%-*s  %-*s  %-4s  %-4s  %-6s  %-9s  %-14s  %s\n", static_cast<int>(wid), "id",
                static_cast<int>(wversion), "version", "eq", "ineq", "bounds", "gradients", "sum-of-squares", "notes");
  std::cout << line;
  for (const Row& row : rows) {
    std::snprintf(line, sizeof line, "%-*s  %-*s  %s\n", static_cast<int>(wid), row.id.c_str(), static_cast<int>(wversion),
                  row.version.c_str(), row.rest.c_str());
    std::cout << line;
  }
  context.exit_code = 0;
}

void add_solvers_command(CLI::App& root, CommandContext& context) {
  CLI::App* solvers_cmd = root.add_subcommand("solvers", "NLP backends: list them, compare them on test problems");
  solvers_cmd->require_subcommand(1);

  CLI::App* list = solvers_cmd->add_subcommand("list", "the backends of this build and their capabilities");
  list->callback([&context] { run_list(context); });

  auto args = std::make_shared<CompareArgs>();
  CLI::App* compare = solvers_cmd->add_subcommand(
      "compare", "solve every problem of the problem files with every backend; print a table");
  compare->add_option("--problems", args->problem_files,
                      "problem files (JSON; default: data/nlp/reference_problems.json data/nlp/extra_problems.json)");
  compare->add_option("--solvers", args->solver_ids, "comma-separated backend ids (default: every available backend)")
      ->delimiter(',');
  compare->add_option("--json", args->json_out, "also write the results as a list of JSON records to this file");
  compare->add_option("--option", args->options,
                      "[solver:]key=value, repeatable; common keys: tolerance, feasibility_tolerance, "
                      "stationarity_tolerance, max_iterations, time_limit, verbosity; other keys go to the backends (solver: restricts to one backend)");
  compare->add_option("--max-iterations", args->max_iterations, "iteration limit per solve")->check(CLI::Range(1, 1000000000));
  compare->add_option("--time-limit", args->time_limit, "wall-time limit per solve, seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  compare->add_flag("--no-sum-of-squares", args->no_sum_of_squares,
                    "keep every objective as one scalar cost row (default: sums of squares become residual rows)");
  compare->callback([args, &context] { run_compare(*args, context); });
}

}  // namespace

DVR_REGISTER_COMMAND(add_solvers_command);

}  // namespace dvr::apps
