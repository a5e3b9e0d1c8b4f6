// HDF5 through its C++ API. Every dataset is chunked with the Fletcher-32 filter and the file uses
// the 1.8+ object format (checksummed superblock and object headers), so flipped bytes in data or
// metadata are detected on reading instead of silently training on garbage. Files are written to a
// temporary name and renamed into place. (Not H5Fget_file_image of an in-memory file: with the
// 1.8+ format, HDF5 1.10.8 writes a superblock whose checksum no longer matches into the image.)
#include "learning/dataset.h"

#include <H5Cpp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace dvr::learning {

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kUnknown: return "unknown";
    case Verdict::kFeasible: return "feasible";
    case Verdict::kInfeasible: return "infeasible";
  }
  return "?";
}

Verdict EvaluatedSequence::feasibility() const {
  for (Verdict v : verdicts) {
    if (v == Verdict::kInfeasible) return Verdict::kInfeasible;
  }
  if (!verdicts.empty() && verdicts.back() == Verdict::kFeasible && !levels.empty() &&
      levels.back() == static_cast<std::int8_t>(logic::BoundLevel::kPath)) {
    return Verdict::kFeasible;
  }
  return Verdict::kUnknown;
}

std::size_t Dataset::num_sequences() const {
  std::size_t n = 0;
  for (const auto& s : scenes) n += s.sequences.size();
  return n;
}

std::size_t Dataset::num_prefixes() const {
  std::size_t n = 0;
  for (const auto& s : scenes) {
    for (const auto& q : s.sequences) n += q.length();
  }
  return n;
}

void validate_dataset(const Dataset& dataset, const std::string& source) {
  std::set<std::uint64_t> ids;
  for (std::size_t i = 0; i < dataset.scenes.size(); ++i) {
    const SceneRecord& scene = dataset.scenes[i];
    if (!ids.insert(scene.id).second) {
      throw core::Error(source + ": scene id " + std::to_string(scene.id) + " appears twice");
    }
    for (std::size_t j = 0; j < scene.sequences.size(); ++j) {
      const EvaluatedSequence& q = scene.sequences[j];
      const std::string where = source + ": scene " + std::to_string(scene.id) + ", sequence " + std::to_string(j);
      if (q.actions.empty()) throw core::Error(where + ": empty action sequence");
      if (q.verdicts.size() != q.length() || q.levels.size() != q.length() || q.seconds.size() != q.length()) {
        throw core::Error(where + ": " + std::to_string(q.length()) + " actions but " +
                          std::to_string(q.verdicts.size()) + " verdicts, " + std::to_string(q.levels.size()) +
                          " levels, " + std::to_string(q.seconds.size()) + " times");
      }
      for (std::size_t k = 0; k < q.length(); ++k) {
        if (static_cast<int>(q.verdicts[k]) > 2) throw core::Error(where + ": verdict out of range");
        if (q.levels[k] < kNoLevel || q.levels[k] >= logic::kNumBoundLevels) {
          throw core::Error(where + ": bound level " + std::to_string(q.levels[k]) + " out of range");
        }
      }
    }
  }
}

