// `dvr eval`: runs search strategies side by side on sampled scenes and writes a report
// (planning/eval.h). Jobs (scene x strategy) run in --jobs worker processes (this binary started
// again with --worker), each record written atomically as it finishes, so a killed eval resumes
// where it stopped (apps/worker_pool.h); --shard i/K splits the scenes over machines (copy the runs/ folders
// together and run again with --report-only to merge).
#include <CLI/CLI.hpp>


#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "apps/model_predictor.h"
#include "apps/worker_pool.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "planning/eval.h"

namespace dvr::apps {
namespace {

struct EvalArgs {
  planning::EvalOptions options;
  std::string strategies = "multibound";
  std::string shapes;
  std::string shard = "0/1";
  int jobs = 1;
  int worker = -1;  // internal: this process is worker `worker` of `jobs`
  bool report_only = false;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

void parse_shard(const std::string& text, planning::EvalOptions& o) {
  int i = -1, k = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &k, &tail) != 2) {
    throw core::InputError({"", 0, 0, "--shard"}, core::expected_got("i/K", "'" + text + "'"));
  }
  o.shard = i;
  o.shards = k;
}

// Runs this worker's share of the jobs (every jobs-th job not done yet).
int run_worker(const EvalArgs& a) {
  const auto jobs = planning::eval_jobs(a.options);
  for (std::size_t j = static_cast<std::size_t>(a.worker); j < jobs.size(); j += static_cast<std::size_t>(a.jobs)) {
    if (core::interrupt_requested()) return 130;
    if (!planning::job_done(a.options, jobs[j])) planning::run_eval_job(a.options, jobs[j]);
  }
  return core::interrupt_requested() ? 130 : 0;
}

int run(EvalArgs& a) {
  planning::EvalOptions& o = a.options;
  o.strategies = split(a.strategies);
  o.sample.shapes = split(a.shapes);
  parse_shard(a.shard, o);
  planning::validate_eval_options(o);
  for (const std::string& s : o.strategies) {
    if (o.model.empty() && strategy_needs_model(s)) {
      throw core::InputError({"", 0, 0, "--model"}, "the " + s + " strategy needs --model MODEL");
    }
  }
  if (a.worker >= 0) {
    tie_worker_to_parent();
    o.predictor = model_predictor(o.model);  // each worker process loads the model once
    return run_worker(a);
  }
  if (!o.model.empty() && !a.report_only) model_predictor(o.model);  // a bad model file fails before any worker starts
  std::filesystem::create_directories(std::filesystem::path(o.out_dir) / "runs");
  core::require_writable((std::filesystem::path(o.out_dir) / "report.json").string());
  if (!a.report_only) {
    const auto jobs = planning::eval_jobs(o);
    const int code = run_worker_pool("eval", a.jobs, jobs.size(), [&] {
      std::size_t done = 0;
      for (const auto& j : jobs) done += planning::job_done(o, j) ? 1 : 0;
      return done;
    });
    if (code == 130) {
      std::cerr << "dvr eval: interrupted; run the same command again to continue\n";
      return 130;
    }
  }
  const auto records = planning::read_run_records(o.out_dir);
  core::write_file_atomically((std::filesystem::path(o.out_dir) / "report.json").string(), planning::report_json(records, o));
  const std::string summary = planning::summarize_runs(records);
  core::write_file_atomically((std::filesystem::path(o.out_dir) / "summary.txt").string(), summary);
  std::cout << summary << "report: " << (std::filesystem::path(o.out_dir) / "report.json").string() << '\n';
  return 0;
}

void add_eval(CLI::App& root, CommandContext& context) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* eval = root.add_subcommand("eval", "run search strategies side by side on sampled scenes");
  eval->add_option("--domain", a->options.domain, "domain (pick_place)");
  eval->add_option("--scenes", a->options.scenes, "number of scenes")->check(CLI::Range(1, 10000000));
  eval->add_option("--seed", a->options.seed, "scene seed (use one never used for training)");
  eval->add_option("--start", a->options.first, "first scene index");
  eval->add_option("--strategies", a->strategies, "comma-separated strategies (multibound,bfs,...)");
  eval->add_option("--time-budget", a->options.time_budget, "seconds per scene and strategy (0: none)")
      ->check(CLI::Range(0.0, 1e7));
  eval->add_option("--objects", a->options.sample.objects, "objects per scene")->check(CLI::Range(1, 8));
  eval->add_option("--shapes", a->shapes, "comma-separated shapes to sample (domain default when empty)");
  eval->add_option("--config", a->options.config, "planner configuration")->check(CLI::ExistingFile);
  eval->add_option("--model", a->options.model, "trained model (dvr train) for guided, classifier and cost")
      ->check(CLI::ExistingFile);
  eval->add_option("-o,--output", a->options.out_dir, "report folder (runs/, scenes/, report.json, summary.txt)")->required();
  eval->add_option("--jobs", a->jobs, "worker processes")
      ->check(CLI::Range(1, 256))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  eval->add_option("--shard", a->shard, "i/K: run the scenes with index % K == i (several machines)");
  eval->add_flag("--report-only", a->report_only, "only rebuild report.json and summary.txt from runs/");
  eval->add_option("--worker", a->worker, "internal")->group("");
  eval->callback([a, &context] { context.exit_code = run(*a); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_eval);
}  // namespace dvr::apps
