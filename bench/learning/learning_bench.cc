// The learned predictor's costs with the shipped pick-and-place network (64 x 64 images, conv
// 5 / 10 / 10, widths 100): encoding a scene's distinct action images and the goal image once,
// one recurrent step from a stored state, one batched step for the children of a node, and
// training throughput. Images are random (the cost does not depend on their content). Run:
//   build/bench/learning/dvr_learning_bench
// Without libtorch every benchmark reports "libtorch not available" and is skipped.
#include <benchmark/benchmark.h>

#include "core/rng.h"
#include "domains/pick_place/problem.h"
#include "learning/model_config.h"
#include "learning/network.h"
#include "learning/predictor.h"

#ifndef DVR_SOURCE_ROOT
#define DVR_SOURCE_ROOT "."
#endif

namespace {

using namespace dvr;

learning::LearningConfig shipped_config() {
  return learning::load_learning_config(std::string(DVR_SOURCE_ROOT) + "/learning/configs/pick_place.yaml");
}

logic::Task boxes_task(int boxes) {
  std::vector<std::string> names;
  for (int i = 1; i <= boxes; ++i) names.push_back("b" + std::to_string(i));
  return domains::pick_place::make_task(names, "b1");
}

learning::SceneImages random_images(const logic::Task& task, const learning::ImageSettings& settings, std::uint64_t seed) {
  core::Rng rng(seed);
  auto pixels = [&] {
    std::vector<float> px(settings.floats_per_image());
    for (float& v : px) v = rng.uniform() < 0.2 ? 1.0f : 0.0f;
    return px;
  };
  return learning::build_scene_images(
      task, settings, [&](const logic::Task&, logic::ActionId) { return pixels(); }, pixels());
}

bool skip_without_torch(benchmark::State& state) {
  if (learning::torch_available()) return false;
  state.SkipWithError("libtorch not available in this build");
  return true;
}

// initial(): all distinct action images (3 per box: grasp, place on table, place on goal) and the
// goal image through the encoders, then the per-action GRU input gates.
void BM_EncodeScene(benchmark::State& state) {
  if (skip_without_torch(state)) return;
  learning::set_torch_threads(static_cast<int>(state.range(1)));
  const learning::LearningConfig config = shipped_config();
  const logic::Task task = boxes_task(static_cast<int>(state.range(0)));
  auto net = std::make_shared<const learning::Network>(config.model, 1);
  const learning::SceneImages images = random_images(task, config.model.image, 2);
  for (auto _ : state) {
    learning::NetworkPredictor predictor(net, images);
    benchmark::DoNotOptimize(predictor.initial(task));
  }
  state.counters["distinct_images"] = static_cast<double>(images.num_images());
  state.counters["actions"] = static_cast<double>(task.num_actions());
  state.counters["threads"] = static_cast<double>(learning::torch_threads());
}
BENCHMARK(BM_EncodeScene)->Args({2, 1})->Args({13, 1})->Args({13, 2})->Unit(benchmark::kMillisecond);

// One step from a stored parent state (as the search does per child without batching).
void BM_PredictorStep(benchmark::State& state) {
  if (skip_without_torch(state)) return;
  learning::set_torch_threads(1);
  const learning::LearningConfig config = shipped_config();
  const logic::Task task = boxes_task(2);
  auto net = std::make_shared<const learning::Network>(config.model, 1);
  learning::NetworkPredictor predictor(net, random_images(task, config.model.image, 2));
  const logic::PredictorState parent = predictor.step(task, predictor.initial(task), 0).state;
  logic::ActionId a = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(predictor.step(task, parent, a));
    a = (a + 1) % static_cast<logic::ActionId>(task.num_actions());
  }
}
BENCHMARK(BM_PredictorStep)->Unit(benchmark::kMicrosecond);

// All children of one node in one call; per-child time in the counter.
void BM_PredictorStepBatch(benchmark::State& state) {
  if (skip_without_torch(state)) return;
  learning::set_torch_threads(1);
  const learning::LearningConfig config = shipped_config();
  const logic::Task task = boxes_task(2);
  auto net = std::make_shared<const learning::Network>(config.model, 1);
  learning::NetworkPredictor predictor(net, random_images(task, config.model.image, 2));
  const logic::PredictorState parent = predictor.step(task, predictor.initial(task), 0).state;
  std::vector<logic::ActionId> children;
  for (int i = 0; i < state.range(0); ++i) children.push_back(static_cast<logic::ActionId>(i % task.num_actions()));
  for (auto _ : state) benchmark::DoNotOptimize(predictor.step_batch(task, parent, children));
  state.counters["children"] = static_cast<double>(children.size());
  state.counters["us/child"] = benchmark::Counter(static_cast<double>(children.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PredictorStepBatch)->Arg(20)->Unit(benchmark::kMicrosecond);

// One Adam step on a batch of 48 sequences (32 + 16) of length `range(0)` from 8 scenes of 2 boxes:
// images, encoders, GRU, loss, backward, update.
void BM_TrainStep(benchmark::State& state) {
  if (skip_without_torch(state)) return;
  learning::set_torch_threads(static_cast<int>(state.range(1)));
  const learning::LearningConfig config = shipped_config();
  const logic::Task task = boxes_task(2);
  learning::Network net(config.model, 1);
  learning::Trainer trainer(net, config.training.learning_rate);
  std::vector<learning::SceneImages> scenes;
  for (int s = 0; s < 8; ++s) scenes.push_back(random_images(task, config.model.image, 10 + s));
  core::Rng rng(3);
  std::vector<learning::SequenceSample> batch;
  const int length = static_cast<int>(state.range(0));
  for (int i = 0; i < 48; ++i) {
    learning::SequenceSample s;
    s.images = &scenes[static_cast<std::size_t>(i % 8)];
    for (int k = 0; k < length; ++k) {
      s.actions.push_back(static_cast<logic::ActionId>(rng.integer(0, static_cast<long>(task.num_actions()) - 1)));
      s.targets.push_back(rng.bernoulli(0.3) ? 1.0f : 0.0f);
      s.weights.push_back(s.targets.back() > 0 ? 2.0f : 1.0f);
    }
    batch.push_back(std::move(s));
  }
  for (auto _ : state) benchmark::DoNotOptimize(trainer.step(batch));
  state.counters["sequences/s"] = benchmark::Counter(48.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["prefixes/s"] = benchmark::Counter(48.0 * length, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = static_cast<double>(learning::torch_threads());
}
BENCHMARK(BM_TrainStep)->Args({2, 1})->Args({4, 1})->Args({4, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
