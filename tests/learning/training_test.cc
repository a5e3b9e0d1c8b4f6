// Training end to end on synthetic scenes: the network learns a rule that only the images reveal,
// a fixed seed gives the same model, an interrupted and resumed run gives the same model as an
// uninterrupted one, and train_to_file writes the model, the loss plot and no checkpoint.
// Needs libtorch (the training loop itself is torch-free, the network is not).
#include "learning/training.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "geometry/png.h"
#include "learning/model_file.h"
#include "tests/learning/synthetic.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

#define SKIP_WITHOUT_TORCH() \
  if (!torch_available()) GTEST_SKIP() << "libtorch not available in this build"

constexpr int kKeys = 2;
constexpr int kObjects = 4;

FunctionImageSource squares_source(int* renders = nullptr) {
  return FunctionImageSource([renders](const SceneRecord& scene, const ImageSettings& settings) {
    if (renders) ++*renders;
    return testing::render_squares(scene.parameters, settings, kKeys);
  });
}

LearningConfig quick_config(int epochs) {
  LearningConfig c;
  c.model = testing::small_model(kKeys);
  c.training.seed = 5;
  c.training.epochs = epochs;
  c.training.learning_rate = 3e-3;  // a small problem: larger steps than the paper's 5e-4
  c.training.validation_fraction = 0.25;
  c.training.threads = 1;
  return c;
}

bool same_weights(const Network& a, const Network& b) {
  const auto pa = a.parameters(), pb = b.parameters();
  if (pa.size() != pb.size()) return false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (pa[i].name != pb[i].name || pa[i].values != pb[i].values) return false;
  }
  return true;
}

EpochMetrics epoch_with(int epoch, double loss, double auc) {
  EpochMetrics m;
  m.epoch = epoch;
  m.validation_loss = loss;
  m.validation.auc = auc;
  return m;
}

// Hand-made histories: the first epoch with the best metric wins, NaN never does.
TEST(LearningModelSelection, PicksTheFirstBestEpochOfTheChosenMetric) {
  const double nan = std::nan("");
  const std::vector<EpochMetrics> h = {epoch_with(1, 3.0, 0.80), epoch_with(2, 1.0, 0.70), epoch_with(3, 2.0, 0.90),
                                       epoch_with(4, 1.0, 0.90), epoch_with(5, nan, nan)};
  EXPECT_EQ(selected_epoch(h, Selection::kLast, Variant::kFeasibility), 5);
  EXPECT_EQ(selected_epoch(h, Selection::kValidationLoss, Variant::kFeasibility), 2);
  EXPECT_EQ(selected_epoch(h, Selection::kValidationAuc, Variant::kFeasibility), 3);
  EXPECT_EQ(selected_epoch(h, Selection::kAuto, Variant::kFeasibility), 3);  // the AUC
  EXPECT_EQ(selected_epoch(h, Selection::kAuto, Variant::kClassifier), 3);
  EXPECT_EQ(selected_epoch(h, Selection::kAuto, Variant::kCost), 2);         // the loss
  EXPECT_EQ(selected_epoch({epoch_with(1, nan, nan), epoch_with(2, nan, nan)}, Selection::kAuto, Variant::kCost), 2);
  EXPECT_EQ(selected_epoch({}, Selection::kAuto, Variant::kCost), 0);
  // Patience: epochs since the selected one (AUC: epoch 3, last epoch 5).
  EXPECT_TRUE(patience_exhausted(h, Selection::kValidationAuc, Variant::kFeasibility, 2));
  EXPECT_FALSE(patience_exhausted(h, Selection::kValidationAuc, Variant::kFeasibility, 3));
  EXPECT_TRUE(patience_exhausted(h, Selection::kValidationLoss, Variant::kFeasibility, 3));
  EXPECT_FALSE(patience_exhausted(h, Selection::kValidationLoss, Variant::kFeasibility, 0));
  EXPECT_FALSE(patience_exhausted(h, Selection::kLast, Variant::kFeasibility, 1));
}

