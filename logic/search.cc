#include "logic/search.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "logic/search_run.h"

namespace dvr::logic {

const char* search_status_name(SearchStatus status) {
  switch (status) {
    case SearchStatus::kSolved:
      return "solved";
    case SearchStatus::kExhausted:
      return "exhausted";
    case SearchStatus::kBudgetExhausted:
      return "budget_exhausted";
    case SearchStatus::kInterrupted:
      return "interrupted";
    case SearchStatus::kGaveUp:
      return "gave_up";
  }
  return "?";
}

namespace {

core::InputLocation with_key(core::InputLocation where, const std::string& key) {
  where.key = where.key.empty() ? key : where.key + "." + key;
  return where;
}

const char* threshold_mode_name(ThresholdMode mode) {
  switch (mode) {
    case ThresholdMode::kRelaxed:
      return "relaxed";
    case ThresholdMode::kNone:
      return "none";
    case ThresholdMode::kFixed:
      return "fixed";
  }
  return "?";
}

// A coarse match is weaker evidence than an exact one: its factor lies between failure_penalty and 1.
std::string coarse_range(const SearchOptions& o) {
  std::ostringstream text;
  text << "a factor in [failure_penalty = " << o.failure_penalty << ", 1]";
  return text.str();
}

}  // namespace

void validate_search_options(const SearchOptions& o, const core::InputLocation& where) {
  auto demand = [&](bool ok, const std::string& key, const std::string& expected, double got) {
    if (!ok) {
      std::ostringstream text;
      text << got;
      throw core::InputError(with_key(where, key), core::expected_got(expected, text.str()));
    }
  };
  demand(o.max_length >= 1 && o.max_length < 65535, "max_length", "an integer in 1..65534", o.max_length);
  demand(o.max_solutions >= 0, "max_solutions", "0 (all) or a positive integer", o.max_solutions);
  demand(!std::isnan(o.time_budget), "time_budget", "seconds (<= 0 or .inf: no budget)", o.time_budget);
  demand(o.threshold >= 0 && o.threshold <= 1, "threshold", "a probability in [0, 1]", o.threshold);
  demand(o.cost_threshold >= 0 && std::isfinite(o.cost_threshold), "cost_threshold", "a finite cost >= 0", o.cost_threshold);
  demand(o.discount > 0 && o.discount < 1, "discount", "a factor in (0, 1)", o.discount);
  demand(o.classifier_threshold >= 0 && o.classifier_threshold <= 1, "classifier_threshold", "a probability in [0, 1]",
         o.classifier_threshold);
  demand(o.failure_penalty > 0 && o.failure_penalty <= 1, "failure_penalty", "a factor in (0, 1]", o.failure_penalty);
  demand(o.coarse_failure_penalty >= o.failure_penalty && o.coarse_failure_penalty <= 1, "coarse_failure_penalty",
         coarse_range(o), o.coarse_failure_penalty);
}

SearchOptions parse_search_options(const core::ConfigNode& section) {
  section.require_only_keys({"strategy", "time_budget", "max_length", "max_solutions", "threshold_mode", "threshold",
                             "cost_threshold", "discount", "classifier_threshold", "prune", "pose_infeasible",
                             "refute_prefixes", "failure_penalty", "coarse_failure_penalty", "trace"});
  SearchOptions o;
  o.strategy = section.get<std::string>("strategy", o.strategy);
  o.time_budget = section.get<double>("time_budget", o.time_budget);
  o.max_length = section.get<int>("max_length");
  o.max_solutions = section.get<int>("max_solutions", o.max_solutions);
  if (auto mode = section.find("threshold_mode")) {
    const std::string text = mode->as<std::string>();
    if (text == "relaxed") {
      o.threshold_mode = ThresholdMode::kRelaxed;
    } else if (text == "none") {
      o.threshold_mode = ThresholdMode::kNone;
    } else if (text == "fixed") {
      o.threshold_mode = ThresholdMode::kFixed;
    } else {
      mode->fail(core::expected_got("relaxed, none or fixed", "'" + text + "'"));
    }
  }
  if (auto prune = section.find("prune")) {
    const std::string text = prune->as<std::string>();
    if (text == "none") {
      o.prune = SearchOptions::Prune::kNone;
    } else if (text == "pose") {
      o.prune = SearchOptions::Prune::kPose;
    } else if (text == "sequence") {
      o.prune = SearchOptions::Prune::kSequence;
    } else {
      prune->fail(core::expected_got("none, pose or sequence", "'" + text + "'"));
    }
  }
  if (auto node = section.find("pose_infeasible")) {
    const std::string text = node->as<std::string>();
    if (text == "defer") {
      o.pose_infeasible = SearchOptions::PoseInfeasible::kDefer;
    } else if (text == "prune") {
      o.pose_infeasible = SearchOptions::PoseInfeasible::kPrune;
    } else {
      node->fail(core::expected_got("defer or prune", "'" + text + "'"));
    }
  }
  o.threshold = section.get<double>("threshold", o.threshold);
  o.cost_threshold = section.get<double>("cost_threshold", o.cost_threshold);
  o.discount = section.get<double>("discount", o.discount);
  o.classifier_threshold = section.get<double>("classifier_threshold", o.classifier_threshold);
  o.refute_prefixes = section.get<bool>("refute_prefixes", o.refute_prefixes);
  o.failure_penalty = section.get<double>("failure_penalty", o.failure_penalty);
  o.coarse_failure_penalty = section.get<double>("coarse_failure_penalty", o.coarse_failure_penalty);
  o.trace = section.get<bool>("trace", o.trace);
  // Range errors point at the offending key's line.
  auto check = [&](const char* key, bool ok, const std::string& expected, double got) {
    if (ok) return;
    std::ostringstream text;
    text << got;
    if (auto node = section.find(key)) node->fail(core::expected_got(expected, text.str()));
    section.fail(std::string(key) + ": " + core::expected_got(expected, text.str()));
  };
  check("max_length", o.max_length >= 1 && o.max_length < 65535, "an integer in 1..65534", o.max_length);
  check("max_solutions", o.max_solutions >= 0, "0 (all) or a positive integer", o.max_solutions);
  check("threshold", o.threshold >= 0 && o.threshold <= 1, "a probability in [0, 1]", o.threshold);
  check("cost_threshold", o.cost_threshold >= 0 && std::isfinite(o.cost_threshold), "a finite cost >= 0", o.cost_threshold);
  check("discount", o.discount > 0 && o.discount < 1, "a factor in (0, 1)", o.discount);
  check("classifier_threshold", o.classifier_threshold >= 0 && o.classifier_threshold <= 1, "a probability in [0, 1]",
        o.classifier_threshold);
  check("failure_penalty", o.failure_penalty > 0 && o.failure_penalty <= 1, "a factor in (0, 1]", o.failure_penalty);
  check("coarse_failure_penalty", o.coarse_failure_penalty >= o.failure_penalty && o.coarse_failure_penalty <= 1,
        coarse_range(o), o.coarse_failure_penalty);
  validate_search_options(o, section.location());
  return o;
}

SearchRegistry& search_strategies() {
  static SearchRegistry registry = [] {
    SearchRegistry r("search strategy");
    register_bfs_search(r);
    register_multibound_search(r);
    register_guided_search(r);
    register_classifier_search(r);
    return r;
  }();
  return registry;
}

std::unique_ptr<SearchStrategy> make_search_strategy(const SearchOptions& options, const core::InputLocation& where) {
  validate_search_options(options, where);
  return search_strategies().create(options.strategy, options, where);
}

std::unique_ptr<SearchStrategy> make_search_strategy(const core::ConfigNode& section) {
  const SearchOptions options = parse_search_options(section);
  core::InputLocation where = section.location();
  if (auto node = section.find("strategy")) where = node->location();
  return make_search_strategy(options, where);
}

std::string trace_json(const SearchResult& result, const Task& task) {
  using nlohmann::ordered_json;
  const Tree* tree = result.tree.get();
  auto sequence_names = [&](const std::vector<ActionId>& actions) {
    ordered_json names = ordered_json::array();
    for (ActionId a : actions) names.push_back(task.action_name(a));
    return names;
  };
  ordered_json out;
  out["strategy"] = result.strategy;
  out["status"] = search_status_name(result.status);
  out["seconds"] = result.seconds;
  const auto& o = result.options;
  out["options"] = {{"max_length", o.max_length}, {"max_solutions", o.max_solutions},
                    {"time_budget", std::isfinite(o.time_budget) ? ordered_json(o.time_budget) : ordered_json(nullptr)},
                    {"threshold_mode", threshold_mode_name(o.threshold_mode)}, {"threshold", o.threshold},
                    {"cost_threshold", o.cost_threshold}, {"discount", o.discount},
                    {"classifier_threshold", o.classifier_threshold}, {"refute_prefixes", o.refute_prefixes},
                    {"failure_penalty", o.failure_penalty}, {"coarse_failure_penalty", o.coarse_failure_penalty}};
  const auto& c = result.counters;
  out["counters"] = {{"nlps", {{"pose", c.nlps[0]}, {"sequence", c.nlps[1]}, {"path", c.nlps[2]}}},
                     {"infeasible", {{"pose", c.infeasible[0]}, {"sequence", c.infeasible[1]}, {"path", c.infeasible[2]}}},
                     {"predictor_queries", c.predictor_queries},
                     {"nodes_expanded", c.nodes_expanded},
                     {"nodes_created", c.nodes_created},
                     {"leaves", c.leaves},
                     {"pruned", c.pruned},
                     {"relaxations", c.relaxations},
                     {"nlp_seconds", c.nlp_seconds}};
  out["final_threshold"] = result.final_threshold;
  out["tree"] = {{"nodes", result.tree_nodes}, {"bytes", result.tree_bytes}};
  ordered_json solutions = ordered_json::array();
  for (const auto& s : result.solutions) {
    solutions.push_back({{"node", s.node}, {"actions", sequence_names(s.actions)}, {"cost", s.cost}, {"time", s.time_found}});
  }
  out["solutions"] = solutions;
  ordered_json events = ordered_json::array();
  for (const auto& e : result.trace) {
    ordered_json j;
    j["t"] = e.time;
    switch (e.kind) {
      case TraceKind::kExpand:
        j["event"] = "expand";
        j["node"] = e.node;
        j["depth"] = e.depth;
        j["children"] = static_cast<std::int64_t>(e.value);
        break;
      case TraceKind::kPredict:
        j["event"] = "predict";
        j["node"] = e.node;
        j["depth"] = e.depth;
        j["value"] = e.value;
        break;
      case TraceKind::kEvaluate:
        j["event"] = "evaluate";
        j["node"] = e.node;
        j["depth"] = e.depth;
        j["level"] = bound_level_name(static_cast<BoundLevel>(e.level));
        j["feasible"] = e.feasible;
        j["cost"] = e.value;
        if (tree) {
          j["actions"] = sequence_names(tree->sequence(e.node));
          const std::string& reason = tree->bound_reason(e.node, static_cast<BoundLevel>(e.level));
          if (!reason.empty()) j["reason"] = reason;
        }
        break;
      case TraceKind::kPrune:
        j["event"] = "prune";
        j["node"] = e.node;
        j["depth"] = e.depth;
        break;
      case TraceKind::kRelax:
        j["event"] = "relax";
        j["threshold"] = e.value;
        break;
      case TraceKind::kSolution:
        j["event"] = "solution";
        j["node"] = e.node;
        j["depth"] = e.depth;
        j["cost"] = e.value;
        break;
    }
    events.push_back(std::move(j));
  }
  out["events"] = events;
  return out.dump(1);
}

void write_trace_json(const std::string& path, const SearchResult& result, const Task& task) {
  core::AtomicFile file(path);
  file.stream() << trace_json(result, task) << '\n';
  file.commit();
}

}  // namespace dvr::logic
