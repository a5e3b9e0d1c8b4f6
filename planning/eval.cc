#include "planning/eval.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_number.h"

namespace dvr::planning {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {
core::InputLocation option(const std::string& name) { return core::InputLocation{"", 0, 0, name}; }
}  // namespace

void validate_eval_options(const EvalOptions& o) {
  find_domain(o.domain, option("--domain"));
  if (o.scenes < 1) throw core::InputError(option("--scenes"), core::expected_got("at least 1 scene", std::to_string(o.scenes)));
  if (o.strategies.empty()) throw core::InputError(option("--strategies"), "expected at least one strategy");
  std::set<std::string> seen;
  for (const std::string& s : o.strategies) {
    if (!logic::search_strategies().contains(s)) {
      throw core::InputError(option("--strategies"),
                             "unknown search strategy '" + s + "' (known: " + logic::search_strategies().joined_names() + ")");
    }
    if (!seen.insert(s).second) throw core::InputError(option("--strategies"), "strategy '" + s + "' listed twice");
  }
  if (!(o.time_budget >= 0) || !std::isfinite(o.time_budget)) {
    throw core::InputError(option("--time-budget"), "expected a finite number of seconds >= 0 (0: none)");
  }
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards) {
    throw core::InputError(option("--shard"), core::expected_got("i/K with 0 <= i < K", std::to_string(o.shard) + "/" + std::to_string(o.shards)));
  }
  if (o.out_dir.empty()) throw core::InputError(option("-o"), "expected an output folder");
  const int high = std::max(o.objects_high, o.sample.objects);
  if (o.sample.objects < 1 || high > 8 || (o.objects_high != 0 && o.objects_high < o.sample.objects)) {
    throw core::InputError(option("--objects"),
                           core::expected_got("N or LOW..HIGH with 1 <= LOW <= HIGH <= 8",
                                              std::to_string(o.sample.objects) + ".." + std::to_string(high)));
  }
  // The domain's sampler checks its own options (shapes, fractions) on the first scene, before
  // any worker starts.
  try {
    find_domain(o.domain, option("--domain"))->sample_scene(o.sample, o.seed, o.first, sampled_scene_name(o.seed, o.first));
  } catch (const core::InputError& e) {
    throw core::InputError(option(sample_option_flag(e.location().key)), e.message());
  }
}

namespace {
// Records of one report folder must come from one set of scenes.
core::InputError scene_mismatch(const EvalOptions& o, std::uint64_t index, const std::string& file) {
  return core::InputError(core::InputLocation{file, 0, 0, ""},
                          "differs from scene " + std::to_string(index) + " of seed " + std::to_string(o.seed) +
                              " with these sampling options: the report folder was made with other --objects, "
                              "--shapes, --occupied or --handover; use a new -o");
}
}  // namespace

void check_existing_scenes(const EvalOptions& o) {
  std::shared_ptr<const Domain> domain = find_domain(o.domain, option("--domain"));
  const fs::path scenes = fs::path(o.out_dir) / "scenes";
  for (int i = 0; i < o.scenes; ++i) {
    const std::uint64_t index = o.first + static_cast<std::uint64_t>(i);
    const std::string name = sampled_scene_name(o.seed, index);
    const fs::path file = scenes / (name + ".yaml");
    if (!fs::exists(file)) continue;
    SampleOptions sample = o.sample;
    sample.objects = scene_objects(o, index);
    if (core::read_file(file.string()) != domain->sample_scene(sample, o.seed, index, name).yaml) {
      throw scene_mismatch(o, index, file.string());
    }
  }
}

int scene_objects(const EvalOptions& o, std::uint64_t index) {
  const int low = o.sample.objects, high = std::max(o.objects_high, low);
  return low + static_cast<int>(index % static_cast<std::uint64_t>(high - low + 1));
}

