// The network predictor against the network's own libtorch forward pass: steps from stored states
// (in tree order, out of order, batched) give what running each whole sequence from scratch gives.
// Model files round trip and reject truncated, foreign and corrupt files. Needs libtorch.
#include "learning/predictor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/rng.h"
#include "domains/pick_place/problem.h"
#include "learning/model_file.h"
#include "tests/learning/synthetic.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

#define SKIP_WITHOUT_TORCH() \
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build"

const logic::Task& task() {
  static const logic::Task t = domains::pick_place::make_task({"b1", "b2"}, "b1");
  return t;
}

// Deterministic pseudo-random pixels per object-part key (images shared by actions with equal keys).
SceneImages random_images(const ImageSettings& settings, std::uint64_t seed) {
  auto render = [&](const logic::Task& t, logic::ActionId a) {
    const std::string key = object_part_key(t, a);
    core::Rng rng = core::Rng(seed).fork(std::hash<std::string>{}(key));
    std::vector<float> px(settings.floats_per_image());
    for (float& v : px) v = static_cast<float>(rng.uniform());
    return px;
  };
  core::Rng goal_rng(seed + 1);
  std::vector<float> goal(settings.floats_per_image());
  for (float& v : goal) v = static_cast<float>(goal_rng.uniform());
  return build_scene_images(task(), settings, render, goal);
}

double predict_from_scratch(const Network& net, const SceneImages& images, const std::vector<logic::ActionId>& seq) {
  SequenceSample s;
  s.images = &images;
  s.actions = seq;
  return net.predict({s}).at(0).back();
}

TEST(LearningSceneImages, ActionsSharingTheirObjectPartShareOneImage) {
  ImageSettings settings;
  settings.resolution = 8;
  int renders = 0;
  const SceneImages images = build_scene_images(
      task(), settings,
      [&](const logic::Task&, logic::ActionId) {
        ++renders;
        return std::vector<float>(settings.floats_per_image(), static_cast<float>(renders));
      },
      {});
  // Two boxes: grasp b1 / b2 (2 keys), place b1 / b2 on table / goal (4 keys) = 6 distinct images
  // for 2 x 2 x 4 + 2 x 2 x 2 = 24 actions.
  EXPECT_EQ(task().num_actions(), 24u);
  EXPECT_EQ(renders, 6);
  EXPECT_EQ(images.num_images(), 6u);
  const logic::ActionId a = task().find_action("(grasp left b1 m1)");
  const logic::ActionId b = task().find_action("(grasp right b1 m3)");
  const logic::ActionId c = task().find_action("(place left b1 goal)");
  EXPECT_EQ(images.image_of(a), images.image_of(b));
  EXPECT_NE(images.image_of(a), images.image_of(c));
  EXPECT_NE(images.operator_key(a), images.operator_key(b));
  EXPECT_EQ(images.operator_key(a), task().operator_key(a));
  EXPECT_NO_THROW(images.validate(&task(), false));
  EXPECT_THROW(images.validate(&task(), true), core::Error) << "no goal image";
}

class LearningPredictor : public ::testing::TestWithParam<Variant> {};

TEST_P(LearningPredictor, StepsFromStoredStatesEqualWholeSequencesFromScratch) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(task().num_operator_keys(), GetParam());
  auto net = std::make_shared<Network>(config, 42);
  const SceneImages images = random_images(config.image, 3);
  NetworkPredictor predictor(net, images);
  EXPECT_EQ(predictor.kind(), prediction_kind(GetParam()));
  const logic::PredictorState root = predictor.initial(task());
  // A small tree: every node's state is stored, children are stepped out of order.
  core::Rng rng(9);
  std::map<std::vector<logic::ActionId>, logic::PredictorState> states{{{}, root}};
  std::vector<std::vector<logic::ActionId>> frontier{{}};
  int checked = 0;
  double worst = 0;
  for (int i = 0; i < 60; ++i) {
    const auto parent = frontier[static_cast<std::size_t>(rng.integer(0, static_cast<long>(frontier.size()) - 1))];
    if (parent.size() >= 4) continue;
    auto child = parent;
    child.push_back(static_cast<logic::ActionId>(rng.integer(0, static_cast<long>(task().num_actions()) - 1)));
    const logic::Prediction p = predictor.step(task(), states.at(parent), child.back());
    const double want = predict_from_scratch(*net, images, child);
    worst = std::max(worst, std::fabs(p.value - want));
    EXPECT_NEAR(p.value, want, 1e-6) << "sequence of length " << child.size();
    states[child] = p.state;
    frontier.push_back(child);
    ++checked;
  }
  EXPECT_GT(checked, 30);
  RecordProperty("worst_difference", std::to_string(worst));
}