// A run keeps the selected epoch's weights: those of a run that stops at that epoch (training is
// deterministic, and epoch k's batches do not depend on the number of epochs). With patience
// it ends where the same history says it should.
TEST(LearningTraining, KeepsTheSelectedEpochsWeightsAndStopsWhenThePatienceRunsOut) {
  SKIP_WITHOUT_TORCH();
  const Dataset data = testing::left_half_dataset(12, kObjects, kKeys, 16, 6);
  FunctionImageSource source = squares_source();
  TrainingOptions options;
  options.progress = core::ProgressBar::Mode::kNever;
  LearningConfig config = quick_config(6);
  config.training.learning_rate = 2e-2;  // large steps: the validation loss goes up and down
  config.training.select = Selection::kValidationLoss;
  const TrainingResult full = train(data, source, config, options);
  ASSERT_TRUE(full.finished);
  ASSERT_EQ(full.history.size(), 6u);
  // The first epoch of the lowest validation loss among epochs 1 .. e.
  auto best_upto = [&](int e) {
    int b = 1;
    for (int k = 2; k <= e; ++k) {
      if (full.history[static_cast<std::size_t>(k - 1)].validation_loss <
          full.history[static_cast<std::size_t>(b - 1)].validation_loss) {
        b = k;
      }
    }
    return b;
  };
  const int best = best_upto(6);
  EXPECT_EQ(full.selected_epoch, best);
  EXPECT_FALSE(full.stopped_early);
  LearningConfig upto = config;
  upto.training.epochs = best;
  upto.training.select = Selection::kLast;
  const TrainingResult shorter = train(data, source, upto, options);
  EXPECT_TRUE(same_weights(*full.network, *shorter.network)) << "selected epoch " << best;
  if (best < 6) {
    LearningConfig last = config;
    last.training.select = Selection::kLast;
    EXPECT_FALSE(same_weights(*full.network, *train(data, source, last, options).network));
  }
  // Patience 1: the first epoch after which the loss did not improve ends the run.
  int stop = 6;
  for (int e = 2; e <= 6; ++e) {
    if (e - best_upto(e) >= 1) {
      stop = e;
      break;
    }
  }
  LearningConfig patient = config;
  patient.training.patience = 1;
  const TrainingResult early = train(data, source, patient, options);
  EXPECT_TRUE(early.finished);
  EXPECT_EQ(static_cast<int>(early.history.size()), stop);
  EXPECT_EQ(early.stopped_early, stop < 6);
  EXPECT_LT(stop, 6) << "the loss improved at every epoch: the early stop was not exercised";
}

TEST(LearningTraining, LearnsAFeasibilityRuleOnlyTheImagesReveal) {
  SKIP_WITHOUT_TORCH();
  const Dataset data = testing::left_half_dataset(60, kObjects, kKeys, 16, 3);
  int renders = 0;
  FunctionImageSource source = squares_source(&renders);
  const LearningConfig config = quick_config(25);
  TrainingOptions options;
  options.progress = core::ProgressBar::Mode::kNever;
  const TrainingResult r = train(data, source, config, options);
  ASSERT_TRUE(r.finished);
  ASSERT_EQ(r.history.size(), 25u);
  EXPECT_GE(r.validation_scenes, 8u);
  const EpochMetrics& last = r.history.back();
  // Distinct prefixes of the held-out scenes: one-action prefixes (feasible iff the object is
  // left) and two-action prefixes (iff both are).
  EXPECT_GT(last.validation.count, 100u);
  EXPECT_GE(last.validation.accuracy, 0.95) << "loss " << last.validation_loss;
  EXPECT_GT(last.validation.auc, 0.97);
  EXPECT_LT(last.train_loss, r.history.front().train_loss);
  EXPECT_EQ(renders, 60) << "each scene rendered once (cached)";
}

TEST(LearningTraining, AFixedSeedGivesTheSameModelAndAnotherSeedAnother) {
  SKIP_WITHOUT_TORCH();
  const Dataset data = testing::left_half_dataset(10, kObjects, kKeys, 16, 4);
  FunctionImageSource source = squares_source();
  TrainingOptions options;
  options.progress = core::ProgressBar::Mode::kNever;
  LearningConfig config = quick_config(2);
  const TrainingResult a = train(data, source, config, options);
  const TrainingResult b = train(data, source, config, options);
  EXPECT_TRUE(same_weights(*a.network, *b.network));
  EXPECT_EQ(a.history.back().train_loss, b.history.back().train_loss);
  config.training.seed = 6;
  const TrainingResult c = train(data, source, config, options);
  EXPECT_FALSE(same_weights(*a.network, *c.network));
}

