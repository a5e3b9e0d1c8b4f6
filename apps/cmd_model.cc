// `dvr model info MODEL [--json]`: what a trained model file holds (variant, config, image
// settings, parameter count, training metadata). Without libtorch: one line, exit code 2.
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/command.h"
#include "learning/model_file.h"
#include "learning/network.h"

namespace dvr::apps {
namespace {

struct ModelInfoOptions {
  std::string path;
  bool json = false;
};

void run_model_info(const ModelInfoOptions& options, CommandContext& context) {
  if (!learning::torch_available()) {
    std::cerr << "dvr: error: dvr model info: " << learning::torch_unavailable_reason() << "\n";
    context.exit_code = 2;
    return;
  }
  const learning::Model model = learning::load_model(options.path);
  std::cout << (options.json ? learning::model_info_json(model, options.path) + "\n"
                             : learning::model_info_text(model, options.path));
  context.exit_code = 0;
}

void add_model_command(CLI::App& root, CommandContext& context) {
  CLI::App* cmd = root.add_subcommand("model", "Inspect trained model files");
  cmd->require_subcommand(1);
  auto options = std::make_shared<ModelInfoOptions>();
  CLI::App* info = cmd->add_subcommand("info", "Print a model file's variant, config, image settings and metadata");
  info->add_option("MODEL", options->path, "model file written by dvr train")->required();
  info->add_flag("--json", options->json, "print one JSON object instead of text");
  info->callback([options, &context] { run_model_info(*options, context); });
}

}  // namespace

DVR_REGISTER_COMMAND(add_model_command);

}  // namespace dvr::apps
