# Module learning: scene-image inputs, the CNN + GRU network, the learned predictor, datasets
# (HDF5), training and model files. Every header is free of libtorch and HDF5.
#
# libtorch lives in a plugin, libdvr_torch.so (torch_network.cc, the only file including it), that
# network.cc loads with dlopen when the first network is built: Debian's libtorch costs about 0.6 s
# of CPU at every process start (it loads ~290 libraries), which `dvr` verbs that never touch a
# network must not pay. HDF5 is included by dataset.cc alone.

# Plain types shared by dvr_learning and the plugin.
dvr_library(dvr_learning_types
  SOURCES
    scene_images.cc
    model_config.cc
  PUBLIC_DEPS dvr_logic dvr_core)

dvr_library(dvr_learning
  SOURCES
    network.cc
    predictor.cc
    dataset.cc
    dataset_summary.cc
    model_file.cc
    training.cc
    loss_plot.cc
  PUBLIC_DEPS dvr_learning_types dvr_logic dvr_geometry dvr_core
  PRIVATE_DEPS dvr_hdf5 nlohmann_json::nlohmann_json Eigen3::Eigen ${CMAKE_DL_LIBS})

if(DVR_WITH_TORCH)
  add_library(dvr_torch MODULE torch_network.cc)
  target_include_directories(dvr_torch PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(dvr_torch PRIVATE dvr_learning_types dvr_core torch)
  dvr_target_settings(dvr_torch)
  # Only dvr_torch_plugin_entry is exported; -Bsymbolic keeps the plugin's own copies of dvr_core
  # bound inside it whatever the host exports.
  set_target_properties(dvr_torch PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_options(dvr_torch PRIVATE -Wl,-Bsymbolic)
  # Installed next to the libraries (<prefix>/lib/dvr); an installed dvr binary finds it relative
  # to itself (DVR_TORCH_PLUGIN_FROM_BIN), other programs at the configured prefix or through
  # $DVR_TORCH_PLUGIN (learning/network.cc).
  install(TARGETS dvr_torch LIBRARY DESTINATION ${DVR_INSTALL_PLUGINDIR})
  file(RELATIVE_PATH DVR_TORCH_PLUGIN_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/dvr)
  target_compile_definitions(dvr_learning PRIVATE
    DVR_TORCH_PLUGIN_FILE="$<TARGET_FILE_NAME:dvr_torch>"
    DVR_TORCH_PLUGIN_BUILD_PATH="$<TARGET_FILE:dvr_torch>"
    DVR_TORCH_PLUGIN_FROM_BIN="${DVR_TORCH_PLUGIN_FROM_BIN}"
    DVR_TORCH_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/dvr")
  # Whatever links dvr_learning can build a network at run time: build the plugin with it.
  add_dependencies(dvr_learning dvr_torch)
endif()
