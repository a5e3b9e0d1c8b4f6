// `dvr datagen`: labelled data for the learned planner (planning/datagen.h). Scenes are sampled
// from (domain, seed, index) and each finished scene is written at once as its own chunk file in
// <output>.chunks/ (learning::DatasetChunks, atomic), so a run killed even with SIGKILL loses no
// finished scene and, started again with the same command, skips every finished scene; when all
// scenes of the run are done the chunks are merged into the output file. --jobs runs worker
// processes on one machine; --shard i/K splits the scene indices over machines, and
// `dvr datagen merge A.h5 B.h5 -o C.h5` joins their outputs. Under `mpirun -np P` (dvr built
// with MPI) rank r labels the scenes r, r + P, ... of the run into the shared chunk folder (one
// file system for all ranks), and rank 0 merges them once every rank is done: one output file.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <set>

#include "apps/command.h"
#include "apps/mpi_world.h"
#include "apps/worker_pool.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/job_claims.h"
#include "learning/dataset.h"
#include "learning/dataset_summary.h"
#include "planning/datagen.h"

namespace dvr::apps {
namespace {

struct DatagenArgs {
  std::string domain = "pick_place";
  int scenes = 10;
  std::uint64_t seed = 1;
  std::uint64_t start = 0;
  std::string output;
  std::string config;
  std::string shard = "0/1";
  std::string shapes;
  int objects = 2;
  int max_length = 6;
  double scene_budget = 600;
  int jobs = 1;
  int worker = -1;
  std::vector<std::string> merge_inputs;
  std::string merge_output;
};

core::InputError option_error(const std::string& option, const std::string& message) {
  return core::InputError(core::InputLocation{"", 0, 0, option}, message);
}

struct Plan {
  std::shared_ptr<const planning::Domain> domain;
  planning::SampleOptions sample;
  planning::PlannerConfig config;
  std::vector<std::uint64_t> ids;  // the scene indices of this shard
  std::string chunks;
};

Plan make_plan(const DatagenArgs& a) {
  Plan p;
  p.domain = planning::find_domain(a.domain, core::InputLocation{"", 0, 0, "--domain"});
  p.sample.objects = a.objects;
  for (std::size_t b = 0, e; b <= a.shapes.size(); b = e + 1) {
    e = a.shapes.find(',', b);
    if (e == std::string::npos) e = a.shapes.size();
    if (e > b) p.sample.shapes.push_back(a.shapes.substr(b, e - b));
  }
  p.config = a.config.empty() ? planning::default_planner_config(*p.domain) : planning::load_planner_config(a.config);
  int i = -1, k = -1;
  char tail = 0;
  if (std::sscanf(a.shard.c_str(), "%d/%d%c", &i, &k, &tail) != 2 || k < 1 || i < 0 || i >= k) {
    throw option_error("--shard", core::expected_got("i/K with 0 <= i < K", "'" + a.shard + "'"));
  }
  for (int s = 0; s < a.scenes; ++s) {
    if (s % k == i) p.ids.push_back(a.start + static_cast<std::uint64_t>(s));
  }
  if (a.output.empty()) throw option_error("-o", "expected an output file (DATA.h5)");
  p.chunks = a.output + ".chunks";
  try {
    p.domain->sample_parameters(p.sample, a.seed, 0);  // validates the sampling options
  } catch (const core::InputError& e) {
    throw option_error(e.location().key == "objects" ? "--objects" : e.location().key == "shapes" ? "--shapes" : e.location().key,
                       e.message());
  }
  return p;
}

std::size_t finished(const Plan& p, const learning::DatasetChunks& chunks) {
  const auto done = chunks.finished_scene_ids();
  const std::set<std::uint64_t> set(done.begin(), done.end());
  std::size_t n = 0;
  for (std::uint64_t id : p.ids) n += set.count(id);
  return n;
}

// The local pool's claims folder (apps/worker_pool.h), inside the chunk folder (chunk_files()
// lists only chunk_*.h5 files).
std::string claims_folder(const Plan& p) { return (std::filesystem::path(p.chunks) / ".claims").string(); }

// Labels the scenes of the plan that have no chunk yet: in the local pool (`claims` set) each one
// this worker claims first, in plan order; under mpirun (no claims) the scenes worker, worker +
// jobs, ... After each, `after_scene` (when set) reports progress.
int run_worker(const DatagenArgs& a, const Plan& p, const core::JobClaims* claims,
               const std::function<void()>& after_scene = {}) {
  learning::DatasetChunks chunks(p.chunks, a.domain);
  const auto done_ids = chunks.finished_scene_ids();
  const std::set<std::uint64_t> done(done_ids.begin(), done_ids.end());
  planning::LabelOptions label;
  label.max_length = a.max_length;
  label.time_budget = a.scene_budget;
  label.exhaustive = p.config.datagen_exhaustive;
  const std::size_t first = claims ? 0 : static_cast<std::size_t>(a.worker);
  const std::size_t step = claims ? 1 : static_cast<std::size_t>(a.jobs);
  for (std::size_t j = first; j < p.ids.size(); j += step) {
    if (core::interrupt_requested()) return 130;
    const std::uint64_t id = p.ids[j];
    if (done.count(id)) continue;
    if (claims && !claims->claim(std::to_string(id))) continue;
    const std::vector<double> params = p.domain->sample_parameters(p.sample, a.seed, id);
    const std::string name = planning::sampled_scene_name(a.seed, id);
    const planning::PlanningScene scene =
        planning::planning_scene_from_string(p.domain->scene_from_parameters(params, name), name + ".yaml", ".");
    planning::LabelStats stats;
    learning::SceneRecord record =
        planning::label_scene(scene, p.config, label, id, std::vector<float>(params.begin(), params.end()), &stats);
    if (core::interrupt_requested()) return 130;  // a partly labelled scene is not kept
    chunks.write_chunk({record}, {{"seed", std::to_string(a.seed)},
                                  {"shortest_" + std::to_string(id), std::to_string(stats.shortest)},
                                  {"budget_spent_" + std::to_string(id), stats.budget_spent ? "1" : "0"}});
    if (after_scene) after_scene();
  }
  return 0;
}

// Writes the merged output and prints its summary line.
void finish_output(const DatagenArgs& a, const learning::DatasetChunks& chunks) {
  chunks.finalize(a.output);
  const learning::Dataset data = learning::read_dataset(a.output);
  std::size_t feasible = 0;
  for (const auto& s : data.scenes) {
    for (const auto& q : s.sequences) feasible += q.feasibility() == learning::Verdict::kFeasible ? 1 : 0;
  }
  std::cout << "datagen: " << data.scenes.size() << " scenes, " << data.num_sequences() << " evaluated sequences ("
            << feasible << " path-feasible), " << data.num_prefixes() << " prefixes -> " << a.output << '\n';
}

// mpirun: every rank a worker of the run, rank 0 merges (see the file comment).
int run_mpi(const DatagenArgs& a, const Plan& p, const MpiWorld& world) {
  if (a.jobs != 1) throw option_error("--jobs", "under mpirun the ranks are the workers: leave --jobs at 1 (use -np)");
  if (world.rank() == 0) core::require_writable(a.output);
  int code = 0;
  try {
    learning::DatasetChunks chunks(p.chunks, a.domain);  // every rank: creates the folder when missing
    DatagenArgs w = a;
    w.worker = world.rank();
    w.jobs = world.size();
    const auto progress = [&] {
      std::cerr << "datagen (" << world.size() << " MPI ranks): " << finished(p, chunks) << " of " << p.ids.size()
                << " scenes finished\n";
    };
    code = run_worker(w, p, nullptr, world.rank() == 0 ? std::function<void()>(progress) : std::function<void()>());
  } catch (const std::exception& e) {
    std::cerr << "dvr datagen (rank " << world.rank() << "): " << e.what() << '\n';
    world.abort(dynamic_cast<const core::InputError*>(&e) ? 2 : 1);
  }
  code = world.max_over_ranks(code);
  if (code != 0) {
    if (world.rank() == 0 && code == 130) {
      std::cerr << "dvr datagen: interrupted; run the same command again to continue (finished scenes are kept in "
                << p.chunks << ")\n";
    }
    return code;
  }
  if (world.rank() == 0) finish_output(a, learning::DatasetChunks(p.chunks, a.domain));
  return world.max_over_ranks(0);  // the others wait for the merge
}

int run(const DatagenArgs& a) {
  const Plan p = make_plan(a);
  if (a.worker >= 0) {
    tie_worker_to_parent();
    const core::JobClaims claims(claims_folder(p));
    return run_worker(a, p, &claims);
  }
  const MpiWorld world("mpirun");
  if (world.active()) return run_mpi(a, p, world);
  core::require_writable(a.output);
  learning::DatasetChunks chunks(p.chunks, a.domain);
  const int code = run_worker_pool("datagen", a.jobs, p.ids.size(), claims_folder(p), [&] { return finished(p, chunks); });
  if (code == 130) {
    std::cerr << "dvr datagen: interrupted; run the same command again to continue (finished scenes are kept in "
              << p.chunks << ")\n";
    return 130;
  }
  finish_output(a, chunks);
  return 0;
}

void add_datagen(CLI::App& root, CommandContext& context) {
  auto a = std::make_shared<DatagenArgs>();
  CLI::App* gen = root.add_subcommand("datagen", "label sampled scenes for training (bfs with bounds)");
  gen->add_option("--domain", a->domain, "domain (pick_place)");
  gen->add_option("--scenes", a->scenes, "number of scenes")->check(CLI::Range(1, 100000000));
  gen->add_option("--seed", a->seed, "scene seed");
  gen->add_option("--start", a->start, "first scene index");
  gen->add_option("-o,--output", a->output, "dataset file (HDF5); chunks go to <output>.chunks/");
  gen->add_option("--config", a->config, "planner configuration (bounds)")->check(CLI::ExistingFile);
  gen->add_option("--shard", a->shard, "i/K: the scenes with index % K == i (several machines)");
  gen->add_option("--objects", a->objects, "objects per scene")->check(CLI::Range(1, 8));
  gen->add_option("--shapes", a->shapes, "comma-separated shapes (domain default when empty)");
  gen->add_option("--max-length", a->max_length, "longest sequence labelled")->check(CLI::Range(1, 12));
  gen->add_option("--scene-budget", a->scene_budget, "CPU seconds per scene (0: none)")->check(CLI::Range(0.0, 1e7));
  gen->add_option("--jobs", a->jobs, "worker processes")
      ->check(CLI::Range(1, 256))
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  gen->add_option("--worker", a->worker, "internal")->group("");
  CLI::App* merge = gen->add_subcommand("merge", "merge dataset files of one domain");
  CLI::App* compact = gen->add_subcommand("compact", "join the finished chunks of DATA.h5.chunks/ into one chunk file");
  CLI::App* stats = gen->add_subcommand("stats", "path-feasible fractions per length and NLP seconds of dataset files");
  gen->callback([a, merge, compact, stats, &context] {
    if (merge->parsed() || compact->parsed() || stats->parsed()) return;
    if (a->output.empty()) throw option_error("-o", "expected an output file (DATA.h5)");
    context.exit_code = run(*a);
  });
  compact->add_option("output", a->merge_output, "the run's dataset file DATA.h5 (its chunks are DATA.h5.chunks/)")
      ->required();
  compact->callback([a, &context] {
    const std::string dir = a->merge_output + ".chunks";
    if (!std::filesystem::is_directory(dir)) throw option_error("output", "no chunk folder " + dir);
    const learning::DatasetChunks chunks(dir, "");  // compact() checks that the chunks share one domain
    const std::size_t before = chunks.chunk_files().size();
    chunks.compact();
    std::cout << "compacted " << before << " chunk files into " << chunks.chunk_files().size() << ": " << dir << '\n';
    context.exit_code = 0;
  });
  stats->add_option("inputs", a->merge_inputs, "dataset files (or DATA.h5 whose chunks DATA.h5.chunks/ hold a run in progress)")
      ->required();
  stats->callback([a, &context] {
    std::vector<learning::Dataset> parts;
    std::vector<std::string> sources;
    for (const std::string& input : a->merge_inputs) {
      const std::string dir = input + ".chunks";
      if (std::filesystem::is_regular_file(input)) {
        parts.push_back(learning::read_dataset(input));
        sources.push_back(input);
      } else if (std::filesystem::is_directory(dir)) {
        for (const std::string& chunk : learning::DatasetChunks(dir, "").chunk_files()) {
          parts.push_back(learning::read_dataset(chunk));
          sources.push_back(chunk);
        }
      } else {
        throw option_error("inputs", "no dataset file " + input + " and no chunk folder " + dir);
      }
    }
    const learning::Dataset all = learning::merge_datasets(parts, sources);
    std::cout << "domain " << all.domain << '\n';
    learning::print_summary(std::cout, learning::summarize_dataset(all));
    context.exit_code = 0;
  });
  merge->add_option("inputs", a->merge_inputs, "dataset files")->required()->check(CLI::ExistingFile);
  merge->add_option("-o,--output", a->merge_output, "merged dataset file")->required();
  merge->callback([a, &context] {
    learning::merge_dataset_files(a->merge_inputs, a->merge_output);
    std::cout << "merged " << a->merge_inputs.size() << " files -> " << a->merge_output << '\n';
    context.exit_code = 0;
  });
}

}  // namespace
DVR_REGISTER_COMMAND(add_datagen);
}  // namespace dvr::apps
