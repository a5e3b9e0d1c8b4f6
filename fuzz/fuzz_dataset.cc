// learning::read_dataset: HDF5 dataset files (docs/datasets.md). Two input forms, chosen by the
// first byte:
//   odd:  the rest describes a well-formed HDF5 file with arbitrary contents (which attributes and
//         arrays exist, their types, lengths and values), written here with the HDF5 C++ API, so
//         that the fuzzer reaches dvr's consistency checks behind HDF5's checksums;
//   even: the rest is the file itself (HDF5's own parsing and dvr's reader on mutated files; the
//         seeds are small files written by learning::write_dataset). Only with the environment
//         variable DVR_FUZZ_HDF5_RAW set: HDF5 1.10.8 itself hangs on some corrupt global heaps
//         (docs/fuzzing.md, "Findings"), which dvr cannot guard against; otherwise such inputs
//         are skipped.
#include <fuzzer/FuzzedDataProvider.h>

#include <H5Cpp.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "learning/dataset.h"

namespace {

const char* const kArrays[] = {"/scenes/id",           "/scenes/parameter_offset", "/scenes/parameters",
                               "/scenes/sequence_offset", "/sequences/prefix_offset", "/sequences/path_cost",
                               "/prefixes/action",     "/prefixes/verdict",        "/prefixes/level",
                               "/prefixes/seconds"};

void string_attribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute attr = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, value);
}

// Small values mostly (offsets and ids that can be consistent), sometimes any 64-bit value.
std::uint64_t element(FuzzedDataProvider& in) {
  return in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint64_t>(0, 8) : in.ConsumeIntegral<std::uint64_t>();
}

void write_described_file(const std::string& path, FuzzedDataProvider& in) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  if (in.ConsumeBool()) string_attribute(file, "format", in.ConsumeBool() ? "dvr-dataset" : in.ConsumeRandomLengthString(16));
  if (in.ConsumeBool()) {
    const int version = in.ConsumeBool() ? 1 : in.ConsumeIntegral<int>();
    if (in.ConsumeBool()) {
      H5::Attribute attr = file.createAttribute("format_version", H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR));
      attr.write(H5::PredType::NATIVE_INT, &version);
    } else {
      string_attribute(file, "format_version", std::to_string(version));
    }
  }
  if (in.ConsumeBool()) {
    if (in.ConsumeBool()) {
      string_attribute(file, "domain", in.ConsumeRandomLengthString(16));
    } else {
      const double not_a_string = 1.5;
      H5::Attribute attr = file.createAttribute("domain", H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
      attr.write(H5::PredType::NATIVE_DOUBLE, &not_a_string);
    }
  }
  H5::Group groups[] = {file.createGroup("scenes"), file.createGroup("sequences"), file.createGroup("prefixes")};
  if (in.ConsumeBool()) {
    H5::Group attributes = file.createGroup("attributes");
    for (int i = 0, n = in.ConsumeIntegralInRange(0, 3); i < n; ++i) {
      string_attribute(attributes, "a" + std::to_string(i), in.ConsumeRandomLengthString(8));
    }
  }
  for (const char* name : kArrays) {
    if (in.ConsumeIntegralInRange(0, 15) == 0) continue;  // missing array
    const int rank = in.ConsumeIntegralInRange(0, 15) == 0 ? 2 : 1;
    // Rarely an extent far beyond the file's size: a chunked array whose chunks were never
    // written (HDF5 reads them as fill values).
    const bool huge = in.ConsumeIntegralInRange(0, 31) == 0;
    const hsize_t n = huge ? in.ConsumeIntegralInRange<hsize_t>(1, hsize_t{1} << 40) : in.ConsumeIntegralInRange<hsize_t>(0, 12);
    const hsize_t dims[2] = {n, 1};
    const hsize_t max_dims[2] = {H5S_UNLIMITED, H5S_UNLIMITED};
    H5::DataSpace space(rank, dims, huge ? max_dims : nullptr);
    H5::DSetCreatPropList plist;
    if (huge) {
      const hsize_t chunk[2] = {1024, 1};
      plist.setChunk(rank, chunk);
    }
    const bool as_float = in.ConsumeBool();
    const hsize_t total = huge ? 0 : n;
    if (as_float) {
      std::vector<double> values(total);
      for (double& v : values) v = in.ConsumeBool() ? in.ConsumeIntegralInRange(-2, 8) : in.ConsumeFloatingPoint<double>();
      H5::DataSet ds = file.createDataSet(name, H5::PredType::IEEE_F64LE, space, plist);
      if (total > 0) ds.write(values.data(), H5::PredType::NATIVE_DOUBLE);
    } else {
      std::vector<std::uint64_t> values(total);
      for (std::uint64_t& v : values) v = element(in);
      const bool narrow = in.ConsumeBool();
      H5::DataSet ds =
          file.createDataSet(name, narrow ? H5::PredType::STD_I8LE : H5::PredType::STD_U64LE, space, plist);
      if (total > 0) {
        if (narrow) {
          std::vector<std::int8_t> bytes(values.begin(), values.end());
          ds.write(bytes.data(), H5::PredType::NATIVE_INT8);
        } else {
          ds.write(values.data(), H5::PredType::NATIVE_UINT64);
        }
      }
    }
  }
  file.close();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  H5::Exception::dontPrint();
  std::string path;
  static const bool raw_files = std::getenv("DVR_FUZZ_HDF5_RAW") != nullptr;
  if (data[0] % 2 == 0) {
    if (!raw_files) return 0;
    path = dvr::fuzz::write_input(data + 1, size - 1, "dataset.h5");
  } else {
    path = dvr::fuzz::write_input(nullptr, 0, "dataset.h5");
    FuzzedDataProvider in(data + 1, size - 1);
    try {
      write_described_file(path, in);
    } catch (const H5::Exception&) {
      return 0;  // the description is not writable (not the reader's business)
    }
  }
  dvr::fuzz::run_parser([&] { dvr::learning::read_dataset(path); });
  return 0;
}
