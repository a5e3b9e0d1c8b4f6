// `dvr train --data DATA.h5 --config learning/configs/pick_place.yaml -o MODEL [--resume]`:
// trains the feasibility network (learning/training.h) on a dataset from `dvr datagen`. The
// images of each dataset scene are rendered from its stored parameters by the scene's domain
// (planning::Domain::scene_from_parameters and scene_images), lazily and cached. Writes MODEL, a
// loss plot MODEL.loss.png, and checkpoints MODEL.ckpt while it runs (--resume continues).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "learning/training.h"
#include "planning/scene.h"

namespace dvr::apps {
namespace {

struct TrainArgs {
  learning::TrainRequest request;
};

// Renders dataset scenes of `domain` from their parameter vectors.
std::unique_ptr<learning::SceneImageSource> image_source(const std::string& domain_name) {
  std::shared_ptr<const planning::Domain> domain =
      planning::find_domain(domain_name, core::InputLocation{"", 0, 0, "domain"});
  return std::make_unique<learning::FunctionImageSource>(
      [domain](const learning::SceneRecord& record, const learning::ImageSettings& settings) {
        const std::vector<double> params(record.parameters.begin(), record.parameters.end());
        const std::string name = "scene_" + std::to_string(record.id);
        const planning::PlanningScene scene =
            planning::planning_scene_from_string(domain->scene_from_parameters(params, name), name + ".yaml", ".");
        const logic::Task task = domain->make_task(scene);
        return domain->scene_images(scene, task, settings);
      });
}

void add_train(CLI::App& root, CommandContext& context) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* train = root.add_subcommand("train", "train the feasibility network on a dataset");
  train->add_option("--data", a->request.data_path, "dataset (dvr datagen)")->required()->check(CLI::ExistingFile);
  train->add_option("--config", a->request.config_path, "model and training config (learning/configs/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  train->add_option("-o,--output", a->request.output_path, "model file")->required();
  train->add_flag("--resume", a->request.resume, "continue from MODEL.ckpt");
  train->add_option("--plot", a->request.plot_path, "loss plot PNG (default MODEL.loss.png)");
  train->callback([a, &context] {
    a->request.on_epoch = [](const learning::EpochMetrics& m) {
      std::printf("epoch %d: train loss %.4f, validation loss %.4f, accuracy %.3f, precision %.3f, recall %.3f, AUC %.3f (%.1f s)\n",
                  m.epoch, m.train_loss, m.validation_loss, m.validation.accuracy, m.validation.precision,
                  m.validation.recall, m.validation.auc, m.seconds);
      std::fflush(stdout);
    };
    const learning::TrainingResult r = learning::train_to_file(a->request, image_source);
    std::cout << (r.finished ? "model: " : "interrupted; resume with --resume: ") << a->request.output_path << " ("
              << r.train_scenes << " training / " << r.validation_scenes << " validation scenes, " << r.train_samples
              << " training sequences)\n";
    if (r.finished) {
      std::cout << "weights of epoch " << r.selected_epoch << " of " << r.history.size()
                << (r.stopped_early ? " (stopped early: training.patience)" : "") << "\n";
    }
    context.exit_code = r.finished ? 0 : 130;
  });
}

}  // namespace
DVR_REGISTER_COMMAND(add_train);
}  // namespace dvr::apps
