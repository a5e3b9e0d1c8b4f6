#include "apps/model_predictor.h"

#include <filesystem>
#include <memory>

#include "apps/shipped_data.h"
#include "core/error.h"

#include "learning/model_file.h"
#include "learning/predictor.h"
#include "logic/search.h"

namespace dvr::apps {

planning::PredictorFactory model_predictor(const std::string& path) {
  if (path.empty()) return {};
  auto model = std::make_shared<learning::Model>(learning::load_model(path));
  return [model](const planning::PlanningScene& s, const logic::Task& task) -> std::unique_ptr<logic::Predictor> {
    return std::make_unique<learning::NetworkPredictor>(*model, s.domain->scene_images(s, task, model->config.image));
  };
}

std::string shipped_model(const std::string& domain) {
  const std::string relative = "models/" + domain + ".dvrm";
  const std::string path = shipped_path(relative);
  return std::filesystem::exists(path) ? path : "";
}

std::string model_for(const std::string& strategy, const std::string& domain, const std::string& requested) {
  if (!requested.empty() || !strategy_needs_model(strategy)) return requested;
  const std::string shipped = shipped_model(domain);
  if (shipped.empty()) {
    throw core::InputError({"", 0, 0, "--model"}, "the " + strategy + " strategy needs --model MODEL (this build ships no models/" +
                                                      domain + ".dvrm)");
  }
  return shipped;
}

bool strategy_needs_model(const std::string& strategy) {
  logic::SearchOptions options;
  options.strategy = strategy;
  options.max_length = 1;  // any valid options: the answer is the strategy's alone
  return logic::make_search_strategy(options, {"", 0, 0, "--strategy"})->needs_predictor();
}

}  // namespace dvr::apps