TEST_P(LearningPredictor, BatchedStepEqualsSingleSteps) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(task().num_operator_keys(), GetParam());
  auto net = std::make_shared<Network>(config, 7);
  NetworkPredictor predictor(net, random_images(config.image, 5));
  const logic::PredictorState root = predictor.initial(task());
  const logic::PredictorState parent = predictor.step(task(), root, 3).state;
  std::vector<logic::ActionId> all(task().num_actions());
  for (std::size_t a = 0; a < all.size(); ++a) all[a] = static_cast<logic::ActionId>(a);
  const std::vector<logic::Prediction> batch = predictor.step_batch(task(), parent, all);
  ASSERT_EQ(batch.size(), all.size());
  for (logic::ActionId a : all) {
    const logic::Prediction single = predictor.step(task(), parent, a);
    EXPECT_NEAR(batch[a].value, single.value, 1e-6) << task().action_name(a);
    // The children's states continue alike.
    EXPECT_NEAR(predictor.step(task(), batch[a].state, 5).value, predictor.step(task(), single.state, 5).value, 1e-6);
  }
  EXPECT_TRUE(predictor.step_batch(task(), parent, {}).empty());
}

INSTANTIATE_TEST_SUITE_P(Variants, LearningPredictor,
                         ::testing::Values(Variant::kFeasibility, Variant::kCost, Variant::kClassifier),
                         [](const auto& info) { return std::string(variant_name(info.param)); });

TEST(LearningNetwork, TheSameSeedGivesTheSameWeights) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(4);
  const auto a = Network(config, 11).parameters();
  const auto b = Network(config, 11).parameters();
  const auto c = Network(config, 12).parameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values, b[i].values) << a[i].name;
  EXPECT_NE(a[0].values, c[0].values);
}

TEST(LearningPredictorInputs, RejectsImagesOfAnotherTask) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(task().num_operator_keys());
  auto net = std::make_shared<Network>(config, 1);
  const logic::Task three = domains::pick_place::make_task({"b1", "b2", "b3"}, "b1");
  NetworkPredictor predictor(net, random_images(config.image, 1));
  EXPECT_THROW(predictor.initial(three), core::Error);
  ImageSettings other = config.image;
  other.resolution = 32;
  EXPECT_THROW(NetworkPredictor(net, random_images(other, 1)), core::Error);
}

std::string expect_model_error(const std::string& path, const std::string& fragment) {
  try {
    load_model(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
    return what;
  }
  return "";
}

TEST(LearningModelFile, RoundTripsWeightsConfigAndMetadata) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(task().num_operator_keys(), Variant::kCost);
  Network net(config, 21);
  const std::string path = dvr::testing::scratch_dir() + "/model.dvrm";
  save_model(path, net, {{"domain", "pick_place"}, {"epochs", "3"}});
  const Model loaded = load_model(path);
  EXPECT_TRUE(loaded.config == config);
  EXPECT_EQ(loaded.metadata.at("domain"), "pick_place");
  const SceneImages images = random_images(config.image, 2);
  SequenceSample s;
  s.images = &images;
  s.actions = {1, 7, 3};
  EXPECT_EQ(net.predict({s}), loaded.network->predict({s})) << "bitwise equal predictions";
  const auto info = nlohmann::json::parse(model_info_json(loaded, path));
  EXPECT_EQ(info["variant"], "cost");
  EXPECT_EQ(info["format_version"], kModelFormatVersion);
  EXPECT_EQ(info["image"]["resolution"], 16);
  EXPECT_EQ(info["config"]["encoder"]["conv_channels"], nlohmann::json::array({5, 10, 10}));
  EXPECT_EQ(info["parameters"].get<std::size_t>(), net.num_parameters());
  EXPECT_EQ(info["metadata"]["epochs"], "3");
}

