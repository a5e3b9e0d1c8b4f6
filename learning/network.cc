// Network and Trainer forward to the libtorch plugin (learning/torch_plugin.h), loaded on first use.
// Where the plugin is looked for, first hit wins:
//   1. $DVR_TORCH_PLUGIN (a path to the .so),
//   2. next to the running executable (the `dvr` binary and libdvr_torch.so share the build root),
//   3. the path CMake built it at (tests and benchmarks in sub-folders of the build tree),
//   4. where `cmake --install` puts it, relative to the running executable (an installed `dvr`:
//      <prefix>/bin/../lib/dvr), then at the prefix configured at build time (other programs
//      linking the installed dvr::learning).
#include "learning/network.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/error.h"
#include "learning/torch_plugin.h"

#ifndef DVR_TORCH_PLUGIN_FILE
#define DVR_TORCH_PLUGIN_FILE ""  // no plugin in this build (DVR_WITH_TORCH=OFF or no libtorch)
#endif
#ifndef DVR_TORCH_PLUGIN_BUILD_PATH
#define DVR_TORCH_PLUGIN_BUILD_PATH ""
#endif
#ifndef DVR_TORCH_PLUGIN_FROM_BIN
#define DVR_TORCH_PLUGIN_FROM_BIN ""
#endif
#ifndef DVR_TORCH_PLUGIN_INSTALL_DIR
#define DVR_TORCH_PLUGIN_INSTALL_DIR ""
#endif

namespace dvr::learning {

namespace {

struct PluginState {
  const plugin::Entry* entry = nullptr;
  std::string missing;  // what is missing, for core::NotAvailableError ("libtorch (...)")
};

std::string executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

PluginState load() {
  PluginState s;
  const std::string file = DVR_TORCH_PLUGIN_FILE;
  if (file.empty()) {
    s.missing = "libtorch";
    return s;
  }
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("DVR_TORCH_PLUGIN"); env && *env) candidates.emplace_back(env);
  const std::string exe_dir = executable_dir();
  if (!exe_dir.empty()) candidates.push_back(exe_dir + "/" + file);
  candidates.emplace_back(DVR_TORCH_PLUGIN_BUILD_PATH);
  if (!exe_dir.empty() && *DVR_TORCH_PLUGIN_FROM_BIN) {
    candidates.push_back(exe_dir + "/" + DVR_TORCH_PLUGIN_FROM_BIN + "/" + file);
  }
  if (*DVR_TORCH_PLUGIN_INSTALL_DIR) candidates.push_back(std::string(DVR_TORCH_PLUGIN_INSTALL_DIR) + "/" + file);
  std::string tried;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const std::string& path = candidates[i];
    if (path.empty() || std::find(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(i), path) !=
                            candidates.begin() + static_cast<std::ptrdiff_t>(i)) {
      continue;  // the executable may sit where the plugin was built
    }
    if (!std::filesystem::exists(path)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    // RTLD_LOCAL: libtorch's many symbols stay out of the global namespace.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      s.missing = "libtorch (cannot load " + path + ": " + (why ? why : "?") + ")";
      return s;
    }
    using EntryFunction = const plugin::Entry* (*)();
    auto function = reinterpret_cast<EntryFunction>(::dlsym(handle, "dvr_torch_plugin_entry"));
    if (!function) {
      s.missing = "libtorch (" + path + " is not a dvr torch plugin)";
      return s;
    }
    const plugin::Entry* entry = function();
    if (!entry || entry->abi_version != plugin::kAbiVersion) {
      s.missing = "libtorch (" + path + " has plugin ABI " + std::to_string(entry ? entry->abi_version : -1) +
                  ", expected " + std::to_string(plugin::kAbiVersion) + "; rebuild)";
      return s;
    }
    s.entry = entry;  // never unloaded: libtorch does not support dlclose
    return s;
  }
  s.missing = "libtorch (plugin " + file + " not found at " + tried + ")";
  return s;
}

const PluginState& state() {
  static const PluginState s = load();
  return s;
}

const plugin::Entry& entry() {
  const PluginState& s = state();
  if (!s.entry) throw core::NotAvailableError(s.missing);
  return *s.entry;
}

}  // namespace

bool torch_available() { return state().entry != nullptr; }

std::string torch_unavailable_reason() {
  return torch_available() ? std::string() : core::NotAvailableError(state().missing).what();
}

void require_torch() { entry(); }

void set_torch_threads(int n) {
  DVR_DEMAND(n >= 1, "torch threads " << n);
  entry().set_threads(n);
}

int torch_threads() { return torch_available() ? entry().threads() : 0; }

struct Network::Impl {
  ModelConfig config;
  std::unique_ptr<plugin::NetworkBackend> backend;
};

Network::Network(const ModelConfig& config, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  validate_model_config(config);
  impl_->config = config;
  impl_->backend = entry().create_network(config, seed);
}

Network::~Network() = default;
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;

const ModelConfig& Network::config() const { return impl_->config; }
std::size_t Network::num_parameters() const { return impl_->backend->num_parameters(); }

std::vector<std::vector<double>> Network::predict(const std::vector<SequenceSample>& batch) const {
  return impl_->backend->predict(batch);
}

double Network::evaluate(const std::vector<SequenceSample>& batch, std::vector<std::vector<double>>* predictions) const {
  return impl_->backend->evaluate(batch, predictions);
}

std::vector<float> Network::encode_action_images(const float* pixels, std::size_t n) const {
  return impl_->backend->encode_action_images(pixels, n);
}

std::vector<float> Network::encode_goal_images(const float* pixels, std::size_t n) const {
  return impl_->backend->encode_goal_images(pixels, n);
}

std::vector<NamedArray> Network::parameters() const { return impl_->backend->parameters(); }

void Network::set_parameters(const std::vector<NamedArray>& values, const std::string& source) {
  impl_->backend->set_parameters(values, source);
}

struct Trainer::Impl {
  std::unique_ptr<plugin::TrainerBackend> backend;
};

Trainer::Trainer(Network& network, double learning_rate) : impl_(std::make_unique<Impl>()) {
  impl_->backend = entry().create_trainer(*network.impl_->backend, learning_rate);
}

Trainer::~Trainer() = default;

double Trainer::step(const std::vector<SequenceSample>& batch) { return impl_->backend->step(batch); }
std::string Trainer::save_state() const { return impl_->backend->save_state(); }
void Trainer::load_state(const std::string& bytes, const std::string& source) {
  impl_->backend->load_state(bytes, source);
}

}  // namespace dvr::learning