namespace {

constexpr const char* kFormatName = "dvr-dataset";

// Flat arrays of the file (see docs/datasets.md).
struct FlatDataset {
  std::vector<std::uint64_t> scene_id, parameter_offset, sequence_offset, prefix_offset;
  std::vector<float> parameters;
  std::vector<double> path_cost;
  std::vector<std::uint32_t> action;
  std::vector<std::uint8_t> verdict;
  std::vector<std::int8_t> level;
  std::vector<float> seconds;
};

FlatDataset flatten(const Dataset& d) {
  FlatDataset f;
  f.parameter_offset.push_back(0);
  f.sequence_offset.push_back(0);
  f.prefix_offset.push_back(0);
  for (const SceneRecord& s : d.scenes) {
    f.scene_id.push_back(s.id);
    f.parameters.insert(f.parameters.end(), s.parameters.begin(), s.parameters.end());
    f.parameter_offset.push_back(f.parameters.size());
    for (const EvaluatedSequence& q : s.sequences) {
      f.path_cost.push_back(q.path_cost);
      for (std::size_t k = 0; k < q.length(); ++k) {
        f.action.push_back(q.actions[k]);
        f.verdict.push_back(static_cast<std::uint8_t>(q.verdicts[k]));
        f.level.push_back(q.levels[k]);
        f.seconds.push_back(q.seconds[k]);
      }
      f.prefix_offset.push_back(f.action.size());
    }
    f.sequence_offset.push_back(f.path_cost.size());
  }
  return f;
}

template <typename T>
const H5::PredType& file_type();
template <>
const H5::PredType& file_type<std::uint64_t>() { return H5::PredType::STD_U64LE; }
template <>
const H5::PredType& file_type<std::uint32_t>() { return H5::PredType::STD_U32LE; }
template <>
const H5::PredType& file_type<std::uint8_t>() { return H5::PredType::STD_U8LE; }
template <>
const H5::PredType& file_type<std::int8_t>() { return H5::PredType::STD_I8LE; }
template <>
const H5::PredType& file_type<float>() { return H5::PredType::IEEE_F32LE; }
template <>
const H5::PredType& file_type<double>() { return H5::PredType::IEEE_F64LE; }

template <typename T>
const H5::PredType& native_type();
template <>
const H5::PredType& native_type<std::uint64_t>() { return H5::PredType::NATIVE_UINT64; }
template <>
const H5::PredType& native_type<std::uint32_t>() { return H5::PredType::NATIVE_UINT32; }
template <>
const H5::PredType& native_type<std::uint8_t>() { return H5::PredType::NATIVE_UINT8; }
template <>
const H5::PredType& native_type<std::int8_t>() { return H5::PredType::NATIVE_INT8; }
template <>
const H5::PredType& native_type<float>() { return H5::PredType::NATIVE_FLOAT; }
template <>
const H5::PredType& native_type<double>() { return H5::PredType::NATIVE_DOUBLE; }

template <typename T>
void write_array(H5::Group& group, const char* name, const std::vector<T>& data) {
  const hsize_t n = data.size();
  const hsize_t max = H5S_UNLIMITED;
  H5::DataSpace space(1, &n, &max);
  H5::DSetCreatPropList plist;
  // Chunks of up to 64 Ki elements: the Fletcher-32 checksum is per chunk.
  const hsize_t chunk = std::clamp<hsize_t>(n, 1, 65536);
  plist.setChunk(1, &chunk);
  plist.setFletcher32();
  H5::DataSet ds = group.createDataSet(name, file_type<T>(), space, plist);
  if (n > 0) ds.write(data.data(), native_type<T>());
}

void write_string_attribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  H5::Attribute attr = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, value);
}

void write_int_attribute(H5::H5Object& object, const std::string& name, int value) {
  H5::Attribute attr = object.createAttribute(name, H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR));
  attr.write(H5::PredType::NATIVE_INT, &value);
}

