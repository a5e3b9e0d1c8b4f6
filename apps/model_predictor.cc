#include "apps/model_predictor.h"

#include <filesystem>
#include <memory>

#include "apps/shipped_data.h"
#include "core/error.h"

#include "learning/model_config.h"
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

std::optional<logic::PredictionKind> strategy_model_kind(const std::string& strategy) {
  logic::SearchOptions options;
  options.strategy = strategy;
  options.max_length = 1;  // any valid options: the answer is the strategy's alone
  const auto s = logic::make_search_strategy(options, {"", 0, 0, "--strategy"});
  if (!s->needs_predictor()) return std::nullopt;
  return s->prediction_kind();
}

bool strategy_needs_model(const std::string& strategy) { return strategy_model_kind(strategy).has_value(); }

std::string shipped_model_name(const std::string& domain, logic::PredictionKind kind) {
  const std::string suffix = kind == logic::PredictionKind::kFeasibility ? "" : std::string("_") + logic::prediction_kind_name(kind);
  return "models/" + domain + suffix + ".dvrm";
}

std::string shipped_model(const std::string& domain, logic::PredictionKind kind) {
  const std::string path = shipped_path(shipped_model_name(domain, kind));
  return std::filesystem::exists(path) ? path : "";
}

std::map<std::string, std::string> models_for(const std::vector<std::string>& strategies, const std::string& domain,
                                              const std::vector<std::string>& given) {
  const core::InputLocation option{"", 0, 0, "--model"};
  std::map<logic::PredictionKind, std::string> by_kind;  // the given models
  for (const std::string& path : given) {
    const logic::PredictionKind kind = learning::prediction_kind(learning::load_model(path).config.variant);
    if (auto [it, fresh] = by_kind.emplace(kind, path); !fresh) {
      throw core::InputError(option, "two " + std::string(logic::prediction_kind_name(kind)) + " models given (" +
                                         it->second + ", " + path + "): one model per kind");
    }
  }
  std::map<std::string, std::string> out;
  std::map<logic::PredictionKind, bool> used;
  for (const std::string& strategy : strategies) {
    const auto kind = strategy_model_kind(strategy);
    if (!kind) continue;
    const std::string name = logic::prediction_kind_name(*kind);
    if (auto it = by_kind.find(*kind); it != by_kind.end()) {
      out[strategy] = it->second;
      used[*kind] = true;
      continue;
    }
    const std::string shipped = shipped_model(domain, *kind);
    if (shipped.empty()) {
      throw core::InputError(option, "the " + strategy + " strategy needs a " + name +
                                         " model (dvr train with model.variant: " + name + "): name it with --model " +
                                         "FILE; this build ships no " + shipped_model_name(domain, *kind));
    }
    out[strategy] = shipped;
  }
  for (const auto& [kind, path] : by_kind) {
    if (!used[kind]) {
      std::string asks;
      for (const std::string& s : logic::search_strategies().names()) {
        if (strategy_model_kind(s) == kind) asks += (asks.empty() ? "" : ", ") + s;
      }
      std::string listed;
      for (const std::string& s : strategies) listed += (listed.empty() ? "" : ",") + s;
      const std::string unused = strategies.size() == 1 ? "which the " + listed + " strategy does not use"
                                                        : "which none of the strategies " + listed + " uses";
      throw core::InputError(option, path + " is a " + logic::prediction_kind_name(kind) + " model, " + unused + " (a " +
                                         logic::prediction_kind_name(kind) + " model serves " + asks + ")");
    }
  }
  return out;
}

std::string model_for(const std::string& strategy, const std::string& domain, const std::string& requested) {
  const auto models = models_for({strategy}, domain, requested.empty() ? std::vector<std::string>{} : std::vector{requested});
  const auto it = models.find(strategy);
  return it == models.end() ? "" : it->second;
}

}  // namespace dvr::apps
