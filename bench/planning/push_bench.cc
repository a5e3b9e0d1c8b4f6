// Pushing path NLPs per backend (docs/benchmarks.md, "Pushing"): solves given action sequences of
// a pushing scene at the path level with each backend, every solve with a fresh evaluator (no
// cache), and prints per backend and sequence the verdict, the iterations and the seconds, then
// the median seconds per backend over all solves. "domain" is the scene's planner configuration
// (domains/pushing/planner.yaml) as dvr plan uses it; other ids run that backend's attempts from
// the bounds file's `backends:` section (BoundOptions::use_backend).
//   push_bench SCENE.yaml --sequence "(grasp hook);(push hook_shaft box box_f4);(final box)"
//              [--sequence ...] [--backends domain,ceres/auglag] [--repeat N]
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "planning/evaluator.h"
#include "planning/planner.h"
#include "planning/scene.h"

using namespace dvr;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const auto b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pushing path NLPs per backend"};
  std::string scene_file;
  std::vector<std::string> sequences;
  std::string backends = "domain";
  int repeat = 1;
  app.add_option("scene", scene_file, "pushing scene file")->required()->check(CLI::ExistingFile);
  app.add_option("--sequence", sequences, "actions separated by ';'")->required();
  app.add_option("--backends", backends, "comma-separated: domain (the planner config) or backend ids");
  app.add_option("--repeat", repeat, "solves per sequence and backend")->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  try {
    const planning::PlanningScene scene = planning::load_planning_scene(scene_file);
    const logic::Task task = scene.domain->make_task(scene);
    std::map<std::string, logic::ActionId> by_name;
    for (logic::ActionId a = 0; a < static_cast<logic::ActionId>(task.num_actions()); ++a) by_name[task.action_name(a)] = a;
    std::vector<std::vector<logic::ActionId>> seqs;
    for (const std::string& s : sequences) {
      std::vector<logic::ActionId> seq;
      for (const std::string& a : split(s, ';')) {
        const auto it = by_name.find(a);
        if (it == by_name.end()) throw core::InputError({"", 0, 0, "--sequence"}, "unknown action " + a);
        seq.push_back(it->second);
      }
      seqs.push_back(seq);
    }
    const planning::PlannerConfig config = planning::default_planner_config(*scene.domain);
    std::printf("%-14s %-70s %-10s %9s %9s\n", "backend", "sequence", "verdict", "path s", "start s");
    for (const std::string& backend : split(backends, ',')) {
      motion::BoundOptions options = config.bounds;
      if (backend != "domain") options.use_backend(backend);
      std::vector<double> times;
      for (std::size_t k = 0; k < seqs.size(); ++k) {
        for (int r = 0; r < repeat; ++r) {
          planning::SceneEvaluator evaluator(scene, task, options);
          const logic::Evaluation e = evaluator.evaluate(task, seqs[k], core::BoundLevel::kPath);
          // The path NLP, and the sequence bound that starts it (solved first by the evaluator).
          const double seconds = evaluator.counters().seconds[2];
          times.push_back(seconds);
          std::printf("%-14s %-70s %-10s %9.3f %9.3f\n", backend.c_str(), sequences[k].c_str(),
                      e.feasible ? "feasible" : "infeasible", seconds, evaluator.counters().seconds[1]);
          std::fflush(stdout);
        }
      }
      std::printf("%-14s median %.3f s over %zu path solves\n", backend.c_str(), median(times), times.size());
    }
  } catch (const core::Error& e) {
    std::cerr << "push_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
