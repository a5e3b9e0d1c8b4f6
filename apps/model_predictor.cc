#include "apps/model_predictor.h"

#include <memory>

#include "learning/model_file.h"
#include "learning/predictor.h"

namespace dvr::apps {

planning::PredictorFactory model_predictor(const std::string& path) {
  if (path.empty()) return {};
  auto model = std::make_shared<learning::Model>(learning::load_model(path));
  return [model](const planning::PlanningScene& s, const logic::Task& task) -> std::unique_ptr<logic::Predictor> {
    return std::make_unique<learning::NetworkPredictor>(*model, s.domain->scene_images(s, task, model->config.image));
  };
}

bool strategy_needs_model(const std::string& strategy) {
  return strategy == "guided" || strategy == "classifier" || strategy == "cost";
}

}  // namespace dvr::apps
