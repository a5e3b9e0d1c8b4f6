// `dvr eval`: runs search strategies side by side on sampled scenes and writes a report
// (planning/eval.h). Jobs (scene x strategy) run in --jobs worker processes (this binary started
// again with --worker; each takes the next job not yet claimed), each record written atomically as
// it finishes, so a killed eval resumes where it stopped (apps/worker_pool.h); --shard i/K splits the scenes over machines (copy the runs/ folders
// together and run again with --report-only to merge); under mpirun every rank is a worker and
// rank 0 writes the report. The report's figures come from plot_eval.py (embedded, written next
// to the report and run with python3 and matplotlib).
#include <CLI/CLI.hpp>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/model_predictor.h"
#include "apps/mpi_world.h"
#include "apps/worker_pool.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/job_claims.h"
#include "core/progress.h"
#include "planning/eval.h"

namespace dvr::apps {
const std::string* embedded_app_file(const std::string& name);  // app_files.cc (CMake: dvr_embed_files)
namespace {

struct EvalArgs {
  planning::EvalOptions options;
  std::string strategies = "multibound";
  std::string shapes;
  std::string shard = "0/1";
  std::string objects = "2";
  bool plots = true;
  int jobs = 1;
  int worker = -1;  // internal: this process is worker `worker` of `jobs`
  bool report_only = false;
  std::vector<std::string> models;  // --model
};

// The predictor of each learned strategy from its model file (options.models).
void load_predictors(planning::EvalOptions& o) {
  std::map<std::string, planning::PredictorFactory> by_file;
  for (const auto& [strategy, file] : o.models) {
    if (!by_file.count(file)) by_file[file] = model_predictor(file);
    o.predictors[strategy] = by_file[file];
  }
}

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

// The local pool's claims folder (apps/worker_pool.h), beside runs/.
std::string claims_folder(const planning::EvalOptions& o) { return (std::filesystem::path(o.out_dir) / ".claims").string(); }

// Runs the jobs not done yet: in the local pool (`claims` set) each one this worker claims first,
// in list order; under mpirun (no claims) every jobs-th job from the rank.
int run_worker(const EvalArgs& a, const core::JobClaims* claims) {
  const auto jobs = planning::eval_jobs(a.options);
  const std::size_t first = claims ? 0 : static_cast<std::size_t>(a.worker);
  const std::size_t step = claims ? 1 : static_cast<std::size_t>(a.jobs);
  for (std::size_t j = first; j < jobs.size(); j += step) {
    if (core::interrupt_requested()) return 130;
    if (planning::job_done(a.options, jobs[j])) continue;
    if (claims && !claims->claim(planning::eval_job_name(a.options, jobs[j]))) continue;
    planning::run_eval_job(a.options, jobs[j]);
  }
  return core::interrupt_requested() ? 130 : 0;
}

// "N" or "LOW..HIGH" (validate_eval_options checks the range).
void parse_objects(const std::string& text, planning::EvalOptions& o) {
  int low = 0, high = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d..%d%c", &low, &high, &tail) == 2) {
    o.sample.objects = low;
    o.objects_high = high;
  } else if (std::sscanf(text.c_str(), "%d%c", &low, &tail) == 1) {
    o.sample.objects = low;
    o.objects_high = 0;
  } else {
    throw core::InputError({"", 0, 0, "--objects"}, core::expected_got("N or LOW..HIGH", "'" + text + "'"));
  }
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Writes OUT/plot_eval.py and runs it on the report. The figures are an addition to report.json:
// without python3 or matplotlib the report stands and one line says why there are no figures.
void make_plots(const std::string& out_dir) {
  const std::string script = (std::filesystem::path(out_dir) / "plot_eval.py").string();
  core::write_file_atomically(script, *embedded_app_file("plot_eval.py"));
  // Debian's python3 is the one scripts/setup.sh gives matplotlib; DVR_PYTHON names another.
  const char* chosen = std::getenv("DVR_PYTHON");
  const std::string python = chosen != nullptr && *chosen != '\0'                ? chosen
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                            : "python3";
  const std::string command = shell_quoted(python) + " " + shell_quoted(script) + " " + shell_quoted(out_dir) + " 1>&2";
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::cerr << "dvr eval: no figures (python3 with matplotlib failed, exit status "
              << (WIFEXITED(status) ? WEXITSTATUS(status) : status)
              << "; scripts/setup.sh installs python3-matplotlib); run " << command << " to retry\n";
  }
}

// report.json and summary.txt from the records under OUT/runs, then the figures.
void write_report(const EvalArgs& a) {
  const planning::EvalOptions& o = a.options;
  const auto records = planning::read_run_records(o.out_dir);
  core::write_file_atomically((std::filesystem::path(o.out_dir) / "report.json").string(), planning::report_json(records, o));
  const std::string summary = planning::summarize_runs(records);
  core::write_file_atomically((std::filesystem::path(o.out_dir) / "summary.txt").string(), summary);
  if (a.plots) make_plots(o.out_dir);
  std::cout << summary << "report: " << (std::filesystem::path(o.out_dir) / "report.json").string() << '\n';
}

// mpirun: every rank runs every size-th job (a fixed split: ranks may share no local file system);
// rank 0 writes the report once all are done.
int run_mpi(EvalArgs& a, const MpiWorld& world) {
  if (a.jobs != 1) throw core::InputError({"", 0, 0, "--jobs"}, "under mpirun the ranks are the workers: leave --jobs at 1 (use -np)");
  int code = 0;
  try {
    load_predictors(a.options);
    EvalArgs w = a;
    w.worker = world.rank();
    w.jobs = world.size();
    code = run_worker(w, nullptr);
  } catch (const std::exception& e) {
    std::cerr << "dvr eval (rank " << world.rank() << "): " << e.what() << '\n';
    world.abort(dynamic_cast<const core::InputError*>(&e) ? 2 : 1);
  }
  code = world.max_over_ranks(code);
  if (code != 0) {
    if (world.rank() == 0 && code == 130) std::cerr << "dvr eval: interrupted; run the same command again to continue\n";
    return code;
  }
  if (world.rank() == 0) write_report(a);
  return world.max_over_ranks(0);
}

int run(EvalArgs& a) {
  planning::EvalOptions& o = a.options;
  o.strategies = split(a.strategies);
  o.sample.shapes = split(a.shapes);
  parse_shard(a.shard, o);
  parse_objects(a.objects, o);
  planning::validate_eval_options(o);
  o.models = models_for(o.strategies, o.domain, a.models);
  if (a.worker >= 0) {
    tie_worker_to_parent();
    load_predictors(o);  // each worker process loads the models once
    const core::JobClaims claims(claims_folder(o));
    return run_worker(a, &claims);
  }
  planning::check_existing_scenes(o);
  std::filesystem::create_directories(std::filesystem::path(o.out_dir) / "runs");
  core::require_writable((std::filesystem::path(o.out_dir) / "report.json").string());
  const MpiWorld world("mpirun");
  if (world.active() && !a.report_only) return run_mpi(a, world);  // every rank loads the model there
  if (!a.report_only) load_predictors(o);  // a bad model file fails before any worker starts
  if (!a.report_only) {
    const auto jobs = planning::eval_jobs(o);
    const int code = run_worker_pool("eval", a.jobs, jobs.size(), claims_folder(o), [&] {
      std::size_t done = 0;
      for (const auto& j : jobs) done += planning::job_done(o, j) ? 1 : 0;
      return done;
    });
    if (code == 130) {
      std::cerr << "dvr eval: interrupted; run the same command again to continue\n";
      return 130;
    }
  }
  write_report(a);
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
  eval->add_option("--objects", a->objects, "objects per scene: N, or LOW..HIGH (scene i has LOW + i % (HIGH - LOW + 1))");
  eval->add_option("--shapes", a->shapes, "comma-separated shapes to sample (domain default when empty)");
  // Range-checked here: a negative value would otherwise read as "the domain's default".
  eval->add_option("--occupied", a->options.sample.occupied_fraction,
                   "pick_place: fraction of scenes with b2 on the goal, 0..1 (default 0.5)")
      ->check(fraction_check());
  eval->add_option("--handover", a->options.sample.handover_fraction,
                   "pick_place: fraction of scenes drawn under the handover rule, 0..1 (default 0)")
      ->check(fraction_check());
  eval->add_option("--config", a->options.config, "planner configuration")->check(CLI::ExistingFile);
  eval->add_option("--model", a->models,
                   "trained models (dvr train), repeated or comma-separated: each serves the strategies of its "
                   "variant (guided: feasibility, classifier: classifier, cost: cost); default the shipped ones")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  eval->add_option("-o,--output", a->options.out_dir, "report folder (runs/, scenes/, report.json, summary.txt)")->required();
  eval->add_option("--jobs", a->jobs, "worker processes")
      ->check(CLI::Range(1, 256))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  eval->add_option("--shard", a->shard, "i/K: run the scenes with index % K == i (several machines)");
  eval->add_flag("--report-only", a->report_only, "only rebuild report.json, summary.txt and the figures from runs/");
  eval->add_flag("!--no-plots", a->plots, "skip the figures (plots/*.png through python3 and matplotlib)");
  eval->add_option("--worker", a->worker, "internal")->group("");
  eval->callback([a, &context] { context.exit_code = run(*a); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_eval);
}  // namespace dvr::apps
