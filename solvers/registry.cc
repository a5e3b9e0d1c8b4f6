#include <set>

#include "solvers/backends.h"

namespace dvr::solvers {

const char* to_string(Status status) {
  switch (status) {
    case Status::kSuccess: return "success";
    case Status::kInfeasible: return "infeasible";
    case Status::kIterationLimit: return "iteration_limit";
    case Status::kTimeLimit: return "time_limit";
    case Status::kSolverError: return "solver_error";
    case Status::kUnsupported: return "unsupported";
    case Status::kNotStationary: return "not_stationary";
  }
  return "?";
}

std::string capability_gaps(const Capabilities& caps, const Program& program) {
  std::string gaps;
  auto add = [&](bool missing, const char* what) {
    if (missing) gaps += (gaps.empty() ? "" : ", ") + std::string(what);
  };
  add(program.has_rows(RowType::kEquality) && !caps.equalities, "equality rows");
  add(program.has_rows(RowType::kInequality) && !caps.inequalities, "inequality rows");
  add(program.has_bounds() && !caps.bounds, "bounds");
  add(program.has_rows(RowType::kCost) && !caps.cost_rows, "scalar cost rows");
  return gaps;
}

namespace {

class UnavailableSolver : public Solver {
 public:
  UnavailableSolver(std::string id, std::string library) : id_(std::move(id)), library_(std::move(library)) {}
  std::string id() const override { return id_; }
  std::string version() const override { return "not available"; }
  Capabilities capabilities() const override {
    Capabilities c;
    c.notes = library_ + " not available in this build";
    return c;
  }
  BackendDefaults defaults() const override { return {}; }
  void validate_options(const std::map<std::string, std::string>&) const override {}
  Result solve(const Program&, const std::vector<double>& x0, const Options&) override {
    Result r;
    r.status = Status::kUnsupported;
    r.message = id_ + ": " + library_ + " not available in this build";
    r.x = x0;
    r.solver_id = id_;
    r.solver_version = version();
    return r;
  }

 private:
  std::string id_, library_;
};

std::set<std::string>& unavailable_ids() {
  static std::set<std::string> ids;
  return ids;
}

}  // namespace

std::unique_ptr<Solver> make_unavailable_solver(const std::string& id, const std::string& library) {
  unavailable_ids().insert(id);
  return std::make_unique<UnavailableSolver>(id, library);
}

SolverRegistry& solver_registry() {
  static SolverRegistry registry = [] {
    SolverRegistry r("solver backend");
    register_ipopt_backend(r);
    register_nlopt_backends(r);
    register_ceres_backend(r);
    // Instantiate stubs once so that solver_available() knows them.
    for (const auto& id : r.names()) r.create(id);
    return r;
  }();
  return registry;
}

std::unique_ptr<Solver> make_solver(const std::string& id) { return solver_registry().create(id, core::InputLocation{"", 0, 0, "solver"}); }

bool solver_available(const std::string& id) {
  solver_registry();
  return solver_registry().contains(id) && unavailable_ids().count(id) == 0;
}

}  // namespace dvr::solvers
