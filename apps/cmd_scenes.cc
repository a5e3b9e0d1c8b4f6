// `dvr scenes sample --domain pick_place --count K --seed S -o DIR [--objects N]
// [--shapes box,cylinder] [--start I] [--occupied F] [--handover F]`: writes the planning scenes I .. I+K-1 of
// seed S as DIR/s<S>_<index, 6 digits>.yaml (docs/planning_scenes.md, "Sampled scenes"). Scene i
// depends only on the options, S and i, so runs can be sharded with --start and resumed: a file
// that already holds exactly the scene is kept, a file with other content is an error (it was
// sampled with other options), and every file is written under a temporary name and renamed.
// Exit 0 when done, 2 for bad options, 130 when interrupted (rerun the same command to resume).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "apps/command.h"
#include "planning/scene.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "planning/domain.h"

namespace dvr::apps {
namespace {

struct SampleArgs {
  std::string domain;
  int objects = 2;
  long count = 0;
  std::uint64_t seed = 0;
  std::string output;
  std::vector<std::string> shapes = {"box"};
  std::uint64_t start = 0;
  double occupied = -1.0;  // < 0: the domain's default
  double handover = -1.0;  // < 0: the domain's default
};

core::InputError option_error(const std::string& option, const std::string& message) {
  return core::InputError(core::InputLocation{"", 0, 0, option}, message);
}

using planning::SampledScene;
// Validates the options when made (core::InputError naming the command-line option), then
// returns scene `index` named `name`.
using SceneGenerator = std::function<SampledScene(std::uint64_t index, const std::string& name)>;

// The domain's registered sampler (planning::Domain::sample_scene); its option errors are
// re-keyed to the flags the user typed.
SceneGenerator find_generator(const SampleArgs& args) {
  std::shared_ptr<const planning::Domain> domain =
      planning::find_domain(args.domain, core::InputLocation{"", 0, 0, "--domain"});
  planning::SampleOptions options;
  options.objects = args.objects;
  options.shapes = args.shapes;
  options.occupied_fraction = args.occupied;
  options.handover_fraction = args.handover;
  const std::uint64_t seed = args.seed;
  auto sample = [domain, options, seed](std::uint64_t index, const std::string& name) {
    try {
      return domain->sample_scene(options, seed, index, name);
    } catch (const core::InputError& e) {
      throw option_error(planning::sample_option_flag(e.location().key), e.message());
    }
  };
  sample(0, "s0_000000");  // validates the options before any file is touched
  return sample;
}

void run_sample(const SampleArgs& args, CommandContext& context) {
  SceneGenerator generate = find_generator(args);
  if (args.count < 1) throw option_error("--count", core::expected_got("at least 1 scene", std::to_string(args.count)));
  if (args.start > UINT64_MAX - static_cast<std::uint64_t>(args.count)) {
    throw option_error("--start", "start + count exceeds the index range");
  }
  std::error_code ec;
  std::filesystem::create_directories(args.output, ec);
  if (ec || !std::filesystem::is_directory(args.output)) {
    throw core::InputError(core::InputLocation{args.output, 0, 0, ""},
                           "cannot create the output directory" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
  const auto path_of = [&](std::uint64_t index) {
    return (std::filesystem::path(args.output) / (planning::sampled_scene_name(args.seed, index) + ".yaml")).string();
  };
  core::require_writable(path_of(args.start));  // before the loop: one clear line, no partial run

  std::map<std::string, std::map<std::string, long>> tally;  // key -> value -> scenes
  long written = 0, kept = 0;
  core::ProgressBar progress("sampling scenes", static_cast<std::size_t>(args.count));
  for (long k = 0; k < args.count; ++k) {
    if (core::interrupt_requested()) break;
    const std::uint64_t index = args.start + static_cast<std::uint64_t>(k);
    const std::string path = path_of(index);
    const SampledScene scene = generate(index, planning::sampled_scene_name(args.seed, index));
    if (std::filesystem::exists(path)) {
      // Files are only ever renamed into place when complete, so an existing file is either
      // exactly this scene (kept) or the output of other options (refused, never overwritten).
      if (core::read_file(path) != scene.yaml) {
        throw core::InputError(core::InputLocation{path, 0, 0, ""},
                               "exists with other content (sampled with other options?); remove it or choose another "
                               "directory");
      }
      ++kept;
    } else {
      core::write_file_atomically(path, scene.yaml);
      ++written;
    }
    for (const std::string& tag : scene.tags) {
      const auto [key, value] = planning::split_tag(tag);
      ++tally[key][value];
    }
    progress.advance();
  }
  progress.finish();
  const long done = written + kept;
  std::cout << "wrote " << written << " scenes, kept " << kept << " existing: " << path_of(args.start);
  if (done > 1) std::cout << " .. " << path_of(args.start + static_cast<std::uint64_t>(done - 1));
  std::cout << "\n";
  for (const auto& [key, values] : tally) {
    std::cout << key << ":";
    const char* separator = " ";
    for (const auto& [value, n] : values) {
      std::cout << separator << value << " " << n;
      separator = ", ";
    }
    std::cout << " (of " << done << ")\n";
  }
  if (done < args.count) {
    std::cout << "interrupted after " << done << " of " << args.count << " scenes; rerun the same command to resume\n";
    context.exit_code = 130;
    return;
  }
  context.exit_code = 0;
}

// CLI11 would wrap "-1" into 2^64 - 1 for an unsigned option (and saturate 2^64), and its range
// check prints 300 digits.
const CLI::Validator kUnsigned(
    [](std::string& text) {
      errno = 0;
      const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
      if (digits && (std::strtoull(text.c_str(), nullptr, 10), errno == 0)) return std::string();
      return "expected an integer in 0 .. 2^64-1, got '" + text + "'";
    },
    "");

void add_scenes(CLI::App& root, CommandContext& context) {
  CLI::App* scenes = root.add_subcommand("scenes", "planning scenes: sample random ones for datasets and benchmarks");
  scenes->require_subcommand(1);
  auto args = std::make_shared<SampleArgs>();
  CLI::App* sample = scenes->add_subcommand(
      "sample", "write scenes START .. START+COUNT-1 of a seed as DIR/s<seed>_<index>.yaml (resumable)");
  sample->add_option("--domain", args->domain, "domain whose scenes to sample (pick_place)")->required();
  sample->add_option("--objects", args->objects, "objects per scene, 1..8 (b1 is the target; default 2)");
  sample->add_option("--count", args->count, "number of scenes")->required();
  sample->add_option("--seed", args->seed, "seed of the scene set")->required()->check(kUnsigned);
  sample->add_option("-o,--output", args->output, "output directory (created if missing)")->required();
  sample->add_option("--shapes", args->shapes, "comma-separated object shapes drawn uniformly: box, cylinder (default box)")
      ->delimiter(',');
  sample->add_option("--start", args->start, "index of the first scene (shards, default 0)")->check(kUnsigned);
  // Range-checked here: a negative value would otherwise read as "the domain's default".
  sample->add_option("--occupied", args->occupied, "pick_place: fraction of scenes with b2 on the goal, 0..1 (default 0.5)")
      ->check(fraction_check());
  sample->add_option("--handover", args->handover,
                     "pick_place: fraction of scenes drawn under the handover rule (b1 and the goal each reached by "
                     "one arm, not the same), 0..1 (default 0)")
      ->check(fraction_check());
  sample->callback([args, &context] { run_sample(*args, context); });
}

}  // namespace
DVR_REGISTER_COMMAND(add_scenes);
}  // namespace dvr::apps