std::vector<EvalJob> eval_jobs(const EvalOptions& o) {
  std::vector<EvalJob> jobs;
  for (int i = 0; i < o.scenes; ++i) {
    if (i % o.shards != o.shard) continue;
    for (const std::string& s : o.strategies) jobs.push_back({o.first + static_cast<std::uint64_t>(i), s});
  }
  return jobs;
}

std::string eval_job_name(const EvalOptions& o, const EvalJob& job) {
  return sampled_scene_name(o.seed, job.index) + "." + job.strategy;
}

std::string run_record_path(const EvalOptions& o, const EvalJob& job) {
  return (fs::path(o.out_dir) / "runs" / (eval_job_name(o, job) + ".json")).string();
}

bool job_done(const EvalOptions& o, const EvalJob& job) { return fs::exists(run_record_path(o, job)); }

void run_eval_job(const EvalOptions& o, const EvalJob& job) {
  std::shared_ptr<const Domain> domain = find_domain(o.domain, option("--domain"));
  const std::string name = sampled_scene_name(o.seed, job.index);
  const fs::path scenes = fs::path(o.out_dir) / "scenes";
  fs::create_directories(scenes);
  fs::create_directories(fs::path(o.out_dir) / "runs");
  const fs::path scene_file = scenes / (name + ".yaml");
  // Sampling is deterministic: a scene written by another job (or shard) is the same text.
  SampleOptions sample = o.sample;
  sample.objects = scene_objects(o, job.index);
  const SampledScene sampled = domain->sample_scene(sample, o.seed, job.index, name);
  const std::string& text = sampled.yaml;
  if (!fs::exists(scene_file)) {
    core::write_file_atomically(scene_file.string(), text);
  } else if (core::read_file(scene_file.string()) != text) {
    throw scene_mismatch(o, job.index, scene_file.string());
  }
  const PlanningScene scene = planning_scene_from_string(text, scene_file.string(), scenes.string());
  PlannerConfig config = o.config.empty() ? default_planner_config(*scene.domain) : load_planner_config(o.config);
  config.search.strategy = job.strategy;
  config.search.time_budget = o.time_budget;
  config.search.trace = false;
  const auto predictor = o.predictors.find(job.strategy);
  const PlanResult r = plan_scene(scene, config, predictor == o.predictors.end() ? PredictorFactory{} : predictor->second);
  if (r.status == "interrupted") return;  // not a result: the job runs again on resume
  ordered_json j = ordered_json::parse(plan_json(r));
  j["index"] = job.index;
  j["seed"] = o.seed;
  j["domain"] = o.domain;
  j["time_budget"] = o.time_budget;
  if (auto m = o.models.find(job.strategy); m != o.models.end()) j["model"] = m->second;
  ordered_json tags = ordered_json::object();
  for (const std::string& tag : sampled.tags) {
    const auto [key, value] = split_tag(tag);
    tags[key] = value;
  }
  j["tags"] = tags;
  core::write_file_atomically(run_record_path(o, job), j.dump(2) + "\n");
}

std::vector<RunRecord> read_run_records(const std::string& out_dir) {
  std::vector<RunRecord> out;
  const fs::path runs = fs::path(out_dir) / "runs";
  if (!fs::exists(runs)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(runs)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    try {
      const ordered_json j = ordered_json::parse(core::read_file(f.string()));
      RunRecord r;
      r.scene = j.at("scene").get<std::string>();
      r.strategy = j.at("strategy").get<std::string>();
      r.status = j.at("status").get<std::string>();
      r.index = core::json_integer<std::uint64_t>(j.at("index"));
      r.solved = j.at("solved").get<bool>();
      r.length = r.solved ? core::json_integer<int>(j.at("length")) : 0;
      r.sequence = j.at("sequence").get<std::vector<std::string>>();
      for (int l = 0; l < 3; ++l) {
        const char* level = core::bound_level_name(static_cast<core::BoundLevel>(l));
        r.nlps[l] = core::json_integer<long>(j.at("nlps").at(level));
        r.nlp_seconds[l] = j.at("nlp_seconds_per_level").at(level).get<double>();
      }
      r.seconds = j.at("seconds").get<double>();
      r.cost = r.solved ? j.at("cost").get<double>() : 0.0;
      if (j.contains("tags")) r.tags = j.at("tags").get<std::map<std::string, std::string>>();
      out.push_back(std::move(r));
    } catch (const nlohmann::json::exception& e) {
      throw core::InputError(core::InputLocation{f.string(), 0, 0, ""}, std::string("malformed run record: ") + e.what());
    }
  }
  return out;
}

