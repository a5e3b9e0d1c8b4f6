// Evaluation of search strategies on sampled scenes (`dvr eval`): every (scene, strategy) pair is
// one job whose record is written atomically to OUT/runs/<scene>.<strategy>.json, so a killed
// run resumes where it stopped and shards run on other machines merge by copying runs/; the
// sampled scenes are kept in OUT/scenes/ (reproducible from domain, seed and index alone).
// summarize_runs() turns the records into the comparison table (solved fraction, solution
// lengths, NLPs and time per length, speedups over a reference strategy).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "planning/planner.h"

namespace dvr::planning {

struct EvalJob {
  std::uint64_t index = 0;  // scene index within the seed
  std::string strategy;
};

struct EvalOptions {
  std::string domain = "pick_place";
  std::uint64_t seed = 1;
  std::uint64_t first = 0;  // scene indices first .. first + scenes - 1
  int scenes = 10;
  std::vector<std::string> strategies = {"multibound"};
  double time_budget = 60;  // seconds per (scene, strategy)
  SampleOptions sample;     // sample.objects: the fewest objects per scene
  int objects_high = 0;     // > sample.objects: scene `index` has sample.objects + index % (range size)
  std::string config;       // planner config file ("" = the domain's default)
  // The model file of each learned strategy (recorded in its runs) and its predictor; required
  // for the strategies that ask one.
  std::map<std::string, std::string> models;
  std::map<std::string, PredictorFactory> predictors;
  std::string out_dir;
  int shard = 0, shards = 1;  // this machine runs scene indices with (index - first) % shards == shard
};

// Throws core::InputError (naming the option) for values out of range or unknown names.
void validate_eval_options(const EvalOptions& options);
// Throws core::InputError naming the first scene file in `out_dir/scenes/` that differs from the
// scene these options sample (the folder was made with other sampling options).
void check_existing_scenes(const EvalOptions& options);
// Objects in scene `index` (the range sample.objects .. objects_high, cycled by index).
int scene_objects(const EvalOptions& options, std::uint64_t index);
// The jobs of this shard, scene-major.
std::vector<EvalJob> eval_jobs(const EvalOptions& options);
// "<scene>.<strategy>", e.g. s1000_000007.guided: the job's record stem (and its claim's name).
std::string eval_job_name(const EvalOptions& options, const EvalJob& job);
std::string run_record_path(const EvalOptions& options, const EvalJob& job);
bool job_done(const EvalOptions& options, const EvalJob& job);
// Samples the scene, plans it with the strategy and writes the record (none when interrupted).
void run_eval_job(const EvalOptions& options, const EvalJob& job);

struct RunRecord {
  std::string scene, strategy, status;
  std::uint64_t index = 0;
  bool solved = false;
  int length = 0;
  std::vector<std::string> sequence;
  long nlps[3] = {0, 0, 0};
  double nlp_seconds[3] = {0, 0, 0};
  double seconds = 0, cost = 0;
  std::map<std::string, std::string> tags;  // the sampled scene's tags (objects, shapes, ...)
};
// Every record under OUT/runs (a malformed record is an InputError naming the file).
std::vector<RunRecord> read_run_records(const std::string& out_dir);

// The comparison table as text, and report.json's content (records plus the summary).
std::string summarize_runs(const std::vector<RunRecord>& records, const std::string& reference = "multibound");
std::string report_json(const std::vector<RunRecord>& records, const EvalOptions& options);

// Median and quartiles (linear interpolation between order statistics), for the summaries.
struct Quartiles {
  double q1 = 0, median = 0, q3 = 0;
};
Quartiles quartiles(std::vector<double> values);

}  // namespace dvr::planning