TEST(LearningTraining, AnInterruptedAndResumedRunEqualsAnUninterruptedOne) {
  SKIP_WITHOUT_TORCH();
  const Dataset data = testing::left_half_dataset(10, kObjects, kKeys, 16, 8);
  FunctionImageSource source = squares_source();
  const LearningConfig config = quick_config(3);
  const std::string dir = dvr::testing::scratch_dir();
  TrainingOptions straight;
  straight.progress = core::ProgressBar::Mode::kNever;
  straight.checkpoint_path = dir + "/straight.ckpt";
  const TrainingResult whole = train(data, source, config, straight);
  ASSERT_TRUE(whole.finished);

  // Interrupted (as by SIGINT) after the first epoch: the checkpoint holds epoch 1.
  TrainingOptions first = straight;
  first.checkpoint_path = dir + "/resumed.ckpt";
  first.on_epoch = [](const EpochMetrics&) { core::request_interrupt(); };
  const TrainingResult part = train(data, source, config, first);
  core::clear_interrupt();
  EXPECT_FALSE(part.finished);
  EXPECT_EQ(part.history.size(), 1u);
  EXPECT_EQ(read_checkpoint(first.checkpoint_path).epochs_done, 1);

  TrainingOptions rest = first;
  rest.on_epoch = nullptr;
  rest.resume = true;
  const TrainingResult resumed = train(data, source, config, rest);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_TRUE(resumed.finished);
  ASSERT_EQ(resumed.history.size(), 3u);
  EXPECT_TRUE(same_weights(*whole.network, *resumed.network)) << "resume changed the model";
  EXPECT_GT(whole.selected_epoch, 0);
  EXPECT_EQ(whole.selected_epoch, resumed.selected_epoch);
  EXPECT_EQ(whole.history.back().validation_loss, resumed.history.back().validation_loss);

  // A checkpoint of other inputs is refused.
  LearningConfig other = config;
  other.training.seed = 99;
  EXPECT_THROW(train(data, source, other, rest), core::InputError);
}

TEST(LearningTraining, TrainToFileWritesTheModelAndThePlotAndRemovesTheCheckpoint) {
  SKIP_WITHOUT_TORCH();
  const std::string dir = dvr::testing::scratch_dir();
  Dataset data = testing::left_half_dataset(8, kObjects, kKeys, 16, 2);
  write_dataset(dir + "/data.h5", data);
  core::write_file_atomically(dir + "/config.yaml",
                              "model:\n  operator_keys: 2\n  image:\n    resolution: 16\n  encoder:\n    width: 16\n"
                              "  step_width: 16\n  hidden_size: 16\n  head_widths: [16]\n"
                              "training:\n  epochs: 2\n  learning_rate: 1.0e-3\n");
  TrainRequest request;
  request.data_path = dir + "/data.h5";
  request.config_path = dir + "/config.yaml";
  request.output_path = dir + "/model.dvrm";
  request.progress = core::ProgressBar::Mode::kNever;
  std::string asked_domain;
  const TrainingResult r = train_to_file(request, [&](const std::string& domain) {
    asked_domain = domain;
    return std::make_unique<FunctionImageSource>(squares_source());
  });
  EXPECT_EQ(asked_domain, "synthetic");
  EXPECT_TRUE(r.finished);
  const Model m = load_model(request.output_path);
  EXPECT_EQ(m.config.hidden_size, 16);
  EXPECT_EQ(m.metadata.at("domain"), "synthetic");
  EXPECT_EQ(history_from_json(m.metadata.at("history"), "model").size(), 2u);
  EXPECT_EQ(m.metadata.at("select"), "auto");
  EXPECT_EQ(m.metadata.at("selected_epoch"), std::to_string(r.selected_epoch));
  EXPECT_FALSE(std::filesystem::exists(request.output_path + ".ckpt"));
  int w = 0, h = 0;
  const auto pixels = geometry::decode_png_gray8(core::read_file(request.output_path + ".loss.png"), &w, &h);
  EXPECT_EQ(w, 1000);
  EXPECT_EQ(h, 760);
  std::size_t dark = 0;
  for (auto p : pixels) dark += p < 128;
  EXPECT_GT(dark, 2000u) << "axes, curves and text are drawn";
}

TEST(LearningTraining, RefusesADatasetWithoutTrainingSamples) {
  SKIP_WITHOUT_TORCH();
  Dataset data = testing::left_half_dataset(3, kObjects, kKeys, 16, 2);
  for (auto& s : data.scenes) {
    for (auto& q : s.sequences) {
      q.verdicts.assign(q.length(), Verdict::kUnknown);
      q.levels.assign(q.length(), kNoLevel);
    }
  }
  FunctionImageSource source = squares_source();
  TrainingOptions options;
  options.progress = core::ProgressBar::Mode::kNever;
  EXPECT_THROW(train(data, source, quick_config(1), options), core::InputError);
}

}  // namespace
}  // namespace dvr::learning