// Writes the file at `name` (a temporary: write_dataset renames it into place).
void write_hdf5(const std::string& name, const Dataset& dataset) {
  const FlatDataset f = flatten(dataset);
  H5::FileAccPropList fapl;
  fapl.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  H5::H5File file(name, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
  write_string_attribute(file, "format", kFormatName);
  write_int_attribute(file, "format_version", kDatasetFormatVersion);
  write_string_attribute(file, "domain", dataset.domain);
  H5::Group attributes = file.createGroup("attributes");
  for (const auto& kv : dataset.attributes) write_string_attribute(attributes, kv.first, kv.second);
  H5::Group scenes = file.createGroup("scenes");
  write_array(scenes, "id", f.scene_id);
  write_array(scenes, "parameter_offset", f.parameter_offset);
  write_array(scenes, "parameters", f.parameters);
  write_array(scenes, "sequence_offset", f.sequence_offset);
  H5::Group sequences = file.createGroup("sequences");
  write_array(sequences, "prefix_offset", f.prefix_offset);
  write_array(sequences, "path_cost", f.path_cost);
  H5::Group prefixes = file.createGroup("prefixes");
  write_array(prefixes, "action", f.action);
  write_array(prefixes, "verdict", f.verdict);
  write_array(prefixes, "level", f.level);
  write_array(prefixes, "seconds", f.seconds);
  file.close();
}

struct Reader {
  const std::string& path;
  std::uintmax_t file_size;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw core::InputError({path, 0, 0, key}, message);
  }

  template <typename T>
  std::vector<T> array(H5::H5File& file, const std::string& name) const {
    if (!file.nameExists(name)) fail(name, "missing array (expected a dvr dataset, see docs/datasets.md)");
    H5::DataSet ds = file.openDataSet(name);
    H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != 1) fail(name, "expected a one-dimensional array");
    hsize_t n = 0;
    space.getSimpleExtentDims(&n);
    const H5T_class_t cls = ds.getTypeClass();
    const bool want_float = std::is_floating_point<T>::value;
    if ((want_float && cls != H5T_FLOAT) || (!want_float && cls != H5T_INTEGER)) {
      fail(name, std::string("expected ") + (want_float ? "a floating-point" : "an integer") + " array");
    }
    // dvr writes every element (no compression), so an array cannot hold more elements than the
    // file has bytes for; a larger extent (chunks never written read as fill values in HDF5) is a
    // corrupt file, not a reason to allocate terabytes.
    const std::size_t element_size = std::max<std::size_t>(ds.getDataType().getSize(), 1);
    if (n > file_size / element_size) {
      fail(name, std::to_string(n) + " elements of " + std::to_string(element_size) + " bytes do not fit in the file (" +
                     std::to_string(file_size) + " bytes; expected a dvr dataset, see docs/datasets.md)");
    }
    std::vector<T> out(n);
    try {
      if (n > 0) ds.read(out.data(), native_type<T>());
    } catch (const H5::Exception&) {
      fail(name, "cannot read the data (checksum mismatch: the file is corrupt)");
    }
    return out;
  }

  // offsets: size count + 1, starting at 0, non-decreasing, ending at `total`.
  void check_offsets(const std::vector<std::uint64_t>& offsets, std::size_t count, std::size_t total,
                     const std::string& name) const {
    if (offsets.size() != count + 1) {
      fail(name, core::expected_got(std::to_string(count + 1) + " offsets", std::to_string(offsets.size())));
    }
    if (offsets.front() != 0) fail(name, "expected the first offset to be 0");
    for (std::size_t i = 1; i < offsets.size(); ++i) {
      if (offsets[i] < offsets[i - 1]) fail(name, "offsets decrease at index " + std::to_string(i));
    }
    if (offsets.back() != total) {
      fail(name, core::expected_got("the last offset " + std::to_string(total), std::to_string(offsets.back())));
    }
  }

  std::string string_attribute(H5::H5Object& object, const std::string& name, const std::string& key) const {
    if (!object.attrExists(name)) fail(key, "missing attribute (expected a dvr dataset, see docs/datasets.md)");
    H5::Attribute attr = object.openAttribute(name);
    if (attr.getTypeClass() != H5T_STRING) fail(key, "expected a string attribute");
    std::string value;
    attr.read(attr.getStrType(), value);
    return value;
  }
};

bool has_hdf5_signature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in.gcount() == 8 && std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0;
}

}  // namespace

void write_dataset(const std::string& path, const Dataset& dataset) {
  validate_dataset(dataset, path);
  core::require_writable(path);  // a missing folder is the user's input error, before any work
  H5::Exception::dontPrint();
  // HDF5 writes to a path, not a stream: the temporary follows core::AtomicFile's naming and is
  // renamed over the target only when the file is complete and closed.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    write_hdf5(tmp, dataset);
  } catch (const H5::Exception& e) {
    std::remove(tmp.c_str());
    throw core::Error(path + ": HDF5 write failed (" + e.getFuncName() + ": " + e.getDetailMsg() + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw core::Error(path + ": cannot rename the temporary file into place (" + reason + ")");
  }
}