TEST(LearningModelFile, TruncatedForeignCorruptAndCheckpointFilesAreRejected) {
  SKIP_WITHOUT_TORCH();
  const ModelConfig config = testing::small_model(4);
  Network net(config, 1);
  const std::string dir = dvr::testing::scratch_dir();
  const std::string good = dir + "/good.dvrm";
  save_model(good, net);
  const std::string bytes = core::read_file(good);

  core::write_file_atomically(dir + "/cut.dvrm", bytes.substr(0, bytes.size() - 100), true);
  expect_model_error(dir + "/cut.dvrm", "truncated");
  core::write_file_atomically(dir + "/tiny.dvrm", bytes.substr(0, 12), true);
  expect_model_error(dir + "/tiny.dvrm", "truncated");
  core::write_file_atomically(dir + "/foreign.dvrm", "PK\x03\x04 a zip archive perhaps", true);
  expect_model_error(dir + "/foreign.dvrm", "not a dvr model file");
  std::string flipped = bytes;
  flipped[bytes.size() - 40] = static_cast<char>(flipped[bytes.size() - 40] ^ 0x04);  // inside the weights
  core::write_file_atomically(dir + "/flipped.dvrm", flipped, true);
  expect_model_error(dir + "/flipped.dvrm", "checksum");
  expect_model_error(dir + "/absent.dvrm", "cannot open");

  Checkpoint k;
  k.config = config;
  k.parameters = net.parameters();
  k.optimizer_state = "x";
  write_checkpoint(dir + "/train.ckpt", k);
  expect_model_error(dir + "/train.ckpt", "a dvr checkpoint file");
  EXPECT_EQ(read_checkpoint(dir + "/train.ckpt").optimizer_state, "x");
  EXPECT_TRUE(read_checkpoint(dir + "/train.ckpt").best_parameters.empty());
  // The selected epoch's weights round-trip under their own names, apart from the current ones.
  Checkpoint with_best = k;
  Network best(config, 2);
  with_best.best_parameters = best.parameters();
  write_checkpoint(dir + "/best.ckpt", with_best);
  const Checkpoint back = read_checkpoint(dir + "/best.ckpt");
  ASSERT_EQ(back.parameters.size(), k.parameters.size());
  ASSERT_EQ(back.best_parameters.size(), with_best.best_parameters.size());
  for (std::size_t i = 0; i < back.parameters.size(); ++i) {
    EXPECT_EQ(back.parameters[i].name, k.parameters[i].name);
    EXPECT_EQ(back.parameters[i].values, k.parameters[i].values);
    EXPECT_EQ(back.best_parameters[i].name, with_best.best_parameters[i].name);
    EXPECT_EQ(back.best_parameters[i].values, with_best.best_parameters[i].values);
  }
  EXPECT_NE(back.best_parameters.front().values, back.parameters.front().values);

  // Weights of another shape (a wider GRU) under an otherwise valid header.
  ModelConfig wide = config;
  wide.hidden_size = 40;
  Network other(wide, 1);
  Checkpoint mixed = k;
  mixed.parameters = other.parameters();
  write_checkpoint(dir + "/mixed.ckpt", mixed);
  EXPECT_THROW(net.set_parameters(read_checkpoint(dir + "/mixed.ckpt").parameters, "mixed.ckpt"), core::InputError);
}

