// The learned logic::Predictor: a trained Network bound to one scene's images. initial() encodes
// every distinct action image and the goal image once (libtorch, batched) and folds everything that
// depends only on the action (operator one-hot, image and goal encodings, the dense step layer and
// the GRU's input projection) into one precomputed vector per grounded action. A step is then only
// the GRU's recurrent half and the output head from the parent's hidden state, in plain Eigen
// (float), which is what keeps a step in the microseconds; step_batch shares the parent's
// recurrent projection among all children and runs the head as one matrix product.
// Predictor states are the GRU hidden vectors (std::vector<float>, shared and immutable).
#pragma once

#include <memory>
#include <vector>

#include "learning/model_file.h"
#include "learning/network.h"
#include "learning/scene_images.h"
#include "logic/interfaces.h"

namespace dvr::learning {

class NetworkPredictor : public logic::Predictor {
 public:
  // `images` must belong to the task later passed to initial() (same actions and operator keys;
  // checked there) and match the network's image settings. Throws core::Error otherwise, and
  // core::NotAvailableError without libtorch.
  NetworkPredictor(std::shared_ptr<const Network> network, SceneImages images);
  // The usual way: a model from load_model() (the file's network is shared, not copied).
  NetworkPredictor(const Model& model, SceneImages images) : NetworkPredictor(model.network, std::move(images)) {}
  ~NetworkPredictor() override;

  logic::PredictionKind kind() const override;
  // Encodes the scene on the first call (later calls return the same root state).
  logic::PredictorState initial(const logic::Task& task) override;
  logic::Prediction step(const logic::Task& task, const logic::PredictorState& parent, logic::ActionId action) override;
  std::vector<logic::Prediction> step_batch(const logic::Task& task, const logic::PredictorState& parent,
                                            const std::vector<logic::ActionId>& actions) override;

  // Wall seconds the encoding in initial() took (0 before it ran).
  double encoding_seconds() const;
  const SceneImages& images() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dvr::learning