Dataset read_dataset(const std::string& path) {
  H5::Exception::dontPrint();  // HDF5 would print its error stack to stderr; we throw one line
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw core::InputError({path, 0, 0, ""}, "cannot open file");
  }
  if (!has_hdf5_signature(path)) {
    throw core::InputError({path, 0, 0, ""}, "not an HDF5 file (expected a dvr dataset, see docs/datasets.md)");
  }
  std::error_code size_error;
  const std::uintmax_t file_size = std::filesystem::file_size(path, size_error);
  if (size_error) throw core::InputError({path, 0, 0, ""}, "cannot open file (" + size_error.message() + ")");
  const Reader r{path, file_size};
  Dataset d;
  try {
    H5::H5File file(path, H5F_ACC_RDONLY);
    const std::string format = r.string_attribute(file, "format", "format");
    if (format != kFormatName) r.fail("format", core::expected_got(std::string("'") + kFormatName + "'", "'" + format + "'"));
    if (!file.attrExists("format_version")) r.fail("format_version", "missing attribute");
    {
      H5::Attribute attr = file.openAttribute("format_version");
      if (attr.getTypeClass() != H5T_INTEGER) r.fail("format_version", "expected an integer attribute");
      int version = 0;
      attr.read(H5::PredType::NATIVE_INT, &version);
      if (version != kDatasetFormatVersion) {
        r.fail("format_version", core::expected_got(std::to_string(kDatasetFormatVersion) + " (this build reads only it)",
                                                    std::to_string(version)));
      }
    }
    d.domain = r.string_attribute(file, "domain", "domain");
    if (file.nameExists("attributes")) {
      H5::Group attributes = file.openGroup("attributes");
      for (int i = 0, n = attributes.getNumAttrs(); i < n; ++i) {
        H5::Attribute attr = attributes.openAttribute(static_cast<unsigned>(i));
        const std::string name = attr.getName();
        d.attributes[name] = r.string_attribute(attributes, name, "attributes/" + name);
      }
    }
    const auto scene_id = r.array<std::uint64_t>(file, "/scenes/id");
    const auto parameter_offset = r.array<std::uint64_t>(file, "/scenes/parameter_offset");
    const auto parameters = r.array<float>(file, "/scenes/parameters");
    const auto sequence_offset = r.array<std::uint64_t>(file, "/scenes/sequence_offset");
    const auto prefix_offset = r.array<std::uint64_t>(file, "/sequences/prefix_offset");
    const auto path_cost = r.array<double>(file, "/sequences/path_cost");
    const auto action = r.array<std::uint32_t>(file, "/prefixes/action");
    const auto verdict = r.array<std::uint8_t>(file, "/prefixes/verdict");
    const auto level = r.array<std::int8_t>(file, "/prefixes/level");
    const auto seconds = r.array<float>(file, "/prefixes/seconds");
    const std::size_t num_scenes = scene_id.size();
    r.check_offsets(parameter_offset, num_scenes, parameters.size(), "/scenes/parameter_offset");
    r.check_offsets(sequence_offset, num_scenes, path_cost.size(), "/scenes/sequence_offset");
    r.check_offsets(prefix_offset, path_cost.size(), action.size(), "/sequences/prefix_offset");
    auto same_size = [&](std::size_t n, const char* name) {
      if (n != action.size()) r.fail(name, core::expected_got(std::to_string(action.size()) + " entries", std::to_string(n)));
    };
    same_size(verdict.size(), "/prefixes/verdict");
    same_size(level.size(), "/prefixes/level");
    same_size(seconds.size(), "/prefixes/seconds");
    for (std::size_t i = 0; i < action.size(); ++i) {
      if (verdict[i] > 2) r.fail("/prefixes/verdict", core::expected_got("0 (unknown), 1 (feasible) or 2 (infeasible)", std::to_string(verdict[i])) + " at index " + std::to_string(i));
      if (level[i] < kNoLevel || level[i] >= logic::kNumBoundLevels) {
        r.fail("/prefixes/level", core::expected_got("-1 (none), 0 (pose), 1 (sequence) or 2 (path)", std::to_string(level[i])) + " at index " + std::to_string(i));
      }
    }
    for (std::size_t q = 0; q < path_cost.size(); ++q) {
      if (prefix_offset[q + 1] == prefix_offset[q]) r.fail("/sequences/prefix_offset", "empty sequence at index " + std::to_string(q));
    }
    d.scenes.resize(num_scenes);
    std::set<std::uint64_t> ids;
    for (std::size_t s = 0; s < num_scenes; ++s) {
      SceneRecord& scene = d.scenes[s];
      scene.id = scene_id[s];
      if (!ids.insert(scene.id).second) r.fail("/scenes/id", "scene id " + std::to_string(scene.id) + " appears twice");
      scene.parameters.assign(parameters.begin() + static_cast<std::ptrdiff_t>(parameter_offset[s]),
                              parameters.begin() + static_cast<std::ptrdiff_t>(parameter_offset[s + 1]));
      for (std::uint64_t q = sequence_offset[s]; q < sequence_offset[s + 1]; ++q) {
        EvaluatedSequence seq;
        seq.path_cost = path_cost[q];
        for (std::uint64_t k = prefix_offset[q]; k < prefix_offset[q + 1]; ++k) {
          seq.actions.push_back(action[k]);
          seq.verdicts.push_back(static_cast<Verdict>(verdict[k]));
          seq.levels.push_back(level[k]);
          seq.seconds.push_back(seconds[k]);
        }
        scene.sequences.push_back(std::move(seq));
      }
    }
  } catch (const H5::Exception& e) {
    // HDF5's own message ("H5Fopen failed") says nothing more than this.
    throw core::InputError({path, 0, 0, ""}, "truncated or corrupt HDF5 file (HDF5 cannot read it in " +
                                                 e.getFuncName() + "; expected a dvr dataset, see docs/datasets.md)");
  }
  return d;
}

