// learning::load_learning_config: model and training configurations (learning/configs/*.yaml).
#include "fuzz/fuzz_input.h"
#include "learning/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = dvr::fuzz::write_input(data, size, "learning.yaml");
  dvr::fuzz::run_parser([&] { dvr::learning::load_learning_config(path); });
  return 0;
}
