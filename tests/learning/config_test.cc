// Model / training configs: the shipped files parse and match their domains; bad keys and values
// name file, line and key. No libtorch needed.
#include "learning/model_config.h"

#include <gtest/gtest.h>

#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

core::InputError parse_error(const std::string& text) {
  try {
    parse_learning_config(core::ConfigNode::load_string(text, "m.yaml"));
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return core::InputError({}, "");
}

TEST(LearningConfig, ShippedConfigsMatchTheDomainsOperatorKeys) {
  const auto pp = load_learning_config(dvr::testing::source_dir() + "/learning/configs/pick_place.yaml");
  EXPECT_EQ(pp.model.num_operator_keys, domains::pick_place::make_task({"b1", "b2"}, "b1").num_operator_keys());
  EXPECT_EQ(pp.model.conv_channels, (std::vector<int>{5, 10, 10}));
  EXPECT_EQ(pp.model.image.resolution, 64);
  EXPECT_EQ(pp.model.feature_side(), 8);
  // The classifier baseline: the same network and training without the goal image.
  const auto cl = load_learning_config(dvr::testing::source_dir() + "/learning/configs/pick_place_classifier.yaml");
  EXPECT_EQ(cl.model.variant, Variant::kClassifier);
  EXPECT_FALSE(cl.model.uses_goal());
  ModelConfig same = cl.model;
  same.variant = pp.model.variant;
  EXPECT_EQ(model_config_yaml(same), model_config_yaml(pp.model));
  EXPECT_EQ(cl.training.learning_rate, pp.training.learning_rate);
  EXPECT_EQ(cl.training.batch_all, pp.training.batch_all);
  EXPECT_EQ(cl.training.seed, pp.training.seed);
  const auto push = load_learning_config(dvr::testing::source_dir() + "/learning/configs/pushing.yaml");
  EXPECT_EQ(push.model.num_operator_keys,
            domains::pushing::make_task({{"o1", 4}, {"o2", 3}}, "o1").num_operator_keys());
}

TEST(LearningConfig, ModelConfigRoundTripsThroughItsYaml) {
  ModelConfig c;
  c.variant = Variant::kCost;
  c.num_operator_keys = 7;
  c.image.resolution = 32;
  c.conv_channels = {4, 8};
  c.head_widths = {};
  c.cost_scale = 0.1;
  const ModelConfig back = parse_model_config(core::ConfigNode::load_string(model_config_yaml(c), "x"));
  EXPECT_TRUE(back == c);
}

TEST(LearningConfig, UnknownKeysAndBadValuesNameTheirKeyAndLine) {
  auto e = parse_error("model:\n  operator_keys: 3\n  hiden_size: 10\n");
  EXPECT_EQ(e.location().file, "m.yaml");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_NE(std::string(e.what()).find("hiden_size"), std::string::npos) << e.what();

  e = parse_error("model:\n  operator_keys: 3\n  encoder:\n    conv_channels: [5, 0, 10]\n");
  EXPECT_EQ(e.location().line, 4);
  EXPECT_NE(std::string(e.what()).find("conv_channels"), std::string::npos) << e.what();

  e = parse_error("model:\n  operator_keys: 3\n  variant: feasable\n");
  EXPECT_NE(std::string(e.what()).find("model.variant"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("feasibility, cost or classifier"), std::string::npos) << e.what();

  e = parse_error("model:\n  operator_keys: 3\ntraining:\n  batch_feasible: -1\n");
  EXPECT_EQ(e.location().line, 4);
  EXPECT_NE(std::string(e.what()).find("training.batch_feasible"), std::string::npos) << e.what();

  e = parse_error("model:\n  operator_keys: 3\ntraining:\n  learning_rate: fast\n");
  EXPECT_NE(std::string(e.what()).find("training.learning_rate"), std::string::npos) << e.what();

  e = parse_error("model:\n  variant: cost\n");
  EXPECT_NE(std::string(e.what()).find("operator_keys"), std::string::npos) << e.what();

  e = parse_error("model:\n  operator_keys: 3\ntraining:\n  epochs: 4\n  select: best\n");
  EXPECT_EQ(e.location().line, 5);
  EXPECT_NE(std::string(e.what()).find("training.select"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("auto, last, validation_loss or validation_auc"), std::string::npos) << e.what();
  e = parse_error("model:\n  operator_keys: 3\ntraining:\n  patience: -1\n");
  EXPECT_NE(std::string(e.what()).find("training.patience"), std::string::npos) << e.what();

  // Three poolings by 2 need at least 8 pixels.
  e = parse_error("model:\n  operator_keys: 3\n  image:\n    resolution: 4\n");
  EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace dvr::learning
