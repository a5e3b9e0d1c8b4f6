// HDF5 datasets: round trip, merge, chunks for resumable data generation, and one-line errors for
// truncated, foreign and corrupt files. No libtorch needed.
#include "learning/dataset.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "planning/domain.h"
#include "tests/testing/test_paths.h"

namespace dvr::learning {
namespace {

namespace fs = std::filesystem;

// Parameters hold a byte pattern that the corruption test can find in the file.
constexpr float kMarker[4] = {1234.5f, -2345.25f, 3456.125f, 4567.0625f};

Dataset sample_dataset() {
  Dataset d;
  d.domain = "pick_place";
  d.attributes = {{"generator", "test"}, {"seed", "7"}};
  for (std::uint64_t id : {3u, 11u, 5u}) {
    SceneRecord s;
    s.id = id;
    if (id == 3) s.parameters.assign(std::begin(kMarker), std::end(kMarker));
    if (id == 11) s.parameters = {0.5f, -1.0f};
    for (std::uint64_t q = 0; q < (id == 5 ? 0u : id % 4 + 1); ++q) {  // scene 5 without sequences
      EvaluatedSequence seq;
      for (std::uint32_t k = 0; k <= q; ++k) {
        seq.actions.push_back(static_cast<logic::ActionId>(id * 10 + k));
        seq.verdicts.push_back(k == q ? Verdict::kFeasible : Verdict::kUnknown);
        seq.levels.push_back(k == q ? 2 : kNoLevel);
        seq.seconds.push_back(0.25f * static_cast<float>(k + 1));
      }
      seq.path_cost = 1.5 * static_cast<double>(q);
      s.sequences.push_back(seq);
    }
    d.scenes.push_back(s);
  }
  return d;
}

void expect_equal(const Dataset& a, const Dataset& b) {
  EXPECT_EQ(a.domain, b.domain);
  EXPECT_EQ(a.attributes, b.attributes);
  ASSERT_EQ(a.scenes.size(), b.scenes.size());
  for (std::size_t i = 0; i < a.scenes.size(); ++i) {
    const SceneRecord &x = a.scenes[i], &y = b.scenes[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.parameters, y.parameters);
    ASSERT_EQ(x.sequences.size(), y.sequences.size()) << "scene " << x.id;
    for (std::size_t j = 0; j < x.sequences.size(); ++j) {
      EXPECT_EQ(x.sequences[j].actions, y.sequences[j].actions);
      EXPECT_EQ(x.sequences[j].verdicts, y.sequences[j].verdicts);
      EXPECT_EQ(x.sequences[j].levels, y.sequences[j].levels);
      EXPECT_EQ(x.sequences[j].seconds, y.sequences[j].seconds);
      EXPECT_EQ(x.sequences[j].path_cost, y.sequences[j].path_cost);
    }
  }
}

std::string expect_input_error(const std::string& path, const std::string& fragment) {
  try {
    read_dataset(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    return what;
  }
  return "";
}

TEST(LearningDataset, RoundTripsThroughHdf5AndLeavesNoTemporary) {
  const std::string dir = dvr::testing::scratch_dir();
  const std::string path = dir + "/data.h5";
  const Dataset d = sample_dataset();
  write_dataset(path, d);
  expect_equal(read_dataset(path), d);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1) << "only data.h5, no temporary";
  // Scenes 3 and 11 have 4 sequences each, of lengths 1..4; scene 5 has none.
  EXPECT_EQ(d.num_sequences(), 8u);
  EXPECT_EQ(d.num_prefixes(), 20u);
}

TEST(LearningDataset, RejectsInconsistentRecordsBeforeWriting) {
  Dataset d = sample_dataset();
  d.scenes[0].sequences[0].levels.push_back(1);
  EXPECT_THROW(write_dataset(dvr::testing::scratch_dir() + "/bad.h5", d), core::Error);
  Dataset twice = sample_dataset();
  twice.scenes[1].id = twice.scenes[0].id;
  EXPECT_THROW(write_dataset(dvr::testing::scratch_dir() + "/twice.h5", twice), core::Error);
}

TEST(LearningDataset, MergeKeepsIdenticalDuplicatesSortsByIdAndRejectsConflicts) {
  Dataset a = sample_dataset();
  Dataset b;
  b.domain = "pick_place";
  b.attributes = {{"generator", "test"}, {"seed", "8"}};
  b.scenes = {a.scenes[1]};  // scene 11 again, identical (a resumed shard)
  SceneRecord extra;
  extra.id = 1;
  extra.parameters = {9.0f};
  b.scenes.push_back(extra);
  const Dataset m = merge_datasets({a, b}, {"a.h5", "b.h5"});
  ASSERT_EQ(m.scenes.size(), 4u);
  EXPECT_EQ(m.scenes[0].id, 1u);
  EXPECT_EQ(m.scenes[1].id, 3u);
  EXPECT_EQ(m.scenes[2].id, 5u);
  EXPECT_EQ(m.scenes[3].id, 11u);
  EXPECT_EQ(m.attributes.count("seed"), 0u) << "conflicting provenance is dropped";
  EXPECT_EQ(m.attributes.at("generator"), "test");

  b.scenes[0].sequences[0].path_cost += 1;
  try {
    merge_datasets({a, b}, {"a.h5", "b.h5"});
    FAIL() << "conflicting scene accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene id 11"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b.h5"), std::string::npos) << e.what();
  }
  Dataset other = sample_dataset();
  other.domain = "pushing";
  other.scenes.clear();
  EXPECT_THROW(merge_datasets({a, other}), core::InputError);
}

TEST(LearningDataset, MergesFiles) {
  const std::string dir = dvr::testing::scratch_dir();
  Dataset a = sample_dataset(), b = sample_dataset();
  a.scenes.resize(2);
  b.scenes.erase(b.scenes.begin());  // 11 (shared) and 5
  write_dataset(dir + "/a.h5", a);
  write_dataset(dir + "/b.h5", b);
  merge_dataset_files({dir + "/a.h5", dir + "/b.h5"}, dir + "/c.h5");
  const Dataset c = read_dataset(dir + "/c.h5");
  ASSERT_EQ(c.scenes.size(), 3u);
  EXPECT_EQ(c.scenes[2].id, 11u);
  EXPECT_EQ(c.scenes[2].sequences.size(), sample_dataset().scenes[1].sequences.size());
}

TEST(LearningDataset, TruncatedForeignAndCorruptFilesGiveOneLineErrors) {
  const std::string dir = dvr::testing::scratch_dir();
  const std::string good = dir + "/good.h5";
  write_dataset(good, sample_dataset());
  const std::string bytes = core::read_file(good);

  const std::string truncated = dir + "/truncated.h5";
  core::write_file_atomically(truncated, bytes.substr(0, bytes.size() / 2), true);
  expect_input_error(truncated, "truncated or corrupt HDF5");

  const std::string foreign = dir + "/foreign.h5";
  core::write_file_atomically(foreign, "scenes: [1, 2, 3]\n");
  expect_input_error(foreign, "not an HDF5 file");

  expect_input_error(dir + "/missing.h5", "cannot open");

  // A flipped byte inside the scene parameters: caught by the Fletcher-32 checksum.
  std::string flipped = bytes;
  const auto at = flipped.find(std::string(reinterpret_cast<const char*>(kMarker), sizeof kMarker));
  ASSERT_NE(at, std::string::npos) << "parameter bytes not found in the file";
  flipped[at + 5] = static_cast<char>(flipped[at + 5] ^ 0x10);
  const std::string corrupt = dir + "/corrupt.h5";
  core::write_file_atomically(corrupt, flipped, true);
  expect_input_error(corrupt, "/scenes/parameters");

  // A flipped byte in the superblock (checksummed in the 1.8+ format).
  std::string header = bytes;
  header[13] = static_cast<char>(header[13] ^ 0x01);
  const std::string bad_header = dir + "/bad_header.h5";
  core::write_file_atomically(bad_header, header, true);
  expect_input_error(bad_header, "truncated or corrupt HDF5");
}

// Found while writing fuzz/fuzz_dataset (its described files with a huge unwritten extent): an
// array whose extent is far beyond the file (chunks never written, read as fill values) made the
// reader allocate the whole extent, 8 TiB here (std::bad_alloc instead of the one-line error).
TEST(LearningDataset, ArrayExtentBeyondTheFileIsRejectedBeforeAllocating) {
  const std::string path = dvr::testing::scratch_dir() + "/huge_extent.h5";
  write_dataset(path, sample_dataset());
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::DataSet seconds = file.openDataSet("/prefixes/seconds");
    const hsize_t extent = hsize_t{1} << 40;
    seconds.extend(&extent);
  }
  const auto size = std::filesystem::file_size(path);
  EXPECT_EQ(expect_input_error(path, "/prefixes/seconds"),
            path + ": /prefixes/seconds: 1099511627776 elements of 4 bytes do not fit in the file (" +
                std::to_string(size) + " bytes; expected a dvr dataset, see docs/datasets.md)");
}

TEST(LearningDatasetChunks, FinishedChunksSurviveAndFinalizeMergesThem) {
  const std::string dir = dvr::testing::scratch_dir() + "/out.h5.chunks";
  const Dataset d = sample_dataset();
  {
    DatasetChunks chunks(dir, "pick_place");
    EXPECT_TRUE(chunks.finished_scene_ids().empty());
    chunks.write_chunk({d.scenes[0], d.scenes[2]});  // ids 3 and 5
  }
  // A killed writer leaves a temporary: not a chunk.
  core::write_file_atomically(dir + "/chunk_x.h5.tmp.999", "partial");
  DatasetChunks again(dir, "pick_place");  // a restarted run
  EXPECT_EQ(again.finished_scene_ids(), (std::vector<std::uint64_t>{3, 5}));
  again.write_chunk({d.scenes[1]});
  EXPECT_EQ(again.chunk_files().size(), 2u);
  const std::string out = dvr::testing::scratch_dir() + "/out.h5";
  again.finalize(out);
  const Dataset merged = read_dataset(out);
  ASSERT_EQ(merged.scenes.size(), 3u);
  EXPECT_EQ(merged.scenes[0].id, 3u);
  EXPECT_EQ(merged.scenes[2].id, 11u);
  EXPECT_EQ(merged.domain, "pick_place");
  EXPECT_THROW(DatasetChunks(dir, "pushing").finished_scene_ids(), core::InputError);
}

// finished_scene_ids keeps what it read per chunk file; a file that changes or goes away must not
// leave its old ids behind.
TEST(LearningDatasetChunks, FinishedIdsFollowChunksThatAreReplacedOrRemoved) {
  const std::string dir = dvr::testing::scratch_dir() + "/ids.h5.chunks";
  const Dataset d = sample_dataset();  // scene ids 3, 11 and 5
  DatasetChunks chunks(dir, "pick_place");
  const std::string first = chunks.write_chunk({d.scenes[0]});
  const std::string second = chunks.write_chunk({d.scenes[1]});
  const std::uint64_t a = d.scenes[0].id, b = d.scenes[1].id, c = d.scenes[2].id;
  EXPECT_EQ(chunks.finished_scene_ids(), (std::vector<std::uint64_t>{a, b}));
  // The same path now holds another scene (and a different size): its ids are read again.
  Dataset other;
  other.domain = "pick_place";
  other.scenes = {d.scenes[2], d.scenes[0]};
  write_dataset(first, other);
  std::vector<std::uint64_t> expected{a, b, c};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(chunks.finished_scene_ids(), expected);
  std::filesystem::remove(second);
  expected = {a, c};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(chunks.finished_scene_ids(), expected);
  chunks.compact();  // one chunk: nothing to join
  EXPECT_EQ(chunks.finished_scene_ids(), expected);
}

// A compaction beside a running datagen (dvr datagen compact while workers poll the folder):
// chunks vanish between the poll's listing and its reads. Every poll must still see every
// finished scene (the compaction writes its superset before removing anything) and must not
// fail. (Before the poll scanned again, a vanished chunk made it throw "cannot open file" and the
// run's workers exit.)
TEST(LearningDatasetChunks, PollsDuringACompactionSeeEveryFinishedScene) {
  const std::string dir = dvr::testing::scratch_dir() + "/race.h5.chunks";
  const Dataset d = sample_dataset();
  DatasetChunks writer(dir, "pick_place");
  std::vector<std::uint64_t> written;
  std::uint64_t next = 100;
  for (int round = 0; round < 12; ++round) {
    for (int k = 0; k < 15; ++k) {
      SceneRecord scene = d.scenes[0];
      scene.id = next++;
      writer.write_chunk({scene});
      written.push_back(scene.id);
    }
    // The compaction runs in a child process, as `dvr datagen compact` would (HDF5 here is not
    // thread-safe, and the real race is between processes).
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        DatasetChunks(dir, "pick_place").compact();
      } catch (...) {
        _exit(1);
      }
      _exit(0);
    }
    DatasetChunks poller(dir, "pick_place");
    int polls = 0, status = 0;
    std::string failure;
    for (bool running = true; running && failure.empty(); ++polls) {
      running = waitpid(child, &status, WNOHANG) == 0;
      try {
        const std::vector<std::uint64_t> ids = poller.finished_scene_ids();
        if (ids != written) {
          failure = "poll " + std::to_string(polls) + " saw " + std::to_string(ids.size()) + " of " +
                    std::to_string(written.size()) + " scenes";
        }
      } catch (const core::Error& e) {
        failure = e.what();
      }
    }
    if (waitpid(child, &status, 0) == child) {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    ASSERT_TRUE(failure.empty()) << "round " << round << ": " << failure;
    EXPECT_EQ(writer.chunk_files().size(), 1u);
  }
}

