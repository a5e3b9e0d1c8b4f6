// The in-memory training set and its HDF5 file format (layout: docs/datasets.md). A dataset holds
// per scene an id, the scene parameter vector (floats; their meaning is the domain's, images are
// rendered from them when training) and the action sequences evaluated in that scene, each with a
// verdict per prefix. Torch-free; HDF5 appears only in dataset.cc.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "logic/interfaces.h"
#include "logic/task.h"

namespace dvr::learning {

constexpr int kDatasetFormatVersion = 1;

enum class Verdict : std::uint8_t { kUnknown = 0, kFeasible = 1, kInfeasible = 2 };
const char* verdict_name(Verdict verdict);  // "unknown", "feasible", "infeasible"

// The bound level that decided a verdict: logic::BoundLevel's value, or kNoLevel when undecided.
constexpr std::int8_t kNoLevel = -1;

struct EvaluatedSequence {
  std::vector<logic::ActionId> actions;
  // Per prefix k = 1..K (index k - 1): what is known about "a_1..a_k", the level that decided it,
  // and the seconds spent on that prefix's NLPs.
  std::vector<Verdict> verdicts;
  std::vector<std::int8_t> levels;
  std::vector<float> seconds;
  double path_cost = 0;  // objective of the path NLP (meaningful when path-feasible)

  std::size_t length() const { return actions.size(); }
  // F of the paper: 1 when the whole sequence is path-feasible; 0 when any prefix is infeasible
  // at any level (no completion through it can be feasible); unknown otherwise.
  Verdict feasibility() const;
};

struct SceneRecord {
  std::uint64_t id = 0;
  std::vector<float> parameters;
  std::vector<EvaluatedSequence> sequences;
};

struct Dataset {
  std::string domain;  // e.g. "pick_place"; merging requires equal domains
  // Free-form provenance (generator, seed, config), stored as string attributes.
  std::map<std::string, std::string> attributes;
  std::vector<SceneRecord> scenes;

  std::size_t num_sequences() const;
  std::size_t num_prefixes() const;
};

// Throws core::Error naming the scene and sequence when sizes disagree or a verdict / level is out
// of range, and when two scenes share an id.
void validate_dataset(const Dataset& dataset, const std::string& source = "dataset");

// Writes `dataset` as one HDF5 file, atomically (written to "<path>.tmp.<pid>", then renamed into
// place: a killed write leaves the old file or none). Throws core::InputError when the path cannot
// be written.
void write_dataset(const std::string& path, const Dataset& dataset);
// Reads a file written by write_dataset. A missing, truncated, foreign or corrupt file (HDF5
// checksums on metadata and data) throws a one-line core::InputError naming the file and what was
// expected.
Dataset read_dataset(const std::string& path);

// The union of datasets of one domain, scenes sorted by id. A scene id present in several inputs
// is kept once when the records are identical (a resumed shard) and rejected otherwise.
// `sources` name the inputs in errors. Throws core::InputError.
Dataset merge_datasets(const std::vector<Dataset>& inputs, const std::vector<std::string>& sources = {});
// `dvr datagen merge A.h5 B.h5 -o C.h5`: reads, merges and writes.
void merge_dataset_files(const std::vector<std::string>& inputs, const std::string& output);

// Data generation writes one small dataset file per finished chunk of scenes into a folder
// (chunk_<first id>_<last id>.h5, each written atomically), so a killed run loses at most the
// chunk in progress and a restart skips every scene of a finished chunk; finalize() merges the
// chunks into the output file. See docs/datasets.md ("Shards and resume").
class DatasetChunks {
 public:
  // Creates `directory` when missing. Throws core::InputError when it cannot be created or holds
  // a chunk of another domain.
  DatasetChunks(std::string directory, std::string domain);

  const std::string& directory() const { return directory_; }
  // Ids of the scenes in the finished chunks present now. A chunk file is read once: chunks are
  // renamed into place complete and never rewritten, so its ids are kept by path, size and
  // modification time (a progress poll then costs a folder listing, not a read of every chunk).
  std::vector<std::uint64_t> finished_scene_ids() const;
  // Writes the scenes (non-empty, ids not yet finished) as one chunk file; returns its path.
  std::string write_chunk(const std::vector<SceneRecord>& scenes,
                          const std::map<std::string, std::string>& attributes = {});
  // Paths of the finished chunk files, sorted.
  std::vector<std::string> chunk_files() const;
  // Merges every chunk into `output` (atomically).
  void finalize(const std::string& output) const;
  // Replaces all chunk files by one (chunk_<lowest id>_<highest id>.h5) holding every scene:
  // writes it atomically, then removes the others, so a kill at any point leaves every finished
  // scene in some chunk (at worst twice, identically, which merging accepts). Returns the number
  // of files removed (0 with fewer than two chunks).
  std::size_t compact() const;

 private:
  struct ChunkIds {
    std::uintmax_t size = 0;
    std::int64_t mtime = 0;
    std::vector<std::uint64_t> ids;
  };
  std::string directory_;
  std::string domain_;
  mutable std::map<std::string, ChunkIds> read_ids_;  // by chunk path
};

}  // namespace dvr::learning