Quartiles quartiles(std::vector<double> v) {
  Quartiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const double x = p * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(x));
    const std::size_t j = std::min(i + 1, v.size() - 1);
    return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
  };
  q.q1 = at(0.25);
  q.median = at(0.5);
  q.q3 = at(0.75);
  return q;
}

namespace {

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string quart_text(const std::vector<double>& v, int precision = 3) {
  if (v.empty()) return "-";
  const Quartiles q = quartiles(v);
  return fmt(q.median, precision) + " [" + fmt(q.q1, precision) + ", " + fmt(q.q3, precision) + "]";
}

// Per strategy: records by scene name.
std::map<std::string, std::map<std::string, const RunRecord*>> by_strategy(const std::vector<RunRecord>& records) {
  std::map<std::string, std::map<std::string, const RunRecord*>> m;
  for (const RunRecord& r : records) m[r.strategy][r.scene] = &r;
  return m;
}

}  // namespace

std::string summarize_runs(const std::vector<RunRecord>& records, const std::string& reference) {
  std::ostringstream out;
  const auto m = by_strategy(records);
  for (const auto& [strategy, runs] : m) {
    int solved = 0, budget = 0, infeasible = 0, gave_up = 0;
    std::map<int, std::vector<const RunRecord*>> per_length;
    for (const auto& kv : runs) {
      const RunRecord& r = *kv.second;
      if (r.solved) {
        ++solved;
        per_length[r.length].push_back(&r);
      } else if (r.status == "budget") {
        ++budget;
      } else if (r.status == "gave_up") {
        ++gave_up;
      } else {
        ++infeasible;
      }
    }
    const double n = static_cast<double>(runs.size());
    out << strategy << ": " << runs.size() << " scenes, solved " << solved << " (" << fmt(100.0 * solved / n) << " %), "
        << "no solution " << infeasible << ", time budget spent " << budget
        << (gave_up ? ", gave up (incomplete strategy) " + std::to_string(gave_up) : std::string()) << '\n';
    out << "  length | scenes | share of solved | NLPs pose | NLPs sequence | NLPs path | total time s   (median [q1, q3])\n";
    for (const auto& [length, rs] : per_length) {
      std::vector<double> pose, seq, path, time;
      for (const RunRecord* r : rs) {
        pose.push_back(static_cast<double>(r->nlps[0]));
        seq.push_back(static_cast<double>(r->nlps[1]));
        path.push_back(static_cast<double>(r->nlps[2]));
        time.push_back(r->seconds);
      }
      out << "  " << length << " | " << rs.size() << " | " << fmt(100.0 * static_cast<double>(rs.size()) / std::max(1, solved))
          << " % | " << quart_text(pose) << " | " << quart_text(seq) << " | " << quart_text(path) << " | "
          << quart_text(time) << '\n';
    }
    double level_seconds[3] = {0, 0, 0};
    long level_nlps[3] = {0, 0, 0};
    for (const auto& kv : runs) {
      for (int l = 0; l < 3; ++l) {
        level_seconds[l] += kv.second->nlp_seconds[l];
        level_nlps[l] += kv.second->nlps[l];
      }
    }
    out << "  mean time per NLP:";
    for (int l = 0; l < 3; ++l) {
      out << ' ' << core::bound_level_name(static_cast<core::BoundLevel>(l)) << ' '
          << (level_nlps[l] ? fmt(1e3 * level_seconds[l] / static_cast<double>(level_nlps[l])) + " ms" : "-");
    }
    out << '\n';
    // Generalisation: scenes of several sizes (eval --objects LOW..HIGH).
    std::map<int, std::vector<const RunRecord*>> per_objects;
    for (const auto& kv : runs) {
      const auto tag = kv.second->tags.find("objects");
      if (tag != kv.second->tags.end()) per_objects[std::atoi(tag->second.c_str())].push_back(kv.second);
    }
    if (per_objects.size() > 1) {
      out << "  objects | scenes | solved | path NLPs | total time s   (median [q1, q3] of the solved)\n";
      for (const auto& [objects, rs] : per_objects) {
        std::vector<double> path, time;
        for (const RunRecord* r : rs) {
          if (!r->solved) continue;
          path.push_back(static_cast<double>(r->nlps[2]));
          time.push_back(r->seconds);
        }
        out << "  " << objects << " | " << rs.size() << " | " << path.size() << " | " << quart_text(path) << " | "
            << quart_text(time) << '\n';
      }
    }
  }
  // Speedups over the reference on scenes where both found a plan of the same length.
  auto ref = m.find(reference);
  if (ref != m.end()) {
    for (const auto& [strategy, runs] : m) {
      if (strategy == reference) continue;
      std::map<int, std::vector<double>> speedup;
      for (const auto& [scene, r] : runs) {
        auto it = ref->second.find(scene);
        if (it == ref->second.end() || !r->solved || !it->second->solved || r->length != it->second->length) continue;
        speedup[r->length].push_back(it->second->seconds / std::max(r->seconds, 1e-9));
      }
      if (speedup.empty()) continue;
      out << "speedup of " << strategy << " over " << reference << " (scenes solved by both at the same length):\n";
      for (const auto& [length, v] : speedup) out << "  length " << length << ": " << v.size() << " scenes, median " << quart_text(v) << '\n';
    }
  }
  return out.str();
}