namespace {

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

bool same_record(const SceneRecord& a, const SceneRecord& b) {
  if (a.id != b.id || !same_floats(a.parameters, b.parameters) || a.sequences.size() != b.sequences.size()) return false;
  for (std::size_t i = 0; i < a.sequences.size(); ++i) {
    const auto& x = a.sequences[i];
    const auto& y = b.sequences[i];
    if (x.actions != y.actions || x.verdicts != y.verdicts || x.levels != y.levels || !same_floats(x.seconds, y.seconds) ||
        std::memcmp(&x.path_cost, &y.path_cost, sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

Dataset merge_datasets(const std::vector<Dataset>& inputs, const std::vector<std::string>& sources) {
  auto name = [&](std::size_t i) { return i < sources.size() ? sources[i] : "input " + std::to_string(i + 1); };
  Dataset out;
  if (inputs.empty()) return out;
  out.domain = inputs.front().domain;
  std::map<std::string, std::string> attributes = inputs.front().attributes;
  std::set<std::string> conflicting;
  std::map<std::uint64_t, std::pair<const SceneRecord*, std::size_t>> by_id;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Dataset& d = inputs[i];
    if (d.domain != out.domain) {
      throw core::InputError({name(i), 0, 0, "domain"},
                             core::expected_got("domain '" + out.domain + "' (as " + name(0) + ")", "'" + d.domain + "'"));
    }
    for (const auto& kv : d.attributes) {
      auto it = attributes.find(kv.first);
      if (it == attributes.end()) {
        attributes.emplace(kv.first, kv.second);
      } else if (it->second != kv.second) {
        conflicting.insert(kv.first);
      }
    }
    for (const SceneRecord& s : d.scenes) {
      auto [it, fresh] = by_id.emplace(s.id, std::make_pair(&s, i));
      if (!fresh && !same_record(*it->second.first, s)) {
        throw core::InputError({name(i), 0, 0, "/scenes/id"},
                               "scene id " + std::to_string(s.id) + " is also in " + name(it->second.second) +
                                   " with different contents (expected disjoint or identical scenes)");
      }
    }
  }
  // Provenance that differs between inputs (e.g. the shard index) describes no merged file.
  for (const auto& key : conflicting) attributes.erase(key);
  out.attributes = std::move(attributes);
  out.scenes.reserve(by_id.size());
  for (const auto& kv : by_id) out.scenes.push_back(*kv.second.first);
  return out;
}

void merge_dataset_files(const std::vector<std::string>& inputs, const std::string& output) {
  core::require_writable(output);
  std::vector<Dataset> datasets;
  datasets.reserve(inputs.size());
  for (const auto& path : inputs) datasets.push_back(read_dataset(path));
  write_dataset(output, merge_datasets(datasets, inputs));
}

namespace fs = std::filesystem;

namespace {

// chunk_<lowest id>_<highest id>.h5 (ids zero-padded to 20 digits) in `directory`.
std::string chunk_path(const std::string& directory, const std::vector<SceneRecord>& scenes) {
  std::uint64_t lo = scenes.front().id, hi = scenes.front().id;
  for (const auto& s : scenes) {
    lo = std::min(lo, s.id);
    hi = std::max(hi, s.id);
  }
  char name[80];
  std::snprintf(name, sizeof name, "chunk_%020llu_%020llu.h5", static_cast<unsigned long long>(lo),
                static_cast<unsigned long long>(hi));
  return (fs::path(directory) / name).string();
}

}  // namespace

DatasetChunks::DatasetChunks(std::string directory, std::string domain)
    : directory_(std::move(directory)), domain_(std::move(domain)) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_)) {
    throw core::InputError({directory_, 0, 0, ""}, "cannot create the chunk folder (" + ec.message() + ")");
  }
}

std::vector<std::string> DatasetChunks::chunk_files() const {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    // Temporaries of killed writes end in ".tmp.<pid>" and are not chunks.
    if (entry.is_regular_file() && name.rfind("chunk_", 0) == 0 && entry.path().extension() == ".h5") {
      out.push_back(entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint64_t> DatasetChunks::finished_scene_ids() const {
  // A compaction running beside this process (dvr datagen compact) writes its superset chunk
  // before it removes the chunks it joined, so when a listed chunk has vanished before it could
  // be read, a new listing holds its scenes: scan again. (Such a poll used to throw and end the
  // run; skipping the chunk instead would make its scenes look unfinished.)
  for (int attempt = 0;; ++attempt) {
    std::vector<std::uint64_t> ids;
    std::map<std::string, ChunkIds> seen;
    bool vanished = false;
    for (const auto& path : chunk_files()) {
      std::error_code ec;
      const std::uintmax_t size = fs::file_size(path, ec);
      const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
      if (ec && !fs::exists(path) && attempt < 10) {
        vanished = true;
        break;
      }
      const auto known = read_ids_.find(path);
      ChunkIds entry;
      if (!ec && known != read_ids_.end() && known->second.size == size && known->second.mtime == mtime) {
        entry = known->second;
      } else {
        Dataset d;
        try {
          d = read_dataset(path);
        } catch (const core::InputError&) {
          if (!fs::exists(path) && attempt < 10) {
            vanished = true;
            break;
          }
          throw;
        }
        if (d.domain != domain_) {
          throw core::InputError({path, 0, 0, "domain"}, core::expected_got("'" + domain_ + "'", "'" + d.domain + "'"));
        }
        entry.size = ec ? 0 : size;
        entry.mtime = ec ? 0 : static_cast<std::int64_t>(mtime);
        for (const auto& sc : d.scenes) entry.ids.push_back(sc.id);
      }
      ids.insert(ids.end(), entry.ids.begin(), entry.ids.end());
      seen.emplace(path, std::move(entry));
    }
    if (vanished) continue;
    read_ids_ = std::move(seen);  // removed chunks (compaction) drop out
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
  }
}

std::string DatasetChunks::write_chunk(const std::vector<SceneRecord>& scenes,
                                       const std::map<std::string, std::string>& attributes) {
  DVR_DEMAND(!scenes.empty(), "an empty chunk");
  const std::string path = chunk_path(directory_, scenes);
  Dataset d;
  d.domain = domain_;
  d.attributes = attributes;
  d.scenes = scenes;
  write_dataset(path, d);
  return path;
}

void DatasetChunks::finalize(const std::string& output) const {
  core::require_writable(output);
  const std::vector<std::string> files = chunk_files();
  std::vector<Dataset> chunks;
  for (const auto& path : files) chunks.push_back(read_dataset(path));
  Dataset merged = merge_datasets(chunks, files);
  merged.domain = domain_;  // also when no chunk exists yet
  write_dataset(output, merged);
}

std::size_t DatasetChunks::compact() const {
  const std::vector<std::string> files = chunk_files();
  if (files.size() < 2) return 0;
  std::vector<Dataset> chunks;
  for (const auto& path : files) chunks.push_back(read_dataset(path));
  Dataset merged = merge_datasets(chunks, files);
  const std::string target = chunk_path(directory_, merged.scenes);
  write_dataset(target, merged);  // atomic: a superset replaces a chunk of the same name
  std::size_t removed = 0;
  for (const auto& path : files) {
    if (fs::path(path) == fs::path(target)) continue;
    fs::remove(path);
    ++removed;
  }
  return removed;
}

}  // namespace dvr::learning
