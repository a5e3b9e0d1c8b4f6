#include "fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <typeinfo>

#include <cxxabi.h>

namespace dvr::fuzz {
namespace {

namespace fs = std::filesystem;

fs::path g_root;

void remove_root() {
  std::error_code ignored;
  if (!g_root.empty()) fs::remove_all(g_root, ignored);
}

fs::path input_dir() {
  static const fs::path dir = [] {
    g_root = fs::temp_directory_path() / ("dvr-fuzz-" + std::to_string(::getpid()));
    const fs::path inputs = g_root / "scenes" / "input";
    fs::create_directories(inputs);
    std::atexit(remove_root);
    const fs::path assets = fs::path(DVR_FUZZ_ASSETS_DIR);
    fs::create_directory_symlink(assets, g_root / "assets");
    for (const auto& entry : fs::directory_iterator(assets)) {
      fs::create_symlink(entry.path(), inputs / entry.path().filename());
    }
    return inputs;
  }();
  return dir;
}

}  // namespace

const std::string& write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static std::string path;
  path = (input_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void report_unexpected_exception() {
  std::string type = "unknown type";
  std::string what;
  try {
    throw;
  } catch (const std::exception& e) {
    type = typeid(e).name();
    what = e.what();
  } catch (...) {
    if (const std::type_info* t = abi::__cxa_current_exception_type()) type = t->name();
  }
  int status = 0;
  std::unique_ptr<char, decltype(&std::free)> readable(abi::__cxa_demangle(type.c_str(), nullptr, nullptr, &status),
                                                       &std::free);
  std::fprintf(stderr, "fuzz: unexpected exception %s: %s\n", status == 0 ? readable.get() : type.c_str(),
               what.c_str());
  std::abort();
}

}  // namespace dvr::fuzz
