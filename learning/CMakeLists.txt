# Module learning: scene-image inputs, the CNN + GRU network (libtorch), the learned predictor,
# datasets (HDF5), training and model files. libtorch is included by network.cc alone and HDF5 by
# dataset.cc alone, so that rebuilding the rest stays fast; every header is free of both.
if(DVR_WITH_TORCH)
  set(DVR_LEARNING_NETWORK network.cc)
else()
  set(DVR_LEARNING_NETWORK network_stub.cc)
endif()

dvr_library(dvr_learning
  SOURCES
    scene_images.cc
    model_config.cc
    ${DVR_LEARNING_NETWORK}
    predictor.cc
    dataset.cc
    model_file.cc
    training.cc
    loss_plot.cc
  PUBLIC_DEPS dvr_logic dvr_geometry dvr_core
  PRIVATE_DEPS dvr_hdf5 nlohmann_json::nlohmann_json Eigen3::Eigen)
if(DVR_WITH_TORCH)
  target_link_libraries(dvr_learning PRIVATE torch)
endif()
