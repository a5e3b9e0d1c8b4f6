// Writes the seeds that are not shipped files (scripts/fuzz.sh seeds): PDDL problems from the
// domains' problem generators, small datasets and model files from dvr's own writers. Each file
// goes to OUT/<harness>/ in the form its harness reads (a leading mode byte for dataset and
// model_file, see their harnesses). Usage: dvr_fuzz_make_seeds OUT
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/atomic_file.h"
#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"
#include "learning/dataset.h"
#include "learning/model_file.h"

namespace {

namespace fs = std::filesystem;
using namespace dvr;

fs::path g_out;

void put(const std::string& harness, const std::string& name, const std::string& bytes) {
  const fs::path dir = g_out / harness;
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out << bytes;
}

learning::Dataset small_dataset(int scenes, int sequences, int length) {
  learning::Dataset d;
  d.domain = "pick_place";
  d.attributes = {{"generator", "make_seeds"}, {"seed", "1"}};
  for (int s = 0; s < scenes; ++s) {
    learning::SceneRecord scene;
    scene.id = static_cast<std::uint64_t>(10 + s);
    scene.parameters = {0.25f, -0.5f, static_cast<float>(s)};
    for (int q = 0; q < sequences; ++q) {
      learning::EvaluatedSequence seq;
      for (int k = 0; k < length; ++k) {
        seq.actions.push_back(static_cast<logic::ActionId>(k + q));
        seq.verdicts.push_back(static_cast<learning::Verdict>((k + q) % 3));
        seq.levels.push_back(static_cast<std::int8_t>((k % 4) - 1));
        seq.seconds.push_back(0.01f * static_cast<float>(k));
      }
      seq.path_cost = 1.5 * q;
      scene.sequences.push_back(seq);
    }
    d.scenes.push_back(scene);
  }
  return d;
}

learning::Checkpoint small_checkpoint() {
  learning::Checkpoint k;
  k.parameters = {{"conv.weight", {2, 3}, {1, 2, 3, 4, 5, 6}}, {"gru.bias", {2}, {0.5f, -0.5f}}};
  k.optimizer_state = "adam-state";
  k.epochs_done = 3;
  k.fingerprint = "0123456789abcdef";
  k.history_json = "[{\"epoch\":1,\"loss\":0.5}]";
  return k;
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

// A checkpoint container relabelled as a model file (save_model needs a libtorch network):
// "kind" becomes "model", the header size and the checksum follow.
std::string as_model_file(std::string bytes) {
  const std::string from = "\"kind\":\"checkpoint\"";
  const std::string to = "\"kind\":\"model\"";
  const std::size_t at = bytes.find(from);
  if (at == std::string::npos || bytes.size() < 28) return bytes;
  bytes.replace(at, from.size(), to);
  std::uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data() + 12, sizeof header_size);
  header_size -= from.size() - to.size();
  std::memcpy(&bytes[12], &header_size, sizeof header_size);
  const std::uint64_t sum = fnv1a64(bytes.substr(0, bytes.size() - 8));
  std::memcpy(&bytes[bytes.size() - 8], &sum, sizeof sum);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT\n", argv[0]);
    return 2;
  }
  g_out = argv[1];
  put("pddl_problem", "pick_place_1.pddl", domains::pick_place::problem_text({"b1"}, "b1"));
  put("pddl_problem", "pick_place_3.pddl", domains::pick_place::problem_text({"b1", "b2", "b3"}, "b2"));
  put("pddl_problem", "pushing_2.pddl", domains::pushing::problem_text({{"box", 4}, {"prism", 3}}, "prism"));
  put("pddl_problem", "pushing_1.pddl", domains::pushing::problem_text({{"pentagon", 5}}, "pentagon"));

  const fs::path tmp = g_out / "tmp";
  fs::create_directories(tmp);
  const int shapes[][3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 3}, {3, 1, 2}};
  for (const auto& s : shapes) {
    const std::string name = "dataset_" + std::to_string(s[0]) + "_" + std::to_string(s[1]) + "_" + std::to_string(s[2]);
    const std::string file = (tmp / (name + ".h5")).string();
    learning::write_dataset(file, small_dataset(s[0], s[1], s[2]));
    put("dataset", name + ".h5", std::string(1, '\0') + core::read_file(file));
  }
  // Described files (odd first byte): any bytes make a file; a few starts for the fuzzer.
  put("dataset", "described_a", std::string("\x01\xff\xff\xff\xff\x03\x01\x02\x03\x04\x05\x06\x07\x08", 14));
  put("dataset", "described_b", std::string(64, '\x01'));

  const std::string checkpoint = (tmp / "checkpoint.dvrmodel").string();
  learning::write_checkpoint(checkpoint, small_checkpoint());
  const std::string bytes = core::read_file(checkpoint);
  put("model_file", "checkpoint", std::string(1, '\0') + bytes);
  put("model_file", "model", std::string(1, '\0') + as_model_file(bytes));
  fs::remove_all(tmp);
  return 0;
}