std::string report_json(const std::vector<RunRecord>& records, const EvalOptions& o) {
  ordered_json j;
  j["domain"] = o.domain;
  j["seed"] = o.seed;
  j["first"] = o.first;
  j["scenes"] = o.scenes;
  j["strategies"] = o.strategies;
  j["time_budget"] = o.time_budget;
  if (!o.models.empty()) j["models"] = o.models;
  if (o.objects_high > o.sample.objects) {
    j["objects"] = {o.sample.objects, o.objects_high};
  } else {
    j["objects"] = o.sample.objects;
  }
  if (!o.sample.shapes.empty()) j["shapes"] = o.sample.shapes;
  if (o.sample.occupied_fraction >= 0) j["occupied"] = o.sample.occupied_fraction;
  if (o.sample.handover_fraction >= 0) j["handover"] = o.sample.handover_fraction;
  ordered_json runs = ordered_json::array();
  for (const RunRecord& r : records) {
    runs.push_back({{"scene", r.scene},
                    {"index", r.index},
                    {"strategy", r.strategy},
                    {"solved", r.solved},
                    {"status", r.status},
                    {"length", r.solved ? ordered_json(r.length) : ordered_json(nullptr)},
                    {"sequence", r.sequence},
                    {"nlps", {{"pose", r.nlps[0]}, {"sequence", r.nlps[1]}, {"path", r.nlps[2]}}},
                    {"nlp_seconds", {{"pose", r.nlp_seconds[0]}, {"sequence", r.nlp_seconds[1]}, {"path", r.nlp_seconds[2]}}},
                    {"seconds", r.seconds},
                    {"cost", r.solved ? ordered_json(r.cost) : ordered_json(nullptr)},
                    {"tags", r.tags}});
  }
  j["runs"] = runs;
  j["summary"] = summarize_runs(records);
  return j.dump(2) + "\n";
}

}  // namespace dvr::planning
