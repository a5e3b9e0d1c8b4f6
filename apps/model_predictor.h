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

// Whether a search strategy asks a predictor (the learned strategies and the classifier).
bool strategy_needs_model(const std::string& strategy);

}  // namespace dvr::apps
