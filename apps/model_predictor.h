// The predictor of a trained model file for the learned search strategies, shared by the verbs
// that plan (dvr plan, dvr eval).
#pragma once

#include <string>

#include "planning/planner.h"

namespace dvr::apps {

// Loads MODEL (learning::load_model: a one-line InputError for a missing, truncated or foreign
// file) and returns a factory that renders and encodes each scene's images with the model's image
// settings. An empty path gives an empty factory.
planning::PredictorFactory model_predictor(const std::string& path);

// The domain's shipped model, models/<domain>.dvrm (apps/shipped_data.h: the working directory,
// the checkout, an installed dvr's share/dvr), or "" when this build has none.
std::string shipped_model(const std::string& domain);

// The model a learned strategy uses: `requested` when given, else the domain's shipped model.
// Throws a one-line core::InputError naming --model when the strategy needs one and none exists.
std::string model_for(const std::string& strategy, const std::string& domain, const std::string& requested);

// Whether a search strategy asks a predictor (the learned strategies and the classifier).
bool strategy_needs_model(const std::string& strategy);

}  // namespace dvr::apps
