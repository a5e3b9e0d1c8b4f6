// The predictor of a trained model file for the learned search strategies, shared by the verbs
// that plan (dvr plan, dvr eval), and the choice of model per strategy.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "logic/interfaces.h"
#include "planning/planner.h"

namespace dvr::apps {

// Loads MODEL (learning::load_model: a one-line InputError for a missing, truncated or foreign
// file) and returns a factory that renders and encodes each scene's images with the model's image
// settings. An empty path gives an empty factory.
planning::PredictorFactory model_predictor(const std::string& path);

// The kind of model a search strategy uses (guided: feasibility, classifier: classifier, cost:
// cost), or nothing for a strategy without a predictor.
std::optional<logic::PredictionKind> strategy_model_kind(const std::string& strategy);

// A domain's shipped model of a kind, relative to the checkout: models/<domain>.dvrm for the
// feasibility network, models/<domain>_classifier.dvrm and models/<domain>_cost.dvrm for the
// others.
std::string shipped_model_name(const std::string& domain, logic::PredictionKind kind);
// That file where this build finds it (apps/shipped_data.h: the working directory, the checkout,
// an installed dvr's share/dvr), or "" when it has none.
std::string shipped_model(const std::string& domain, logic::PredictionKind kind);

// The model file of each strategy that uses one (strategies without a predictor are left out):
// the model of `given` (the --model files) whose variant serves the strategy, else the domain's
// shipped model of that kind. One-line core::InputErrors naming --model: a learned strategy with
// no model of its kind, two given models of one kind, a given model that no strategy uses.
std::map<std::string, std::string> models_for(const std::vector<std::string>& strategies, const std::string& domain,
                                              const std::vector<std::string>& given);
// The same for one strategy and at most one requested file ("" when it needs none).
std::string model_for(const std::string& strategy, const std::string& domain, const std::string& requested);

// Whether a search strategy asks a predictor (the learned strategies and the classifier).
bool strategy_needs_model(const std::string& strategy);

}  // namespace dvr::apps
