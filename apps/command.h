// How a verb joins the `dvr` command line: each apps/cmd_*.cc defines a function that adds its
// subcommand(s) to the root CLI11 app and registers it with a static DVR_REGISTER_COMMAND.
// Callbacks report their exit status through CommandContext; errors are thrown as core::Error
// (InputError for bad input) and turned into one line plus a non-zero exit by main().
#pragma once

#include <functional>
#include <vector>

namespace CLI {
class App;
class Validator;
}

namespace dvr::apps {

struct CommandContext {
  int exit_code = 0;  // set by the callback that ran
};

using CommandAdder = void (*)(CLI::App& root, CommandContext& context);

std::vector<CommandAdder>& command_adders();

// A check for options that take a fraction: "expected a fraction in [0, 1], got 'TEXT'".
CLI::Validator fraction_check();

struct CommandRegistration {
  explicit CommandRegistration(CommandAdder adder) { command_adders().push_back(adder); }
};

}  // namespace dvr::apps

#define DVR_REGISTER_COMMAND(adder) \
  static const ::dvr::apps::CommandRegistration dvr_command_registration_##adder{&adder}