// Found while writing fuzz/fuzz_model_file (reproduced through the harness): a tensor shape whose element count times 4 bytes wraps
// around 64 bits passed the bounds check and the reader asked for 2^62 floats (std::length_error
// instead of the one-line error); a product that wraps to 0 was accepted with no weights. No
// libtorch needed.
TEST(LearningModelFile, TensorShapesBeyondThePayloadAreRejected) {
  const std::string dir = dvr::testing::scratch_dir();
  for (const std::vector<std::int64_t>& shape : {std::vector<std::int64_t>{std::int64_t{1} << 62},
                                                 std::vector<std::int64_t>{std::int64_t{1} << 62, 4},
                                                 std::vector<std::int64_t>{3, 2}}) {
    Checkpoint k;
    k.config = testing::small_model(4);
    k.parameters = {{"w", shape, {1, 2, 3, 4, 5}}};  // 5 floats of payload
    k.optimizer_state = "x";
    const std::string path = dir + "/wide.ckpt";
    write_checkpoint(path, k);
    try {
      read_checkpoint(path);
      ADD_FAILURE() << "shape of " << shape.size() << " dimensions was accepted";
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                path + ": tensor w out of bounds (expected a dvr checkpoint file, see docs/datasets.md)");
    }
  }
}

// Found by fuzzing (fuzz/fuzz_model_file, UBSan): a header whose payload size is a float beyond
// 64 bits reached an undefined float-to-integer cast inside the JSON library. Now a one-line
// error. No libtorch needed.
TEST(LearningModelFile, APayloadSizeThatIsNotAnIntegerIsAnInputError) {
  Checkpoint k;
  k.config = testing::small_model(4);
  k.parameters = {{"w", {2}, {1.5f, -2}}};
  k.optimizer_state = "x";
  const std::string dir = dvr::testing::scratch_dir();
  write_checkpoint(dir + "/good.ckpt", k);
  const std::string bytes = core::read_file(dir + "/good.ckpt");
  std::uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data() + 12, 8);  // little-endian, as the format says
  const std::string header = bytes.substr(20, header_size);
  const std::size_t key = header.find("\"payload_size\":");
  ASSERT_NE(key, std::string::npos);
  const std::size_t start = key + std::string("\"payload_size\":").size();
  const std::size_t end = header.find_first_of(",}", start);
  for (const std::string value : {"4.44444e+20", "8.0", "-8", "\"8\""}) {
    const std::string changed = header.substr(0, start) + value + header.substr(end);
    const std::uint64_t changed_size = changed.size();
    std::string out = bytes.substr(0, 12);
    out.append(reinterpret_cast<const char*>(&changed_size), 8);
    out += changed + bytes.substr(20 + header_size);
    const std::string path = dir + "/float_size.ckpt";
    core::write_file_atomically(path, out, true);
    try {
      read_checkpoint(path);
      ADD_FAILURE() << "payload_size " << value << " was accepted";
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                path + ": corrupt header (no payload size) (expected a dvr checkpoint file, see docs/datasets.md)");
    }
  }
}

// Found by fuzzing (fuzz/fuzz_model_file, UBSan): a tensor with a zero dimension was copied with
// memcpy from the null data() of its empty vector. Reads back empty; the undefined behaviour
// itself shows only in a sanitizer build (-DDVR_SANITIZE=ON, or the fuzz build).
TEST(LearningModelFile, EmptyTensorsReadBackEmpty) {
  Checkpoint k;
  k.config = testing::small_model(4);
  k.parameters = {{"empty", {0, 3}, {}}, {"w", {2}, {1.5f, -2}}};
  k.optimizer_state = "x";
  const std::string path = dvr::testing::scratch_dir() + "/empty_tensor.ckpt";
  write_checkpoint(path, k);
  const Checkpoint back = read_checkpoint(path);
  ASSERT_EQ(back.parameters.size(), 2u);
  EXPECT_EQ(back.parameters[0].shape, (std::vector<std::int64_t>{0, 3}));
  EXPECT_TRUE(back.parameters[0].values.empty());
  EXPECT_EQ(back.parameters[1].values, (std::vector<float>{1.5f, -2}));
}

}  // namespace
}  // namespace dvr::learning
