// `dvr view TRAJ.json -o plan.html`: the 3-D viewer page of a trajectory (viewer/page.h,
// docs/viewer.md) as one self-contained HTML file, written atomically. Exit 0 written, 2 bad input
// (one line naming the file and the key), 1 when this build has no viewer script.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "viewer/page.h"

namespace dvr::apps {
namespace {

struct ViewArgs {
  std::string trajectory;
  std::string output;
};

void add_view(CLI::App& root, CommandContext& context) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* view = root.add_subcommand("view", "write the 3-D viewer page (HTML) of a trajectory");
  view->add_option("trajectory", args->trajectory, "trajectory JSON (dvr plan --trajectory, dvr motion solve --json)")
      ->required()
      ->check(CLI::ExistingFile);
  view->add_option("-o,--output", args->output, "HTML file to write (open it in a browser; plan.html#t=2.5 opens at 2.5 s)")
      ->required();
  view->callback([args, &context] {
    core::require_writable(args->output);
    viewer::write_page(core::read_file(args->trajectory), args->trajectory, args->output);
    std::cout << "viewer: " << args->output << '\n';
    context.exit_code = 0;
  });
}

}  // namespace
DVR_REGISTER_COMMAND(add_view);
}  // namespace dvr::apps
