// `dvr count`: the number of goal-reaching action sequences per length for a domain and a
// number of objects, counted by depth-first search without storing the tree.
#include <CLI/CLI.hpp>

#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/stopwatch.h"
#include "domains/symbolic_domains.h"
#include "logic/count.h"

namespace dvr::apps {
namespace {

struct CountOptions {
  std::string domain;
  int objects = 1;
  int max_length = 0;
  int faces = 4;
  bool json = false;
};

void run_count(const CountOptions& options, CommandContext& context) {
  const auto& registry = domains::symbolic_domains();
  auto domain = registry.create(options.domain, core::InputLocation{"", 0, 0, "--domain"});
  if (options.objects < 1) {
    throw core::InputError(core::InputLocation{"", 0, 0, "--objects"}, core::expected_got("at least 1", std::to_string(options.objects)));
  }
  if (options.max_length < 0 || options.max_length > 64) {
    throw core::InputError(core::InputLocation{"", 0, 0, "--max-length"},
                           core::expected_got("a length in 0..64", std::to_string(options.max_length)));
  }
  if (options.faces < 1) {
    throw core::InputError(core::InputLocation{"", 0, 0, "--faces"}, core::expected_got("at least 1", std::to_string(options.faces)));
  }
  std::vector<domains::SymbolicObject> objects;
  for (int i = 0; i < options.objects; ++i) objects.push_back({domain->object_name(i), options.faces});
  const logic::Task task = domain->make_task(objects);
  core::Stopwatch watch;
  const logic::CountResult result = logic::count_goal_sequences(task, options.max_length);
  const double seconds = watch.seconds();
  if (options.json) {
    nlohmann::ordered_json out;
    out["domain"] = options.domain;
    out["objects"] = options.objects;
    if (options.domain == "pushing") out["faces"] = options.faces;
    out["max_length"] = options.max_length;
    nlohmann::ordered_json counts = nlohmann::ordered_json::object();
    // Only lengths that have sequences, as in {"2": 8, "3": 32}.
    for (std::size_t l = 0; l < result.per_length.size(); ++l) {
      if (result.per_length[l] > 0) counts[std::to_string(l)] = result.per_length[l];
    }
    out["counts"] = counts;
    out["total"] = result.total();
    out["nodes_visited"] = result.nodes_visited;
    out["distinct_states"] = result.distinct_states;
    out["seconds"] = seconds;
    std::cout << out.dump() << '\n';
  } else {
    std::cout << "domain " << options.domain << ", " << options.objects << " object(s)";
    if (options.domain == "pushing") std::cout << ", " << options.faces << " faces";
    std::cout << ", sequences reaching the goal (first time) per length:\n";
    for (std::size_t l = 1; l < result.per_length.size(); ++l) std::cout << "  length " << l << ": " << result.per_length[l] << '\n';
    std::cout << "  total: " << result.total() << "  (" << result.nodes_visited << " nodes visited, "
              << result.distinct_states << " distinct states, " << seconds << " s)\n";
  }
  context.exit_code = 0;
}

void add_count_command(CLI::App& root, CommandContext& context) {
  auto options = std::make_shared<CountOptions>();
  CLI::App* cmd = root.add_subcommand("count", "Count goal-reaching action sequences per length (no tree stored)");
  cmd->add_option("--domain", options->domain, "pick_place or pushing")->required();
  cmd->add_option("--objects", options->objects, "number of objects (the first one is the goal's target)");
  cmd->add_option("--max-length", options->max_length, "longest sequence to count")->required();
  cmd->add_option("--faces", options->faces, "side faces per object (pushing: 4 box, 3 triangular, 5 pentagonal prism)");
  cmd->add_flag("--json", options->json, "print {\"domain\": ..., \"counts\": {\"1\": n, ...}} instead of a table");
  cmd->callback([options, &context] { run_count(*options, context); });
}

}  // namespace

DVR_REGISTER_COMMAND(add_count_command);

}  // namespace dvr::apps
