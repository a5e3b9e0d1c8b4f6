// Compiled instead of network.cc when libtorch is absent (DVR_WITH_TORCH=OFF or not found): every
// entry point reports that the network is not available in this build.
#include "core/error.h"
#include "learning/network.h"

namespace dvr::learning {

namespace {
[[noreturn]] void unavailable() { throw core::NotAvailableError("libtorch"); }
}  // namespace

bool torch_available() { return false; }
void set_torch_threads(int) {}
int torch_threads() { return 0; }

struct Network::Impl {
  ModelConfig config;
};

Network::Network(const ModelConfig&, std::uint64_t) { unavailable(); }
Network::~Network() = default;
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;
const ModelConfig& Network::config() const { unavailable(); }
std::size_t Network::num_parameters() const { unavailable(); }
std::vector<std::vector<double>> Network::predict(const std::vector<SequenceSample>&) const { unavailable(); }
double Network::evaluate(const std::vector<SequenceSample>&, std::vector<std::vector<double>>*) const { unavailable(); }
std::vector<float> Network::encode_action_images(const float*, std::size_t) const { unavailable(); }
std::vector<float> Network::encode_goal_images(const float*, std::size_t) const { unavailable(); }
std::vector<NamedArray> Network::parameters() const { unavailable(); }
void Network::set_parameters(const std::vector<NamedArray>&, const std::string&) { unavailable(); }

struct Trainer::Impl {};
Trainer::Trainer(Network&, double) { unavailable(); }
Trainer::~Trainer() = default;
double Trainer::step(const std::vector<SequenceSample>&) { unavailable(); }
std::string Trainer::save_state() const { unavailable(); }
void Trainer::load_state(const std::string&, const std::string&) { unavailable(); }

}  // namespace dvr::learning