// The committed training set is reproducible from its seed: the stored parameters of a committed
// chunk (made by an earlier build) equal what today's sampler draws for seed 1 with the default
// options. A sampler change that shifts the draws (e.g. a new option that consumes a random
// number even when unused) breaks this.
TEST(LearningDataset, CommittedPickPlaceScenesAreTodaysSamplerOfSeed1) {
  const std::string chunk = dvr::testing::source_dir() +
                            "/data/datasets/pick_place_2box_seed1.h5.chunks/"
                            "chunk_00000000000000000326_00000000000000000326.h5";
  const Dataset d = read_dataset(chunk);
  ASSERT_EQ(d.domain, "pick_place");
  ASSERT_EQ(d.scenes.size(), 1u);
  const SceneRecord& scene = d.scenes[0];
  EXPECT_EQ(scene.id, 326u);
  const auto domain = planning::find_domain("pick_place", core::InputLocation{});
  const std::vector<double> today = domain->sample_parameters(planning::SampleOptions{}, 1, scene.id);
  ASSERT_EQ(today.size(), scene.parameters.size());
  for (std::size_t i = 0; i < today.size(); ++i) {
    EXPECT_EQ(static_cast<float>(today[i]), scene.parameters[i]) << "parameter " << i;
  }
  // The next index is another scene (the comparison is not vacuous).
  const std::vector<double> other = domain->sample_parameters(planning::SampleOptions{}, 1, scene.id + 1);
  EXPECT_NE(static_cast<float>(other[0]), scene.parameters[0]);
}

}  // namespace
}  // namespace dvr::learning
