// learning::read_checkpoint and learning::load_model: dvr's model-file container (signature,
// version, JSON header, tensor and blob tables, checksum; docs/datasets.md, "Model files") and the
// model config inside it. The fuzz build has no libtorch: load_model parses the whole container
// and the config and then stops with core::NotAvailableError where it would build the network,
// so the weights never reach libtorch here (set_parameters, which does, is not fuzzed).
//
// The first byte chooses how the rest becomes the file: odd, verbatim; even, with its last 8
// bytes replaced by the correct checksum (FNV-1a 64 over everything before them), so that the
// fuzzer gets past the checksum to the header and tables.
#include <cstring>
#include <string>

#include "fuzz/fuzz_input.h"
#include "learning/model_file.h"

namespace {

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string file = dvr::fuzz::as_text(data + 1, size - 1);
  if (data[0] % 2 == 0 && file.size() >= 8) {
    const std::uint64_t sum = fnv1a64(file.substr(0, file.size() - 8));
    std::memcpy(&file[file.size() - 8], &sum, sizeof sum);
  }
  const std::string& path =
      dvr::fuzz::write_input(reinterpret_cast<const std::uint8_t*>(file.data()), file.size(), "model.dvrmodel");
  dvr::fuzz::run_parser([&] { dvr::learning::read_checkpoint(path); });
  dvr::fuzz::run_parser([&] { dvr::learning::load_model(path); });
  return 0;
}
